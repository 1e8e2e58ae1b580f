#include "metaacl/core/task_space.hpp"

#include <fmt/format.h>

#include <cmath>

#include "metaacl/core/error.hpp"

namespace metaacl {

TaskSpace::TaskSpace(std::vector<TaskDimension> dimensions) : dimensions_(std::move(dimensions)) {
  if (dimensions_.empty()) throw InvalidArgument("task space: needs at least one dimension");
  lows_.resize(size());
  highs_.resize(size());
  for (int d = 0; d < size(); ++d) {
    const auto& dim = dimensions_[d];
    if (!std::isfinite(dim.low) || !std::isfinite(dim.high) || !(dim.low < dim.high)) {
      throw InvalidArgument(
          fmt::format("task space: dimension '{}' has bounds [{}, {}]; need low < high", dim.name,
                      dim.low, dim.high));
    }
    if (!std::isfinite(dim.high - dim.low)) {  // ±1e308: every draw would overflow to inf
      throw InvalidArgument(
          fmt::format("task space: dimension '{}' has bounds [{}, {}]: its width overflows a "
                      "double",
                      dim.name, dim.low, dim.high));
    }
    lows_[d] = dim.low;
    highs_[d] = dim.high;
  }
}

Task TaskSpace::clip(const Task& task) const { return task.cwiseMax(lows_).cwiseMin(highs_); }

bool TaskSpace::contains(const Task& task) const {
  if (task.size() != size()) return false;
  for (int d = 0; d < size(); ++d) {
    if (!(task[d] >= lows_[d] && task[d] <= highs_[d])) return false;  // also rejects NaN
  }
  return true;
}

void TaskSpace::check_contains(const Task& task) const {
  if (task.size() != size()) {
    throw InvalidArgument(
        fmt::format("task has {} dimensions; the task space has {}", task.size(), size()));
  }
  for (int d = 0; d < size(); ++d) {
    if (!(task[d] >= lows_[d] && task[d] <= highs_[d])) {
      throw InvalidArgument(fmt::format("task dimension '{}' = {} is outside [{}, {}]",
                                        dimensions_[d].name, task[d], lows_[d], highs_[d]));
    }
  }
}

Task TaskSpace::sample_uniform(Rng& rng) const {
  Task task(size());
  for (int d = 0; d < size(); ++d) task[d] = rng.uniform(lows_[d], highs_[d]);
  return task;
}

}  // namespace metaacl
