// Internal to envs/box2d: the simulation behind Box2dEnv (box2d_env.hpp documents the worlds,
// bodies and rewards): the Box2D world, the track, the agent's body, contacts and lidar.
// Tests reach it through Box2dEnv::TEST_simulation().
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "metaacl/envs/box2d/agent_body.hpp"
#include "metaacl/envs/box2d/box2d_env.hpp"
#include "metaacl/envs/box2d/contact_rules.hpp"
#include "metaacl/envs/box2d/lidar.hpp"
#include "metaacl/envs/box2d/scene.hpp"
#include "metaacl/envs/box2d/track.hpp"

namespace metaacl::box2d {

class Box2dSimulation {
 public:
  explicit Box2dSimulation(Box2dEnvSpec spec);
  ~Box2dSimulation();

  std::vector<float> reset(const Task& task, std::uint64_t seed);
  StepResult step(std::span<const float> action);

  std::string name() const { return to_string(spec_.world); }
  int observation_size() const { return static_cast<int>(layout_.size()); }
  int action_size() const { return action_size_; }
  const std::vector<ObservationEntry>& observation_layout() const { return layout_; }
  const TaskSpace& task_space() const { return task_space_; }
  RewardRange reward_range() const { return {-150.0, 350.0}; }
  BodyDescriptor body() const { return {to_string(spec_.body), spec_.leg_scale}; }
  int max_episode_steps() const { return kMaxEpisodeSteps; }
  int episode_steps() const { return episode_steps_; }

  // Inspection (tests, rendering). Valid after reset().
  const Box2dEnvSpec& spec() const { return spec_; }
  const Track& track() const { return track_; }
  const AgentBody& agent() const { return agent_; }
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
