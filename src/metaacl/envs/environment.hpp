// Environment: an episodic, task-parameterised control problem for DRL students.
//   reset(task, seed) builds the episode's world (terrain noise comes from `seed`) and returns
//   the first observation; step(action) advances it. The same binary, task, seed and actions
//   give bit-identical trajectories.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "metaacl/core/reward_range.hpp"
#include "metaacl/core/task.hpp"
#include "metaacl/core/task_space.hpp"

namespace metaacl {

struct StepResult {
  std::vector<float> observation;
  double reward = 0.0;
  bool done = false;       // the episode is over (success, failure or time limit)
  bool truncated = false;  // over only because of the time limit: not a terminal state
};

// Who learns in the environment: used by ground-truth prior selection (AGAIN_GT matches the
// body and the closest limb scale).
struct BodyDescriptor {
  std::string body;        // "walker", "climber", "short-walker"
  double leg_scale = 1.0;  // leg_s: scale of the legs' (or the arms') length
};

// One entry of the observation vector, with the range its values stay in. Unbounded
// entries (velocities, angles of free bodies) carry infinite bounds.
struct ObservationEntry {
  std::string name;
  double low;
  double high;
};

class Environment {
 public:
  virtual ~Environment() = default;

  virtual std::vector<float> reset(const Task& task, std::uint64_t seed) = 0;
  // action in [-1, 1]^action_size(); values outside are clipped the way the reference does
  // (motor speed from the sign, torque from the clipped magnitude).
  virtual StepResult step(std::span<const float> action) = 0;

  virtual std::string name() const = 0;  // "parkour", "bipedal-walker"
  virtual int observation_size() const = 0;
  virtual int action_size() const = 0;
  virtual const std::vector<ObservationEntry>& observation_layout() const = 0;
  virtual const TaskSpace& task_space() const = 0;
  virtual RewardRange reward_range() const = 0;
  virtual BodyDescriptor body() const = 0;
  virtual int max_episode_steps() const = 0;
  virtual int episode_steps() const = 0;  // steps taken since the last reset
};

}  // namespace metaacl
