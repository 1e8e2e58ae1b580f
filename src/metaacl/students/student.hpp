// Student: a black-box, non-resettable learner trained one episode at a time.
#pragma once

#include <filesystem>
#include <string>

#include "metaacl/core/kc_vector.hpp"
#include "metaacl/core/reward_range.hpp"
#include "metaacl/core/task.hpp"
#include "metaacl/core/task_space.hpp"

namespace metaacl {

class Student {
 public:
  virtual ~Student() = default;

  virtual double train_episode(const Task& task) = 0;  // learns; returns the episodic return
  virtual double test_episode(const Task& task) = 0;   // no learning
  virtual long long steps() const = 0;                 // budget consumed (episodes or env steps)
  // The environment's performance metric, in % (toy: cells mastered; DRL: test tasks mastered).
  virtual double score() = 0;
  // The KC vector of a pre-test (toy: the 400 raw cell counts; DRL: normalised returns on the
  // pre-test grid).
  virtual KcVector kc() = 0;

  virtual const TaskSpace& task_space() const = 0;
  virtual RewardRange reward_range() const = 0;
  virtual std::string describe() const = 0;  // e.g. "toy v1, type 2"

  // Checkpoints: save() writes everything later training depends on into `dir` (created);
  // load() restores it into a student built with the same settings, after which training
  // continues bit for bit. A student that cannot checkpoint throws InvalidArgument.
  virtual void save(const std::filesystem::path& dir) const;
  virtual void load(const std::filesystem::path& dir);
  // Fine-tuning (trying AGAIN): only the networks and optimiser states, in one file. A student
  // without networks throws InvalidArgument.
  virtual void save_networks(const std::filesystem::path& path) const;
  virtual void load_networks(const std::filesystem::path& path);
};

}  // namespace metaacl
