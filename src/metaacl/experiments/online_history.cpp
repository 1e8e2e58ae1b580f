#include "metaacl/experiments/online_history.hpp"

namespace metaacl {

int online_wave_count(const ExperimentConfig& config) {
  return (config.test_students + config.online_wave - 1) / config.online_wave;
}

int online_wave_of(const ExperimentConfig& config, int student) {
  return student / config.online_wave;
}

std::vector<const RunSpec*> online_wave_runs(const ExperimentPlan& plan,
                                             const ExperimentConfig& config, int wave) {
  std::vector<const RunSpec*> runs;
  for (const RunSpec& spec : plan.test_runs) {
    if (online_wave_of(config, spec.key.student) == wave) runs.push_back(&spec);
  }
  return runs;
}

OnlineHistories::OnlineHistories(const ExperimentConfig& config, store::ExperimentStore& store)
    : config_(config), store_(store) {
  for (const ConditionConfig& condition : config.conditions) {
    if (condition.uses_history()) histories_.emplace(condition.name, History());
  }
}

void OnlineHistories::advance_to(int wave) {
  const int first = wave_ * config_.online_wave, end = wave * config_.online_wave;
  for (auto& [condition, history] : histories_) {
    // Trajectories pass the classroom filter one by one: the eligible ones of the new waves
    // follow those of the earlier ones, in student order.
    std::vector<Trajectory> added = store_.test_trajectories(condition, first, end);
    std::erase_if(added, [&](const Trajectory& t) {
      return !passes_classroom_filter(t, config_.lp_threshold);
    });
    history = history.plus(std::move(added));
  }
  wave_ = wave;
}

const History& OnlineHistories::of(const std::string& condition) const {
  const auto found = histories_.find(condition);
  return found == histories_.end() ? none_ : found->second;
}

}  // namespace metaacl
