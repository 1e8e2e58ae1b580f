// Box2dEnv: the paper's two procedurally generated Box2D worlds as an Environment.
//   parkour        (docs/reference.md §5): task [gate_y ∈ [2.5, 7.5], wall_spacing ∈ [0, 6]];
//   bodies
//                  walker (obs 26, act 4) and climber (obs 34, act 8: 6 motors, 2 grasps);
//                  leg_scale ∈ [0.5, 1] scales the legs' or arms' length.
//   bipedal-walker (docs/reference.md §5.8): task [stump_height ∈ [0, 3], stump_spacing ∈ [0, 6]];
//                  bodies walker (legs 34/30) and short-walker (legs 17/30); obs 24, act 4.
// Reward per step: Δ(130·x/30 − 5·|head angle|) − penalty·80·Σ clip(|a_i|, 0, 1); −100 and
// done on a critical contact (BipedalWalker hull; climber head or body on the ground) or
// x < 0; done on success (x > 88.67 m) or after 2000 steps (truncated). Physics:
// Step(1/50, 180 velocity, 60 position iterations), gravity −10.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "metaacl/envs/box2d/constants.hpp"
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
const std::vector<std::string>& world_names();
const std::vector<std::string>& body_names();
// The task space of a world: parkour (gate_y, wall_spacing), bipedal-walker (stump_height,
// stump_spacing).
TaskSpace task_space_of(WorldKind world);
std::string to_string(WorldKind world);
std::string to_string(BodyChoice body);

struct Scene;
class Box2dSimulation;

class Box2dEnv : public Environment {
 public:
  explicit Box2dEnv(Box2dEnvSpec spec);
  ~Box2dEnv() override;
  Box2dEnv(Box2dEnv&&) noexcept;
  Box2dEnv& operator=(Box2dEnv&&) noexcept;

  std::vector<float> reset(const Task& task, std::uint64_t seed) override;
  StepResult step(std::span<const float> action) override;

  std::string name() const override;
  int observation_size() const override;
  int action_size() const override;
  const std::vector<ObservationEntry>& observation_layout() const override;
  const TaskSpace& task_space() const override;
  RewardRange reward_range() const override { return {-150.0, 350.0}; }
  BodyDescriptor body() const override;
  int max_episode_steps() const override { return kMaxEpisodeSteps; }
  int episode_steps() const override;

  const Box2dEnvSpec& spec() const;
  // What a picture of the current state shows (render.hpp); valid after reset().
  Scene scene(bool with_lidar) const;

  // For tests only: the simulation inside (track, body parts, contacts).
  Box2dSimulation& TEST_simulation() { return *simulation_; }

 private:
  std::unique_ptr<Box2dSimulation> simulation_;
};

}  // namespace metaacl::box2d
