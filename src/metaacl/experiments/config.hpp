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
#include "metaacl/teachers/niche_curriculum.hpp"

namespace metaacl {

struct ConditionConfig {
  std::string name;                                     // as shown in reports, e.g. "AGAIN-R"
  std::string teacher = "alp-gmm";                      // random | alp-gmm | adr | again | in
  CurriculumMode curriculum = CurriculumMode::kReward;  // again, in
  PriorSelection selection = PriorSelection::kKnowledgeComponents;  // again, in
  double random_ratio = 0.1;       // alp-gmm ρ_rnd; again/in ρ_high while pre-training
  double random_ratio_low = 0.02;  // again ρ_low
  double history_portion = 1.0;    // again, in: share of H used (classroom-size experiment)
  std::vector<double> adr_steps = {0.05, 0.1};
  double adr_threshold = 1.0;  // normalised reward
  int adr_queue = 10;
  double adr_boundary_probability = 0.5;
  bool uses_history() const { return teacher == "again" || teacher == "in"; }
};

struct ExperimentConfig {
  std::string name;
  std::uint64_t seed = 1;
  std::string env = "toy";
  ToyVariant toy_variant = ToyVariant::kV1;
  long long budget = 200000;
  long long eval_every = 10000;
  long long pretest_at = 20000;  // K_pre
  // The meta-learning settings.
  double lp_threshold = 0.2;  // δ_LP
  int knn = 5;                // k of the KC-based selection
  int reward_window = 10;     // IN-R window
  int time_period = 250;      // IN-T period
  // Classroom phase: ALP-GMM students whose trajectories make H.
  int classroom_students = 128;
  std::string classroom_types = "random";  // random | each (student i has type i mod types)
  double classroom_random_ratio = 0.1;
  std::string history = "classroom";  // "classroom" or another experiment's .db file
  // Test phase.
  int test_students = 48;
  std::vector<ConditionConfig> conditions;
  std::string baseline = "ALP-GMM";
  int jobs = 0;  // 0: all cores
};

// Reads and validates a file; `overrides` are "dotted.key=value" pairs applied first
// (a condition is addressed by its name: conditions.AGAIN-R.random_ratio_low=0.05).
ExperimentConfig load_experiment_config(const std::filesystem::path& path,
                                        const std::vector<std::string>& overrides = {});
ExperimentConfig parse_experiment_config(const std::string& yaml_text, const std::string& source,
                                         const std::vector<std::string>& overrides = {});

nlohmann::json to_json(const ExperimentConfig& config);
std::string to_yaml(const ExperimentConfig& config);

}  // namespace metaacl
