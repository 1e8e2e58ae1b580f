#include "metaacl/teachers/alp.hpp"

#include <fmt/format.h>

#include <cmath>

#include "metaacl/core/error.hpp"

namespace metaacl {

AlpComputer::AlpComputer(int task_dim, int min_history)
    : task_dim_(task_dim), min_history_(min_history), distinct_tasks_(std::max(task_dim, 1)) {
  if (task_dim < 1)
    throw InvalidArgument(fmt::format("ALP: task dimension {} must be >= 1", task_dim));
}

long long AlpComputer::nearest(const Task& task) const {
  if (rewards_.empty()) return -1;
  const auto neighbour = distinct_tasks_.nearest(task.data(), latest_occurrence_);
  return static_cast<long long>(latest_occurrence_[neighbour.id]);
}

double AlpComputer::add(const Task& task, double reward) {
  if (task.size() != task_dim_) {
    throw InvalidArgument(
        fmt::format("ALP: task has {} dimensions, expected {}", task.size(), task_dim_));
  }
  if (!std::isfinite(reward))
    throw InvalidArgument(fmt::format("ALP: reward {} is not finite", reward));
  if (!task.allFinite()) throw InvalidArgument("ALP: task has a non-finite coordinate");
  double alp = 0.0;
  bool repeat = false;
  GrowingKdTree::Neighbour neighbour;
  if (!rewards_.empty()) {
    neighbour = distinct_tasks_.nearest(task.data(), latest_occurrence_);
    repeat = neighbour.squared_distance == 0.0;
    if (static_cast<int>(rewards_.size()) >= min_history_) {
      alp = std::abs(reward - rewards_[latest_occurrence_[neighbour.id]]);
    }
  }
  rewards_.push_back(reward);
  if (repeat) {
    latest_occurrence_[neighbour.id] = rewards_.size() - 1;
  } else {
    distinct_tasks_.insert(task.data());
    latest_occurrence_.push_back(rewards_.size() - 1);
  }
  return alp;
}

}  // namespace metaacl
