// The results table of an experiment: per condition the final score's mean ± std, n, and
// Welch's t-test p-value against a baseline condition (paper: "Welch's t-test at 200k").
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "metaacl/store/experiment_store.hpp"

namespace metaacl {

struct ConditionSummary {
  std::string name;   // "AGAIN-R", or "AGAIN-R [short-walker]" in a per-body report
  std::string group;  // the body in a per-body report, else empty
  std::vector<double> final_scores;
  double mean = 0.0, std = 0.0;
  int n = 0;
  std::optional<double> p_vs_baseline;  // none for the baseline itself or when n < 2
};

struct ExperimentReport {
  std::string experiment;
  std::string baseline;
  std::vector<ConditionSummary> conditions;  // in the config's order
  long long expected_runs_per_condition = 0;
  // What a reader must know to read the table right: a condition whose students chose among
  // fewer than meta.knn trajectories (docs/decisions.md, "meta.knn above the eligible H").
  std::vector<std::string> warnings;
};

// Reads DIR/experiment.db. An experiment whose test students cycle through several bodies
// (test.types: each) is reported per body, each body with its own baseline row; `baseline` empty:
// the config's. Throws InvalidArgument when the folder holds no experiment or the baseline is not a
// condition.
ExperimentReport build_report(const std::filesystem::path& dir, const std::string& baseline = "");

std::string to_markdown(const ExperimentReport& report);
nlohmann::json to_json(const ExperimentReport& report);

}  // namespace metaacl
