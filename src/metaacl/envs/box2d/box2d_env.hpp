// Box2dEnv: the paper's two procedurally generated Box2D worlds as an Environment.
//   parkour        (reference §5): task [gate_y ∈ [2.5, 7.5], wall_spacing ∈ [0, 6]]; bodies
//                  walker (obs 26, act 4) and climber (obs 34, act 8: 6 motors, 2 grasps);
//                  leg_scale ∈ [0.5, 1] scales the legs' or arms' length.
//   bipedal-walker (reference §5.8): task [stump_height ∈ [0, 3], stump_spacing ∈ [0, 6]];
//                  bodies walker (legs 34/30) and short-walker (legs 17/30); obs 24, act 4.
// Reward per step: Δ(130·x/30 − 5·|head angle|) − penalty·80·Σ clip(|a_i|, 0, 1); −100 and
// done on a critical contact (BipedalWalker hull; climber head or body on the ground) or
// x < 0; done on success (x > 88.67 m) or after 2000 steps (truncated). Physics:
// Step(1/50, 180 velocity, 60 position iterations), gravity −10.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "metaacl/envs/box2d/agent_body.hpp"
#include "metaacl/envs/box2d/contact_rules.hpp"
#include "metaacl/envs/box2d/lidar.hpp"
#include "metaacl/envs/box2d/scene.hpp"
#include "metaacl/envs/box2d/track.hpp"
#include "metaacl/envs/environment.hpp"

namespace metaacl::box2d {

enum class WorldKind { kParkour, kBipedalWalker };
enum class BodyChoice { kWalker, kClimber, kShortWalker };

struct Box2dEnvSpec {
  WorldKind world = WorldKind::kParkour;
  BodyChoice body = BodyChoice::kWalker;
  double leg_scale = 1.0;
};

// "parkour" | "bipedal-walker" and "walker" | "climber" | "short-walker"; InvalidArgument
// naming the value otherwise, or when the body does not belong to the world.
Box2dEnvSpec parse_box2d_spec(const std::string& world, const std::string& body, double leg_scale);
WorldKind parse_world(const std::string& world);  // parkour | bipedal-walker
BodyChoice parse_body(const std::string& body);   // walker | climber | short-walker
// The task space of a world: parkour (gate_y, wall_spacing), bipedal-walker (stump_height,
// stump_spacing).
TaskSpace task_space_of(WorldKind world);
std::string to_string(WorldKind world);
std::string to_string(BodyChoice body);

class Box2dEnv : public Environment {
 public:
  explicit Box2dEnv(Box2dEnvSpec spec);
  ~Box2dEnv() override;

  std::vector<float> reset(const Task& task, std::uint64_t seed) override;
  StepResult step(std::span<const float> action) override;

  std::string name() const override { return to_string(spec_.world); }
  int observation_size() const override { return static_cast<int>(layout_.size()); }
  int action_size() const override { return action_size_; }
  const std::vector<ObservationEntry>& observation_layout() const override { return layout_; }
  const TaskSpace& task_space() const override { return task_space_; }
  RewardRange reward_range() const override { return {-150.0, 350.0}; }
  BodyDescriptor body() const override { return {to_string(spec_.body), spec_.leg_scale}; }
  int max_episode_steps() const override { return kMaxEpisodeSteps; }
  int episode_steps() const override { return episode_steps_; }

  // Inspection (tests, rendering). Valid after reset().
  const Box2dEnvSpec& spec() const { return spec_; }
  const Track& track() const { return track_; }
  const AgentBody& agent() const { return agent_; }
  b2World& world() { return *world_; }
  bool critical_contact() const { return contacts_->critical_contact(); }
  Scene scene(bool with_lidar) const;

 private:
  bool parkour() const { return spec_.world == WorldKind::kParkour; }
  void build_world(const Task& task, std::uint64_t seed);
  void hang_climber();
  StepResult advance(std::span<const float> action);
  std::vector<float> observe() const;

  Box2dEnvSpec spec_;
  TaskSpace task_space_;
  std::vector<ObservationEntry> layout_;
  int action_size_ = 0;
  double viewport_height_;

  TagStore tags_;
  std::unique_ptr<ContactRules> contacts_;
  std::unique_ptr<b2World> world_;
  Track track_;
  AgentBody agent_;
  Lidar lidar_;
  bool has_prev_shaping_ = false;
  double prev_shaping_ = 0.0;
  int episode_steps_ = 0;
  bool episode_over_ = true;
};

}  // namespace metaacl::box2d
