#include "metaacl/teachers/gaussian_oracle.hpp"

#include <fmt/format.h>

#include <cmath>

#include "metaacl/core/error.hpp"

namespace metaacl {

GaussianOracleTeacher::GaussianOracleTeacher(TaskSpace space, GaussianOracleOptions options,
                                             std::uint64_t seed)
    : space_(std::move(space)),
      options_(std::move(options)),
      rng_(Rng(seed).split("oracle")),
      window_(options_.window) {
  if (options_.start.size() != space_.size() || options_.end.size() != space_.size()) {
    throw InvalidArgument("oracle: start and end must have the task space's dimensions");
  }
  if (options_.steps < 1 || options_.window < 1 || !(options_.variance > 0.0)) {
    throw InvalidArgument("oracle: steps and window must be >= 1 and the variance > 0");
  }
}

Task GaussianOracleTeacher::current_mean() const {
  const double t = options_.steps == 1 ? 0.0 : static_cast<double>(index_) / (options_.steps - 1);
  return options_.start + t * (options_.end - options_.start);  // numpy.linspace
}

Task GaussianOracleTeacher::sample() {
  Task task = current_mean();
  const double std = std::sqrt(options_.variance);
  for (int d = 0; d < task.size(); ++d) task[d] += std * rng_.normal();
  return space_.clip(task);
}

void GaussianOracleTeacher::update(const Task& task, double reward) {
  check_teacher_update(space_, task, reward);
  window_.push(reward);
  if (!window_.reached(options_.reward_threshold)) return;
  index_ = std::min(index_ + 1, options_.steps - 1);
  window_.clear();
}

}  // namespace metaacl
