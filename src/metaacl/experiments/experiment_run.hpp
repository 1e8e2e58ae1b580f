// One run of an experiment: a student (its type drawn from the run's seed) trained by one
// condition's teacher, recorded as a store::RunRecord. A pure function of its inputs.
#pragma once

#include <cstdint>

#include "metaacl/experiments/config.hpp"
#include "metaacl/meta/history.hpp"
#include "metaacl/store/experiment_store.hpp"

namespace metaacl {

struct RunSpec {
  store::RunKey key;
  int student_type = 0;
  std::uint64_t seed = 0;  // the teacher's seed
  const ConditionConfig* condition = nullptr;
  bool record_trajectory = false;  // classroom runs
  bool keep_samples = false;       // keep every 10th sampled task (for the plots)
};

// The seeded derivations: results never depend on the order or the number of threads.
std::uint64_t run_seed(std::uint64_t experiment_seed, const std::string& phase, int student);
int run_student_type(const ExperimentConfig& config, const std::string& phase, int student);

// `history` is the eligible H (already filtered), used by again/in conditions.
store::RunRecord execute_run(const ExperimentConfig& config, const RunSpec& spec,
                             const History& history);

}  // namespace metaacl
