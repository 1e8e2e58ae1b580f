#include "metaacl/teachers/adr.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "metaacl/core/error.hpp"

namespace metaacl {

std::optional<AdrStepsProblem> adr_steps_problem(const std::vector<double>& steps,
                                                 const TaskSpace& space) {
  if (static_cast<int>(steps.size()) != space.size()) {
    return AdrStepsProblem{
        -1, fmt::format("= [{}] has {} entries: give one step per task dimension ({})",
                        fmt::join(steps, ", "), steps.size(), space.size())};
  }
  for (int d = 0; d < space.size(); ++d) {
    const double width = space.highs()[d] - space.lows()[d];
    if (!(steps[d] > 0.0 && steps[d] < width)) {
      return AdrStepsProblem{d, fmt::format("= {} must be in (0, {}) (the width of {})", steps[d],
                                            width, space.dimensions()[d].name)};
    }
  }
  return std::nullopt;
}

AdrTeacher::AdrTeacher(TaskSpace space, AdrOptions options, std::uint64_t seed)
    : space_(std::move(space)), options_(std::move(options)), rng_(Rng(seed).split("adr")) {
  const int dims = space_.size();
  // The box starts inside the task space (the published Parkour code could start outside it).
  space_.check_contains(options_.initial_task);
  if (const auto problem = adr_steps_problem(options_.step_sizes, space_)) {
    const std::string key =
        problem->index < 0 ? "adr_steps" : fmt::format("adr_steps[{}]", problem->index);
    throw InvalidArgument(fmt::format("ADR: {} {}", key, problem->what));
  }
  if (options_.queue_length < 1)
    throw InvalidArgument(fmt::format("ADR: queue length {} < 1", options_.queue_length));
  low_ = high_ = options_.initial_task;
  low_queues_.assign(dims, RewardWindow(options_.queue_length));
  high_queues_.assign(dims, RewardWindow(options_.queue_length));
}

Task draw_adr_start(const TaskSpace& space, AdrStart rule, std::uint64_t seed) {
  Rng rng = Rng(seed).split("adr-start");
  Task start(space.size());
  if (rule == AdrStart::kUniformRounded) {
    start = (space.sample_uniform(rng) * 100).array().round() / 100;
    return space.clip(start);
  }
  for (int d = 0; d < space.size(); ++d)
    start[d] = rng.bernoulli(0.5) ? space.highs()[d] : space.lows()[d];
  return start;
}

Task AdrTeacher::sample() {
  record_origin(TaskOrigin::kRandom);
  Task task(space_.size());
  for (int d = 0; d < space_.size(); ++d) task[d] = rng_.uniform(low_[d], high_[d]);
  if (rng_.uniform() < options_.boundary_probability) {
    const int d = static_cast<int>(rng_.below(space_.size()));
    const bool low_capped = low_[d] <= space_.lows()[d];
    const bool high_capped = high_[d] >= space_.highs()[d];
    if (!low_capped && !high_capped) {
      task[d] = rng_.uniform() < 0.5 ? low_[d] : high_[d];
    } else if (!low_capped) {
      task[d] = low_[d];
    } else if (!high_capped) {
      task[d] = high_[d];
    }  // both capped: keep the uniform value
  }
  return task;
}

void AdrTeacher::feed(RewardWindow& queue, double reward, double& bound, double step,
                      double limit) {
  queue.push(reward);
  if (!queue.reached(options_.reward_threshold)) return;
  bound = step < 0 ? std::max(bound + step, limit) : std::min(bound + step, limit);
  queue.clear();
}

void AdrTeacher::update(const Task& task, double reward) {
  check_teacher_update(space_, task, reward);
  for (int d = 0; d < space_.size(); ++d) {
    // A task on a degenerate side feeds both queues.
    if (task[d] == low_[d])
      feed(low_queues_[d], reward, low_[d], -options_.step_sizes[d], space_.lows()[d]);
    if (task[d] == high_[d])
      feed(high_queues_[d], reward, high_[d], options_.step_sizes[d], space_.highs()[d]);
  }
}

}  // namespace metaacl
