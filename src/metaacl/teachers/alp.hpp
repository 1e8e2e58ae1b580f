// Absolute learning progress (ALP) from the nearest earlier task (ALP-GMM, Portelas et al. 2019):
//   alp(τ_new) = |r_new − r_old|, r_old the reward of the Euclidean-nearest earlier task τ_old.
// The whole history is kept and searched exactly (a kd-tree that grows with it).
#pragma once

#include <cstddef>
#include <vector>

#include "metaacl/core/task.hpp"
#include "metaacl/teachers/growing_kd_tree.hpp"

namespace metaacl {

class AlpComputer {
 public:
  // ALP is 0 while the history holds fewer than `min_history` tasks (the published code:
  // "more than 5 entries", so the first 6 tasks get ALP 0).
  explicit AlpComputer(int task_dim, int min_history = 6);

  // Returns the ALP of (task, reward) against the earlier tasks, then adds it to the history.
  // Among equally near earlier tasks (exact repeats above all) the most recent one counts.
  double add(const Task& task, double reward);

  // The index (in order of addition) of the nearest stored task, the most recent among ties;
  // -1 when empty.
  long long nearest(const Task& task) const;

  std::size_t size() const { return rewards_.size(); }
  int task_dim() const { return task_dim_; }
  const std::vector<double>& rewards() const { return rewards_; }

 private:
  int task_dim_;
  int min_history_;
  std::vector<double> rewards_;
  // The tree holds each distinct task once: clipped samples repeat the corners of the task
  // space thousands of times, and the latest copy answers for all of them.
  GrowingKdTree distinct_tasks_;
  std::vector<std::size_t> latest_occurrence_;  // distinct task → index of its latest occurrence
};

}  // namespace metaacl
