#include "metaacl/experiments/experiment.hpp"

#include <fmt/format.h>

#include <atomic>
#include <mutex>

#include "metaacl/core/error.hpp"
#include "metaacl/core/fingerprint.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/experiments/env_family.hpp"
#include "metaacl/experiments/executor.hpp"
#include "metaacl/experiments/experiment_plan.hpp"
#include "metaacl/experiments/online_history.hpp"
#include "metaacl/experiments/run_checkpoint.hpp"
#include "metaacl/experiments/run_files.hpp"

namespace metaacl {
namespace {

// Refuses a folder whose saved configuration differs from `config` in anything that decides
// results; `saved` is empty for a new experiment.
void check_same_config(const std::optional<std::string>& saved, const ExperimentConfig& config,
                       const std::filesystem::path& dir) {
  if (!saved) return;
  const nlohmann::json current = to_json(config);  // everything that decides results (not `jobs`)
  nlohmann::json previous = nlohmann::json::parse(*saved, nullptr, /*allow_exceptions=*/false);
  if (previous.is_discarded()) {
    throw InvalidArgument(fmt::format(
        "{}: table config, row 'resolved' is not JSON; the database was changed by hand or is "
        "damaged",
        store::database_in(dir).string()));
  }
  if (previous == current) return;
  // A folder written by an earlier version saved another text (keys added since are missing,
  // a condition lists every teacher's options): read it back as saved configurations are read,
  // so that missing keys take their defaults, and compare again.
  try {
    previous = to_json(parse_saved_config(*saved, store::database_in(dir).string()));
  } catch (const InvalidArgument&) {
  }
  if (previous == current) return;
  const nlohmann::json difference = nlohmann::json::diff(previous, current);
  throw InvalidArgument(fmt::format(
      "{} holds an experiment with a different configuration ({} at {}); "
      "resume it with the same file and --set values, or use another --out",
      dir.string(), difference.empty() ? "a change" : difference[0].value("op", "change"),
      difference.empty() ? "?" : difference[0].value("path", "?")));
}

bool needs_history(const ExperimentConfig& config) {
  return std::any_of(config.conditions.begin(), config.conditions.end(),
                     [](const ConditionConfig& c) { return c.uses_history(); });
}

// What the classroom's ALP-GMM runs saw, for the error when none of them is usable: the GMM
// fits per student and the largest Gaussian LP among them.
std::string classroom_progress(const std::vector<Trajectory>& trajectories) {
  std::vector<std::string> fits;
  double largest_lp = 0.0;
  for (const Trajectory& t : trajectories) {
    fits.push_back(std::to_string(t.fits.size()));
    largest_lp = std::max(largest_lp, t.largest_lp());
  }
  return fmt::format("GMM fits per student: {}; the largest Gaussian LP: {:.3f}",
                     fmt::join(fits, ", "), largest_lp);
}

// The eligible H of the test phase; refuses one that the conditions cannot select from.
History test_history(const ExperimentConfig& config, const std::vector<Trajectory>& trajectories) {
  if (!needs_history(config)) return History();
  History history = History(trajectories).eligible(config.lp_threshold);
  const bool shares_history =
      std::any_of(config.conditions.begin(), config.conditions.end(), [](const ConditionConfig& c) {
        return c.uses_history() && c.selection != PriorSelection::kSelf;
      });
  if (!shares_history || history.size() > 0) return history;
  if (!config.classroom_history())
    throw InvalidArgument(fmt::format("history: {} holds no usable trajectory", config.history));
  throw InvalidArgument(
      fmt::format("the classroom produced no usable trajectory: none of its {} students had a "
                  "GMM with a Gaussian of LP above meta.lp_threshold = {} ({}). ALP-GMM fits "
                  "every alp_gmm.fit_rate = {} episodes, so a student with few, long episodes "
                  "(Box2D walkers run up to 2000 steps) may have none. The classroom runs are "
                  "saved; in a new --out folder give the students a larger budget "
                  "(classroom.budget, or a smaller scale), or a smaller alp_gmm.fit_rate or "
                  "meta.lp_threshold",
                  config.classroom_students, config.lp_threshold, classroom_progress(trajectories),
                  config.shared_teacher.get<int>("fit_rate")));
}

CheckpointPolicy checkpoint_policy(const ExperimentConfig& config, const std::filesystem::path& dir,
                                   const store::RunKey& key, const std::atomic<bool>* interrupt) {
  CheckpointPolicy policy;
  policy.dir = checkpoint_dir(dir, key);
  policy.every = config.checkpoint_every;
  policy.interrupt = interrupt;
  return policy;
}

// Runs `spec` with checkpoints and hands the record to `commit`; the run's checkpoints and
// its last error go once the record is committed. A failure is kept in the run's error file.
template <class Commit>
void run_and_commit(const ExperimentConfig& config, const std::filesystem::path& dir,
                    const RunSpec& spec, const History& history, const std::atomic<bool>* interrupt,
                    Commit&& commit) {
  store::RunRecord record;
  try {
    record =
        execute_run(config, spec, history, checkpoint_policy(config, dir, spec.key, interrupt));
  } catch (const RunInterrupted&) {
    throw;
  } catch (const std::exception& e) {
    write_error_file(dir, spec.key, e.what());
    throw;
  }
  commit(record);
  std::filesystem::remove_all(checkpoint_dir(dir, spec.key));
  std::filesystem::remove(error_file(dir, spec.key));
}

// Tells options.on_resume, if set, the checkpoint the run of `key` resumes from, if any
// (under `mutex`, which serialises the callbacks).
void report_resume(const ExperimentOptions& options, const std::filesystem::path& dir,
                   const store::RunKey& key, std::mutex& mutex) {
  if (!options.on_resume) return;
  if (const auto step = latest_checkpoint_steps(checkpoint_dir(dir, key))) {
    std::lock_guard lock(mutex);
    options.on_resume(key, *step);
  }
}

// Every run of `plan`'s phase `phase`.
std::vector<const RunSpec*> whole_phase(const ExperimentPlan& plan, store::Phase phase) {
  std::vector<const RunSpec*> specs;
  for (const RunSpec& spec : plan.phase(phase)) specs.push_back(&spec);
  return specs;
}

}  // namespace

std::filesystem::path history_database(const ExperimentConfig& config) {
  const std::filesystem::path path(config.history);
  return store::database_of(path);
}

std::string lost_log_warning(const std::filesystem::path& dir_or_db) {
  const std::filesystem::path db = store::database_of(dir_or_db);
  if (!store::write_ahead_log_missing(db)) return "";
  std::size_t finished = 0;
  try {
    finished = store::ExperimentStore(db, store::Database::Mode::kReadOnly).finished().size();
  } catch (const std::exception&) {
  }
  return fmt::format(
      "{} was not closed by the process that wrote it (a crash) and its write-ahead log {}-wal "
      "is not beside it: the {} finished runs it holds are read, runs finished after its last "
      "checkpoint were in the missing file. Put {}-wal back beside it to recover them, or "
      "resume with metaacl run, which computes them again (record files under records/ are "
      "imported); nothing is deleted",
      db.string(), db.filename().string(), finished, db.filename().string());
}

void check_history_source(const ExperimentConfig& config) {
  if (!needs_history(config) || config.classroom_history() || config.online_history()) return;
  std::filesystem::path db;
  try {
    db = store::existing_database(config.history);
  } catch (const InvalidArgument& error) {
    throw InvalidArgument(fmt::format("history: {}", error.what()));
  }
  try {
    store::ExperimentStore other(db, store::Database::Mode::kReadOnly);
    if (other.trajectories().empty())
      throw InvalidArgument(fmt::format("history: {} holds no classroom trajectory", db.string()));
  } catch (const store::StoreError& error) {
    throw InvalidArgument(fmt::format("history: {}", error.what()));
  }
}

std::vector<Trajectory> history_trajectories(const ExperimentConfig& config,
                                             store::ExperimentStore& own_store) {
  if (config.classroom_history()) return own_store.trajectories();
  store::ExperimentStore other(history_database(config), store::Database::Mode::kReadOnly);
  return other.trajectories();
}

OpenedExperiment open_experiment(const ExperimentConfig& config, const std::filesystem::path& dir) {
  // Before writing anything: the history, and the configuration of an existing folder (read
  // only, so a refused command leaves the folder byte for byte as it was).
  check_history_source(config);
  env_family(config).require_students();
  const auto db = store::database_in(dir);
  if (std::filesystem::exists(db)) {
    store::ExperimentStore existing(db, store::Database::Mode::kReadOnly);
    check_same_config(existing.config_json(), config, dir);
  }
  FolderLock lock = FolderLock::take(dir);  // creates DIR
  auto store = std::make_unique<store::ExperimentStore>(db);
  const auto saved = store->config_json();  // again, now that this process is the only writer
  check_same_config(saved, config, dir);
  ExperimentConfig bound = config;
  const std::string text = saved ? *saved : to_json(config).dump();
  if (!saved) store->save_config_json(text);
  bound.identity = fingerprint_hash(text);
  write_file_atomically(dir / "config.resolved.yaml", to_yaml(bound));
  import_record_files(dir, *store, bound);
  return {std::move(lock), std::move(store), std::move(bound)};
}

ExperimentOutcome run_experiment(const ExperimentConfig& given, const std::filesystem::path& dir,
                                 const ExperimentOptions& options) {
  const OpenedExperiment opened = open_experiment(given, dir);
  const ExperimentConfig& config = opened.config;
  store::ExperimentStore& store = *opened.store;
  const ExperimentPlan plan = plan_experiment(config, dir);
  const std::set<store::RunKey> finished = store.finished();
  LocalExecutor executor(options.jobs > 0 ? options.jobs : config.jobs);
  ExperimentOutcome outcome;
  std::atomic<bool> stop{false};
  std::atomic<long long> new_runs{0};

  // Runs `specs`, some of phase `phase`'s runs, each with the H `history_of` gives it; `done`
  // counts the phase's finished runs.
  auto run_specs = [&](store::Phase phase, const std::vector<const RunSpec*>& specs,
                       const std::function<const History&(const RunSpec&)>& history_of,
                       std::atomic<long long>& done) {
    const long long total = static_cast<long long>(plan.phase(phase).size());
    std::vector<const RunSpec*> todo;
    for (const RunSpec* spec : specs) {
      if (finished.count(spec->key)) {
        ++outcome.runs_skipped;
        ++done;
      } else {
        todo.push_back(spec);
      }
    }
    std::mutex progress_mutex;
    if (options.on_progress) options.on_progress({phase, done, total, nullptr});
    executor.run(
        todo.size(),
        [&](std::size_t i) {
          report_resume(options, dir, todo[i]->key, progress_mutex);
          run_and_commit(
              config, dir, *todo[i], history_of(*todo[i]), options.interrupt,
              [&](const store::RunRecord& record) {
                store.save(record);
                ++done;
                if (options.stop_after_runs >= 0 && ++new_runs >= options.stop_after_runs)
                  stop = true;
                std::lock_guard lock(progress_mutex);
                ++outcome.runs_done;
                if (options.on_progress) options.on_progress({phase, done, total, &record});
              });
        },
        &stop);
  };

  if (!plan.classroom_runs.empty()) {
    const History none;
    std::atomic<long long> done{0};
    run_specs(
        store::Phase::kClassroom, whole_phase(plan, store::Phase::kClassroom),
        [&](const RunSpec&) -> const History& { return none; }, done);
    if (stop) return outcome;
  }
  std::atomic<long long> done{0};
  if (config.online_history()) {
    // Wave after wave: a wave's runs see the trajectories of the waves before it.
    OnlineHistories histories(config, store);
    for (int wave = 0; wave < online_wave_count(config) && !stop; ++wave) {
      histories.advance_to(wave);
      run_specs(
          store::Phase::kTest, online_wave_runs(plan, config, wave),
          [&](const RunSpec& spec) -> const History& { return histories.of(spec.condition->name); },
          done);
    }
  } else {
    const History history = test_history(config, history_trajectories(config, store));
    run_specs(
        store::Phase::kTest, whole_phase(plan, store::Phase::kTest),
        [&](const RunSpec&) -> const History& { return history; }, done);
  }
  outcome.complete = !stop;
  return outcome;
}

void run_experiment_task(const ExperimentConfig& config, const std::filesystem::path& dir,
                         const store::RunKey& key, const std::atomic<bool>* interrupt) {
  if (config.online_history())
    throw InvalidArgument("history: online runs with metaacl run only (its waves are chained)");
  const ExperimentPlan plan = plan_experiment(config, dir);
  const RunSpec* spec = plan.find(key);
  if (!spec) {
    throw InvalidArgument(fmt::format("{}: the experiment has no run {}/{}/{}", dir.string(),
                                      key.phase, key.condition, key.student));
  }
  History history;
  if (key.phase == store::Phase::kTest && needs_history(config)) {
    // A missing, damaged or foreign snapshot is the folder's to fix (submit again), not this
    // run's failure: no error file.
    const std::vector<Trajectory> trajectories = read_history_files(dir, config);
    try {
      history = test_history(config, trajectories);
    } catch (const std::exception& e) {
      write_error_file(dir, key, e.what());
      throw;
    }
  }
  const std::uint64_t identity = experiment_identity(config);
  run_and_commit(config, dir, *spec, history, interrupt,
                 [&](const store::RunRecord& record) { write_record_file(dir, record, identity); });
}

}  // namespace metaacl
