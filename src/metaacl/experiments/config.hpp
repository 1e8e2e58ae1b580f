// An experiment file (YAML): the environment, the classroom phase that builds the history H,
// the test phase, and the conditions (teachers) compared on the same test students.
// Every key is checked: an unknown key, a wrong type or a value out of range is an error that
// names the file, the key and the value.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "metaacl/envs/toy/toy_env.hpp"
#include "metaacl/meta/history.hpp"
#include "metaacl/store/experiment_store.hpp"
#include "metaacl/students/sac/sac_config.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {

struct ConditionConfig {
  std::string name;  // as shown in reports, e.g. "AGAIN-R"
  // The teacher (key teacher) and its options (teachers/teacher_options.cpp: the keys, their
  // bounds, and which teacher takes which).
  TeacherOptions teacher;
  PriorSelection selection = PriorSelection::kKnowledgeComponents;  // again, in
  double history_portion = 1.0;  // again, in: share of H used (classroom-size experiment)
  long long budget = 0;          // 0: the experiment's budget
  bool fine_tune = false;        // DRL: start from the paired classroom student's networks
  bool uses_history() const { return teacher.uses_history(); }
};

struct ExperimentConfig {
  std::string name;
  std::uint64_t seed = 1;
  std::string env = "toy";  // toy | parkour | bipedal-walker: its family is env_family(*this)
  ToyVariant toy_variant = ToyVariant::kV1;
  // Box2D envs: the bodies students are drawn from (parkour: walker, climber; bipedal-walker:
  // walker, short-walker) and leg_s (< 0: drawn per student as round(U(0.5, 1), 2)).
  std::vector<std::string> bodies;
  double leg_scale = 1.0;
  SacConfig sac;
  // Divides every budget (budget, eval_every, pretest_at, classroom and condition budgets) and
  // the student counts (at least 2 remain), for a reduced run of a large experiment.
  double scale = 1.0;
  long long budget = 200000;
  long long eval_every = 10000;
  long long pretest_at = 20000;  // K_pre
  // The meta-learning settings (meta.lp_threshold, meta.knn).
  double lp_threshold = 0.2;  // δ_LP
  int knn = 5;                // k of the KC-based selection
  // The teacher options an experiment gives once for every condition and the classroom, under
  // alp_gmm: (fit_rate, bootstrap, k_max, criterion; in episodes, not scaled: a reduced Box2D
  // run whose students play few episodes can lower them) and meta: (reward_window,
  // time_period): the options of teachers/teacher_options.cpp whose section says so.
  TeacherOptions shared_teacher;
  // Classroom phase: ALP-GMM students whose trajectories make H.
  int classroom_students = 128;
  std::string classroom_types = "random";  // random | each (student i has type i mod types)
  double classroom_random_ratio = 0.1;
  long long classroom_budget = 0;  // 0: the experiment's budget
  // Trying AGAIN: one classroom run per test student, of the same student and seed as the
  // test phase's runs; conditions with `selection: self` take their priors from it.
  bool classroom_paired = false;
  // "classroom", another experiment's folder or .db file, or "online": no classroom; the test
  // students are taught in waves of `online_wave` (index order), and each condition's H holds
  // the trajectories of its own students of the earlier waves (docs/beyond.md).
  std::string history = "classroom";
  // Test phase.
  int test_students = 48;
  std::string test_types = "random";  // random | each
  int online_wave = 8;                // test.wave: students per wave of an online history
  std::vector<ConditionConfig> conditions;
  std::string baseline = "ALP-GMM";
  int jobs = 0;  // 0: all cores
  // Mid-run checkpoints every this many budget units (0: off); like `jobs`, it does not change
  // results, so it is not part of the saved configuration. Default: the env family's
  // (EnvFamily::default_checkpoint_every: Box2D 250,000 env steps, toy off).
  long long checkpoint_every = -1;
  // Whom the folder's files are written for (experiment_identity): the hash of the configuration
  // text saved in experiment.db when the folder was made, set by parse_saved_config and
  // open_experiment; 0 for a configuration not read from a folder. Never recomputed from today's
  // serialiser, so an upgrade keeps every record, snapshot and checkpoint (docs/decisions.md).
  std::uint64_t identity = 0;

  bool classroom_history() const { return history == "classroom"; }
  bool online_history() const { return history == "online"; }
  long long condition_budget(const ConditionConfig& c) const {
    return c.budget > 0 ? c.budget : budget;
  }
};

// Reads and validates a file; `overrides` are "dotted.key=value" pairs applied first
// (a condition is addressed by its name: conditions.AGAIN-R.random_ratio_low=0.05).
ExperimentConfig load_experiment_config(const std::filesystem::path& path,
                                        const std::vector<std::string>& overrides = {});
ExperimentConfig parse_experiment_config(const std::string& yaml_text, const std::string& source,
                                         const std::vector<std::string>& overrides = {});

// The configuration saved in a results folder (to_json's text), read by the same parser.
ExperimentConfig parse_saved_config(const std::string& json_text, const std::string& source);
// That of the database at `db`; InvalidArgument when it has none.
ExperimentConfig read_saved_config(store::ExperimentStore& store, const std::filesystem::path& db);

// The experiment's task space (a Box2D world's does not depend on the body).
TaskSpace task_space_of(const ExperimentConfig& config);

nlohmann::json to_json(const ExperimentConfig& config);
std::string to_yaml(const ExperimentConfig& config);

}  // namespace metaacl
