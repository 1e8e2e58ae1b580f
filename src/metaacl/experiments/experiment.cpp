#include "metaacl/experiments/experiment.hpp"

#include <fmt/format.h>

#include <atomic>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/atomic_file.hpp"
#include "metaacl/experiments/executor.hpp"
#include "metaacl/experiments/experiment_run.hpp"
#include "metaacl/experiments/student_factory.hpp"

namespace metaacl {
namespace {

void check_same_config(store::ExperimentStore& store, const ExperimentConfig& config,
                       const std::filesystem::path& dir) {
  const auto saved = store.config_json();
  const nlohmann::json current = to_json(config);  // everything that decides results (not `jobs`)
  if (!saved) {
    store.save_config_json(current.dump());
    return;
  }
  nlohmann::json previous = nlohmann::json::parse(*saved);
  if (previous == current) return;
  // A folder written by an earlier version lacks the keys added since: read its configuration
  // back (JSON is YAML), so that they take their defaults, and compare again.
  try {
    previous = to_json(parse_experiment_config(*saved, (dir / "experiment.db").string()));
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

ConditionConfig classroom_condition(const ExperimentConfig& config) {
  ConditionConfig c;
  c.name = "ALP-GMM";
  c.teacher = "alp-gmm";
  c.random_ratio = config.classroom_random_ratio;
  return c;
}

// Where classroom student i's networks are kept for the runs that fine-tune them.
std::filesystem::path classroom_networks(const std::filesystem::path& dir, int student) {
  return dir / "networks" / fmt::format("classroom-{}.pt", student);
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

}  // namespace

History load_history(const ExperimentConfig& config, store::ExperimentStore& own_store) {
  if (config.history == "classroom")
    return History(own_store.trajectories()).eligible(config.lp_threshold);
  if (!std::filesystem::exists(config.history)) {
    throw InvalidArgument(fmt::format("history: {} does not exist", config.history));
  }
  store::ExperimentStore other(config.history, store::Database::Mode::kReadOnly);
  History history = History(other.trajectories()).eligible(config.lp_threshold);
  if (history.size() == 0)
    throw InvalidArgument(fmt::format("history: {} holds no usable trajectory", config.history));
  return history;
}

ExperimentOutcome run_experiment(const ExperimentConfig& config, const std::filesystem::path& dir,
                                 const ExperimentOptions& options) {
  const bool needs_history = std::any_of(config.conditions.begin(), config.conditions.end(),
                                         [](const ConditionConfig& c) { return c.uses_history(); });
  if (needs_history && config.history != "classroom" && !std::filesystem::exists(config.history)) {
    throw InvalidArgument(
        fmt::format("history: {} does not exist", config.history));  // before writing anything
  }
  std::filesystem::create_directories(dir);
  store::ExperimentStore store(dir / "experiment.db");
  check_same_config(store, config, dir);
  write_file_atomically(dir / "config.resolved.yaml", to_yaml(config));

  const std::set<store::RunKey> finished = store.finished();
  LocalExecutor executor(options.jobs > 0 ? options.jobs : config.jobs);
  ExperimentOutcome outcome;
  std::atomic<bool> stop{false};
  std::atomic<long long> new_runs{0};

  auto run_phase = [&](const std::string& phase, std::vector<RunSpec> all_specs,
                       const History& history) {
    std::vector<RunSpec> todo;
    for (auto& spec : all_specs) {
      if (finished.count(spec.key)) {
        ++outcome.runs_skipped;
      } else {
        todo.push_back(std::move(spec));
      }
    }
    const long long total = static_cast<long long>(all_specs.size());
    std::atomic<long long> done{total - static_cast<long long>(todo.size())};
    std::mutex progress_mutex;
    if (options.on_progress) options.on_progress({phase, done, total, nullptr});
    executor.run(
        todo.size(),
        [&](std::size_t i) {
          const store::RunRecord record = execute_run(config, todo[i], history);
          store.save(record);
          ++done;
          if (options.stop_after_runs >= 0 && ++new_runs >= options.stop_after_runs) stop = true;
          if (options.on_progress) {
            std::lock_guard lock(progress_mutex);
            options.on_progress({phase, done, total, &record});
          }
        },
        &stop);
    outcome.runs_done += done - (total - static_cast<long long>(todo.size()));
  };

  // Classroom phase.
  const ConditionConfig classroom = classroom_condition(config);
  const bool fine_tunes = std::any_of(config.conditions.begin(), config.conditions.end(),
                                      [](const ConditionConfig& c) { return c.fine_tune; });
  if (config.history == "classroom" && config.classroom_students > 0) {
    std::vector<RunSpec> specs;
    for (int i = 0; i < config.classroom_students; ++i) {
      RunSpec spec;
      spec.key = {"classroom", classroom.name, i};
      // Paired (trying AGAIN): the same student and seed as test run i, so that the classroom
      // run is the first part of that student's ALP-GMM run.
      spec.student = config.classroom_paired
                         ? draw_student(config, "test", i, config.test_types)
                         : draw_student(config, "classroom", i, config.classroom_types);
      spec.seed = run_seed(config.seed, config.classroom_paired ? "test" : "classroom", i);
      spec.condition = &classroom;
      spec.budget = config.classroom_budget > 0 ? config.classroom_budget : config.budget;
      spec.record_trajectory = true;
      if (fine_tunes) spec.save_networks_to = classroom_networks(dir, i);
      specs.push_back(std::move(spec));
    }
    run_phase("classroom", std::move(specs), History());
    if (stop) return outcome;
  }

  // Test phase: every condition on the same students (type and teacher seed).
  const History history = needs_history ? load_history(config, store) : History();
  const bool shares_history =
      std::any_of(config.conditions.begin(), config.conditions.end(), [](const ConditionConfig& c) {
        return c.uses_history() && c.selection != PriorSelection::kSelf;
      });
  if (shares_history && history.size() == 0) {
    throw InvalidArgument(
        fmt::format("the classroom produced no usable trajectory: none of its {} students had a "
                    "GMM with a Gaussian of LP above meta.lp_threshold = {} ({}). ALP-GMM fits "
                    "every alp_gmm.fit_rate = {} episodes, so a student with few, long episodes "
                    "(Box2D walkers run up to 2000 steps) may have none. The classroom runs are "
                    "saved; in a new --out folder give the students a larger budget "
                    "(classroom.budget, or a smaller scale), or a smaller alp_gmm.fit_rate or "
                    "meta.lp_threshold",
                    config.classroom_students, config.lp_threshold,
                    classroom_progress(store.trajectories()), config.alp_gmm_fit_rate));
  }
  std::vector<RunSpec> specs;
  for (const auto& condition : config.conditions) {
    for (int j = 0; j < config.test_students; ++j) {
      RunSpec spec;
      spec.key = {"test", condition.name, j};
      spec.student = draw_student(config, "test", j, config.test_types);
      spec.seed = run_seed(config.seed, "test", j);
      spec.condition = &condition;
      spec.budget = config.condition_budget(condition);
      spec.keep_samples = j == 0;
      if (condition.fine_tune) spec.load_networks_from = classroom_networks(dir, j);
      specs.push_back(std::move(spec));
    }
  }
  run_phase("test", std::move(specs), history);
  outcome.complete = !stop;
  return outcome;
}

}  // namespace metaacl
