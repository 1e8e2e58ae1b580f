#include "metaacl/experiments/report.hpp"

#include <fmt/format.h>

#include <map>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/config.hpp"
#include "metaacl/stats/summary.hpp"

namespace metaacl {
namespace {

// meta.knn larger than the trajectories a selection could choose from is not an error: the k
// nearest are then all of them. The report says so, per condition.
std::vector<std::string> knn_warnings(const ExperimentConfig& config,
                                      const std::vector<store::RunRecord>& runs) {
  std::map<std::string, std::pair<int, std::size_t>> short_runs;  // condition: (runs, fewest)
  for (const auto& record : runs) {
    const std::size_t considered = record.neighbours.size();
    if (considered == 0 || considered >= static_cast<std::size_t>(config.knn)) continue;
    auto& [count, fewest] =
        short_runs.try_emplace(record.key.condition, 0, considered).first->second;
    ++count;
    fewest = std::min(fewest, considered);
  }
  std::vector<std::string> warnings;
  for (const auto& [condition, entry] : short_runs) {
    warnings.push_back(fmt::format(
        "{}: meta.knn = {}, but {} of its students had fewer trajectories to choose from (as few "
        "as {}): their k nearest were all of them",
        condition, config.knn, entry.first, entry.second));
  }
  return warnings;
}

}  // namespace

ExperimentReport build_report(const std::filesystem::path& dir, const std::string& baseline) {
  const auto db_path = store::existing_database(dir);
  store::ExperimentStore store(db_path, store::Database::Mode::kReadOnly);
  const ExperimentConfig config = read_saved_config(store, db_path);

  ExperimentReport report;
  report.experiment = config.name.empty() ? dir.filename().string() : config.name;
  report.baseline = baseline.empty() ? config.baseline : baseline;
  // Per body when the test students cycle through several (the BipedalWalker design).
  std::vector<std::string> groups = {""};
  if (config.bodies.size() > 1 && config.test_types == "each") groups = config.bodies;
  const long long students = config.test_students;
  report.expected_runs_per_condition = (students + static_cast<long long>(groups.size()) - 1) /
                                       static_cast<long long>(groups.size());
  std::map<std::pair<std::string, std::string>, std::vector<double>> scores;
  const std::vector<store::RunRecord> runs = store.runs(store::Phase::kTest);
  report.warnings = knn_warnings(config, runs);
  for (const auto& record : runs) {
    const std::string group = groups.size() > 1 ? groups.at(record.student_type) : "";
    scores[{group, record.key.condition}].push_back(record.final_score);
  }
  bool baseline_found = false;
  for (const std::string& group : groups) {
    const std::size_t first = report.conditions.size();
    for (const auto& condition : config.conditions) {
      ConditionSummary summary;
      const std::string& name = condition.name;
      summary.name = group.empty() ? name : fmt::format("{} [{}]", name, group);
      summary.group = group;
      summary.final_scores = scores[{group, name}];
      summary.n = static_cast<int>(summary.final_scores.size());
      summary.mean = stats::mean(summary.final_scores);
      summary.std = stats::standard_deviation(summary.final_scores);
      baseline_found = baseline_found || name == report.baseline;
      report.conditions.push_back(std::move(summary));
    }
    const std::string base_name =
        group.empty() ? report.baseline : fmt::format("{} [{}]", report.baseline, group);
    const ConditionSummary* base = nullptr;
    for (std::size_t i = first; i < report.conditions.size(); ++i) {
      if (report.conditions[i].name == base_name) base = &report.conditions[i];
    }
    for (std::size_t i = first; base && i < report.conditions.size(); ++i) {
      ConditionSummary& c = report.conditions[i];
      if (&c != base && c.n >= 2 && base->n >= 2) {
        c.p_vs_baseline = stats::welch_t_test(c.final_scores, base->final_scores).p_two_sided;
      }
    }
  }
  if (!baseline_found) {
    throw InvalidArgument(
        fmt::format("baseline '{}' is not a condition of {}", report.baseline, report.experiment));
  }
  return report;
}

std::string to_markdown(const ExperimentReport& report) {
  std::string out =
      fmt::format("## {}: final score (% mastered), mean ± std\n\n", report.experiment);
  out += fmt::format("| condition | mean ± std | n | p vs {} (Welch) |\n|---|---|---|---|\n",
                     report.baseline);
  for (const auto& c : report.conditions) {
    const std::string base_name =
        c.group.empty() ? report.baseline : fmt::format("{} [{}]", report.baseline, c.group);
    std::string p = c.name == base_name ? "baseline" : "n/a";
    if (c.p_vs_baseline)
      p = *c.p_vs_baseline < 1e-4 ? fmt::format("{:.1e}", *c.p_vs_baseline)
                                  : fmt::format("{:.4f}", *c.p_vs_baseline);
    const std::string n = c.n < report.expected_runs_per_condition
                              ? fmt::format("{} of {}", c.n, report.expected_runs_per_condition)
                              : fmt::format("{}", c.n);
    const std::string score =
        c.n == 0 ? "— (no run yet)" : fmt::format("{:.1f} ± {:.1f}", c.mean, c.std);
    out += fmt::format("| {} | {} | {} | {} |\n", c.name, score, n, p);
  }
  if (!report.warnings.empty()) out += "\n";
  for (const auto& warning : report.warnings) out += fmt::format("> warning: {}\n", warning);
  return out;
}

nlohmann::json to_json(const ExperimentReport& report) {
  nlohmann::json conditions = nlohmann::json::object();
  for (const auto& c : report.conditions) {
    const bool ran = c.n > 0;
    conditions[c.name] = {
        {"mean", ran ? nlohmann::json(c.mean) : nlohmann::json()},
        {"std", ran ? nlohmann::json(c.std) : nlohmann::json()},
        {"n", c.n},
        {"p_vs_baseline", c.p_vs_baseline ? nlohmann::json(*c.p_vs_baseline) : nlohmann::json()}};
  }
  return {{"experiment", report.experiment},
          {"baseline", report.baseline},
          {"conditions", conditions},
          {"warnings", report.warnings}};
}

}  // namespace metaacl
