// A whole experiment from its config: the classroom phase (ALP-GMM students whose trajectories
// make H), then every condition on the same test students. Results go to DIR/experiment.db,
// one transaction per finished run; running again on the same DIR continues with what is
// missing, each unfinished run from its latest checkpoint (`checkpoint_every`).
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>

#include "metaacl/experiments/config.hpp"
#include "metaacl/experiments/folder_lock.hpp"
#include "metaacl/store/experiment_store.hpp"

namespace metaacl {

struct ExperimentProgress {
  store::Phase phase = store::Phase::kClassroom;
  long long done = 0;  // in this phase, including runs finished before a resume
  long long total = 0;
  const store::RunRecord* record = nullptr;  // the run just finished (null for the initial call)
};

struct ExperimentOptions {
  int jobs = 0;  // parallel runs; 0: the config's jobs, or all cores
  std::function<void(const ExperimentProgress&)> on_progress;
  // Called (from the run's worker thread) before a run starts that continues from a checkpoint,
  // with the run and the env steps (toy: episodes) of that checkpoint.
  std::function<void(const store::RunKey&, long long step)> on_resume;
  long long stop_after_runs = -1;  // stop scheduling after this many new runs (interruption tests)
  // Set from outside (SIGINT, SIGTERM): every run in progress checkpoints at the end of its
  // episode, and run_experiment throws RunInterrupted.
  const std::atomic<bool>* interrupt = nullptr;
};

struct ExperimentOutcome {
  long long runs_done = 0;     // runs finished by this call
  long long runs_skipped = 0;  // runs found finished in the database
  bool complete = false;
};

// The folder as this process writes it: its lock (held as long as this lives) and its store.
struct OpenedExperiment {
  FolderLock lock;
  std::unique_ptr<store::ExperimentStore> store;
  ExperimentConfig config;  // the one given, bound to the folder (its identity set)
};

// Opens (or creates) DIR/experiment.db for `config` as the folder's one writer: refuses a
// folder another process writes or that holds another configuration, writes
// config.resolved.yaml and imports the runs finished elsewhere (record files). Validates the
// history first, so that nothing is written for a bad one.
OpenedExperiment open_experiment(const ExperimentConfig& config, const std::filesystem::path& dir);

ExperimentOutcome run_experiment(const ExperimentConfig& config, const std::filesystem::path& dir,
                                 const ExperimentOptions& options = {});

// One run of the plan, as a Slurm array task computes it: resumes from its checkpoint, writes
// its record file (never the database) and removes the checkpoint; on failure the error goes
// to its error file, then is rethrown. The test phase reads H from the files
// (read_history_files). Throws InvalidArgument when the plan has no such run.
void run_experiment_task(const ExperimentConfig& config, const std::filesystem::path& dir,
                         const store::RunKey& key, const std::atomic<bool>* interrupt = nullptr);

// The database `history:` names: the file, or experiment.db in the folder it names.
std::filesystem::path history_database(const ExperimentConfig& config);
// A warning when DIR/experiment.db (or the .db given) lost its write-ahead log after a crash:
// what it still holds, and how to recover the rest. Empty when all is well.
std::string lost_log_warning(const std::filesystem::path& dir_or_db);

// Refuses a `history:` that is missing, not a metaacl database or without a classroom, naming
// it: called before anything is written.
void check_history_source(const ExperimentConfig& config);

// The trajectories H is drawn from: the experiment's own classroom or the `history:` database.
std::vector<Trajectory> history_trajectories(const ExperimentConfig& config,
                                             store::ExperimentStore& own_store);

}  // namespace metaacl
