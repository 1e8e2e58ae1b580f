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

// The H of every condition that uses one, grown wave by wave from the trajectories `store` holds:
// at wave w, the trajectories of the condition's students of waves 0 .. w-1 that pass the
// classroom filter, in student order. Advancing reads only those of the waves since the last.
class OnlineHistories {
 public:
  OnlineHistories(const ExperimentConfig& config, store::ExperimentStore& store);
  // REQUIRES: every run of the waves before `wave` is in the store; `wave` does not go back.
  void advance_to(int wave);
  // The H of the current wave; an empty History for a condition that uses none.
  const History& of(const std::string& condition) const;

 private:
  const ExperimentConfig& config_;
  store::ExperimentStore& store_;
  int wave_ = 0;
  std::map<std::string, History> histories_;
  History none_;
};

}  // namespace metaacl
