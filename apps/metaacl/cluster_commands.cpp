#include "cluster_commands.hpp"

#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cli_checks.hpp"
#include "interrupt.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/experiments/config_snapshot.hpp"
#include "metaacl/experiments/experiment.hpp"
#include "metaacl/experiments/plots.hpp"
#include "metaacl/experiments/report.hpp"
#include "metaacl/experiments/run_checkpoint.hpp"
#include "metaacl/experiments/run_files.hpp"
#include "metaacl/experiments/slurm.hpp"
#include "metaacl/experiments/status.hpp"
#include "metaacl/store/file_read.hpp"

namespace metaacl::cli {
namespace {

constexpr auto kReplaceInvalidUtf8 = nlohmann::json::error_handler_t::replace;

struct TaskOptions {
  std::filesystem::path dir;
  std::filesystem::path tasks;
  int index = 0;
  long long checkpoint_every = -1;  // -1: the config's default
};

struct StatusOptions {
  std::filesystem::path dir;
  bool json = false;
};

void run_task_command(const TaskOptions& options) {
  const store::RunKey key = read_task(options.tasks, options.index);
  ExperimentConfig config = read_config_snapshot(options.dir);
  if (options.checkpoint_every >= 0) config.checkpoint_every = options.checkpoint_every;
  const std::filesystem::path record = record_file(options.dir, key);
  std::error_code ignored;
  if (std::filesystem::exists(std::filesystem::symlink_status(record, ignored))) {
    read_record_file(record, experiment_identity(config));  // refuses a damaged or foreign one
    fmt::print(stderr,
               "metaacl run-task: {}/{}/{} is finished already (record {}); nothing to do\n",
               key.phase, key.condition, key.student, record.string());
    return;
  }
  const auto resumed = latest_checkpoint_steps(checkpoint_dir(options.dir, key));
  fmt::print(stderr, "metaacl run-task: {}/{}/{} of {}{}\n", key.phase, key.condition, key.student,
             options.dir.string(),
             resumed ? fmt::format(", resuming from the checkpoint at step {}", *resumed) : "");
  run_experiment_task(config, options.dir, key, interrupt_flag());
  fmt::print(stderr, "metaacl run-task: finished, record {}\n",
             record_file(options.dir, key).string());
}

void collect_command(const std::filesystem::path& dir) {
  warn_about_lost_log(dir);
  const int imported = import_record_files(dir);
  const ExperimentReport report = build_report(dir);
  write_file_atomically(dir / "report.md", to_markdown(report));
  write_file_atomically(dir / "report.json",
                        to_json(report).dump(2, ' ', false, kReplaceInvalidUtf8) + "\n");
  const auto plots = write_experiment_plots(dir);
  fmt::print(stderr, "collect: {} runs imported; {}, {} and {} plots written\n", imported,
             (dir / "report.md").string(), (dir / "report.json").string(), plots.size());
  std::cout << to_markdown(report);
}

void status_command(const StatusOptions& options) {
  warn_about_lost_log(options.dir);
  const ExperimentStatus status = experiment_status(options.dir);
  if (options.json) {
    // An error text is what the run threw; it may hold bytes that are not UTF-8.
    std::cout << to_json(status).dump(2, ' ', false, kReplaceInvalidUtf8) << "\n";
  } else {
    std::cout << to_text(status);
  }
}

}  // namespace

void register_cluster_commands(CLI::App& app) {
  auto task = std::make_shared<TaskOptions>();
  auto* run_task = app.add_subcommand(
      "run-task", "Compute one run of an experiment (what a Slurm array task runs)");
  run_task->add_option("dir", task->dir, "Experiment folder prepared by metaacl run")
      ->required()
      ->check(CLI::ExistingDirectory);
  run_task->add_option("--tasks", task->tasks, "Task list written by --executor slurm")
      ->required()
      ->check(CLI::ExistingFile);
  run_task->add_option("--index", task->index, "Line of the task list (from 0)")
      ->required()
      ->check(kNonNegativeInteger);
  run_task->add_option("--checkpoint-every", task->checkpoint_every,
                       "Budget units between two checkpoints (default: the experiment's)");
  run_task->callback([task] { run_task_command(*task); });

  auto collect_dir = std::make_shared<std::filesystem::path>();
  auto* collect = app.add_subcommand(
      "collect", "Import the runs finished on a cluster, write report.md, report.json, plots");
  collect->add_option("dir", *collect_dir, "Experiment folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  collect->callback([collect_dir] { collect_command(*collect_dir); });

  auto status_options = std::make_shared<StatusOptions>();
  auto* status = app.add_subcommand(
      "status",
      "Finished, running, pending and failed runs per phase and condition, Slurm jobs, "
      "remaining core-hours");
  status->add_option("dir", status_options->dir, "Experiment folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  status->add_flag("--json", status_options->json, "Print JSON");
  status->callback([status_options] { status_command(*status_options); });
}

}  // namespace metaacl::cli
