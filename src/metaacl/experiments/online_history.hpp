// An online history (`history: online`, docs/beyond.md): no classroom; the test students are
// taught in waves of `test.wave` students, in index order (each student is drawn from the
// experiment's seed), and a run of wave w of a condition that uses H sees the eligible
// trajectories of that condition's own students of waves 0 .. w-1. Every run of a wave sees the
// same H, so results do not depend on --jobs.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "metaacl/experiments/experiment_plan.hpp"
#include "metaacl/meta/history.hpp"
#include "metaacl/store/experiment_store.hpp"

namespace metaacl {

int online_wave_count(const ExperimentConfig& config);
int online_wave_of(const ExperimentConfig& config, int student);

// The test runs of wave `wave`, every condition's, in the plan's order.
std::vector<const RunSpec*> online_wave_runs(const ExperimentPlan& plan,
                                             const ExperimentConfig& config, int wave);

// The eligible trajectories of the students of waves before `wave`.
History online_history(const ExperimentConfig& config, const std::vector<Trajectory>& trajectories,
                       int wave);

// The H of wave `wave` of every condition that uses one, from the trajectories `store` holds.
class OnlineHistories {
 public:
  OnlineHistories(const ExperimentConfig& config, store::ExperimentStore& store, int wave);
  // An empty History for a condition that uses none.
  const History& of(const std::string& condition) const;

 private:
  std::map<std::string, History> histories_;
  History none_;
};

}  // namespace metaacl
