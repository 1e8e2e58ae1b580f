// Running an experiment on a Slurm cluster (`metaacl run --executor slurm`), from a login node.
//
// submit_to_slurm prepares DIR exactly as the local runner does (refusing a changed
// configuration), then writes under DIR/slurm/ and submits, for the runs not yet finished:
//   classroom-<n>.sh  an array job, one task per classroom run
//   test-<n>.sh       an array job, one task per test run, --dependency=afterok on the
//                     classroom job (none when the classroom is finished or H comes from
//                     another experiment)
//   collect-<n>.sh    one job after both: imports the record files, writes the report, plots
// where <n> numbers the submission (a resubmission writes new files, so a requeued task of
// an earlier one still finds its own list). Task i of an array reads line i of its
// <phase>-<n>.tasks and runs `metaacl run-task`: the same code as the local runner, resuming
// from its checkpoint, writing its record file and never the database. Each script asks for
// SIGTERM 120 s before the time limit (--signal=B:TERM@120); the task then checkpoints and
// exits with 75, and the script requeues it (--requeue), so it resumes where it stopped.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "metaacl/experiments/config.hpp"
#include "metaacl/store/experiment_store.hpp"

namespace metaacl {

struct SlurmOptions {
  std::string partition;                // --partition (empty: the cluster's default)
  std::string time;                     // --time, e.g. 08:00:00 (empty: the partition's default)
  int cpus_per_task = 1;                // --cpus-per-task
  std::string mem;                      // --mem, e.g. 4G (empty: the default)
  std::string account;                  // --account (empty: none)
  std::vector<std::string> extra_args;  // more sbatch options, each as given ("--qos=long")
  int signal_seconds = 120;             // SIGTERM this long before the time limit
  bool dry_run = false;           // write the scripts and print the sbatch lines, submit nothing
  std::filesystem::path metaacl;  // the binary the tasks run (absolute)
  std::string sbatch = "sbatch";
};

struct SlurmJob {
  std::string phase;   // classroom, test or collect
  std::string job_id;  // empty in a dry run
  int tasks = 0;       // array size (collect: 1)
  std::filesystem::path script;
  std::filesystem::path task_list;  // empty for collect
  std::string command;              // the sbatch command line
};

struct SlurmSubmission {
  int number = 0;
  std::vector<SlurmJob> jobs;
};

// Throws InvalidArgument for a bad option, or naming sbatch's message when it refuses.
SlurmSubmission submit_to_slurm(const ExperimentConfig& config, const std::filesystem::path& dir,
                                const SlurmOptions& options);

// The submissions recorded in DIR/slurm/submissions.json (oldest first).
std::vector<SlurmSubmission> read_submissions(const std::filesystem::path& dir);

// Line `index` of a task list written by submit_to_slurm.
store::RunKey read_task(const std::filesystem::path& task_list, int index);

}  // namespace metaacl
