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

History online_history(const ExperimentConfig& config, const std::vector<Trajectory>& trajectories,
                       int wave) {
  std::vector<Trajectory> earlier;
  for (const Trajectory& t : trajectories) {
    if (online_wave_of(config, t.id) < wave) earlier.push_back(t);
  }
  return History(std::move(earlier)).eligible(config.lp_threshold);
}

OnlineHistories::OnlineHistories(const ExperimentConfig& config, store::ExperimentStore& store,
                                 int wave) {
  for (const ConditionConfig& condition : config.conditions) {
    if (!condition.uses_history()) continue;
    histories_.emplace(condition.name,
                       online_history(config, store.test_trajectories(condition.name), wave));
  }
}

const History& OnlineHistories::of(const std::string& condition) const {
  const auto found = histories_.find(condition);
  return found == histories_.end() ? none_ : found->second;
}

}  // namespace metaacl
