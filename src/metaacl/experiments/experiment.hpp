// A whole experiment from its config: the classroom phase (ALP-GMM students whose trajectories
// make H), then every condition on the same test students. Results go to DIR/experiment.db,
// one transaction per finished run; running again on the same DIR continues with what is missing.
#pragma once

#include <filesystem>
#include <functional>

#include "metaacl/experiments/config.hpp"
#include "metaacl/store/experiment_store.hpp"

namespace metaacl {

struct ExperimentProgress {
  std::string phase;
  long long done = 0;  // in this phase, including runs finished before a resume
  long long total = 0;
  const store::RunRecord* record = nullptr;  // the run just finished (null for the initial call)
};

struct ExperimentOptions {
  int jobs = 0;  // parallel runs; 0: the config's jobs, or all cores
  std::function<void(const ExperimentProgress&)> on_progress;
  long long stop_after_runs = -1;  // stop scheduling after this many new runs (interruption tests)
};

struct ExperimentOutcome {
  long long runs_done = 0;     // runs finished by this call
  long long runs_skipped = 0;  // runs found finished in the database
  bool complete = false;
};

ExperimentOutcome run_experiment(const ExperimentConfig& config, const std::filesystem::path& dir,
                                 const ExperimentOptions& options = {});

// The history H a config refers to: its own classroom phase or another experiment's database.
History load_history(const ExperimentConfig& config, store::ExperimentStore& own_store);

}  // namespace metaacl
