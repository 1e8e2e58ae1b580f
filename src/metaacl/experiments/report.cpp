#include "metaacl/experiments/report.hpp"

#include <fmt/format.h>

#include <map>

#include "metaacl/core/error.hpp"
#include "metaacl/stats/summary.hpp"

namespace metaacl {

ExperimentReport build_report(const std::filesystem::path& dir, const std::string& baseline) {
  const auto db_path = dir / "experiment.db";
  if (!std::filesystem::exists(db_path)) {
    throw InvalidArgument(fmt::format("{} holds no experiment (no experiment.db)", dir.string()));
  }
  store::ExperimentStore store(db_path, store::Database::Mode::kReadOnly);
  const auto config_text = store.config_json();
  if (!config_text)
    throw InvalidArgument(
        fmt::format("{}: the experiment has no saved configuration", db_path.string()));
  const nlohmann::json config = nlohmann::json::parse(*config_text);

  ExperimentReport report;
  report.experiment = config.value("name", dir.filename().string());
  report.baseline = baseline.empty() ? config["report"].value("baseline", "ALP-GMM") : baseline;
  report.expected_runs_per_condition = config["test"].value("students", 0);
  std::map<std::string, std::vector<double>> scores;
  for (const auto& record : store.runs("test"))
    scores[record.key.condition].push_back(record.final_score);

  bool baseline_found = false;
  for (const auto& condition : config["conditions"]) {
    ConditionSummary summary;
    summary.name = condition["name"].get<std::string>();
    summary.final_scores = scores[summary.name];
    summary.n = static_cast<int>(summary.final_scores.size());
    summary.mean = stats::mean(summary.final_scores);
    summary.std = stats::standard_deviation(summary.final_scores);
    baseline_found = baseline_found || summary.name == report.baseline;
    report.conditions.push_back(std::move(summary));
  }
  if (!baseline_found) {
    throw InvalidArgument(
        fmt::format("baseline '{}' is not a condition of {}", report.baseline, report.experiment));
  }
  const ConditionSummary* base = nullptr;
  for (const auto& c : report.conditions) {
    if (c.name == report.baseline) base = &c;
  }
  for (auto& c : report.conditions) {
    if (c.name != report.baseline && c.n >= 2 && base->n >= 2) {
      c.p_vs_baseline = stats::welch_t_test(c.final_scores, base->final_scores).p_two_sided;
    }
  }
  return report;
}

std::string to_markdown(const ExperimentReport& report) {
  std::string out =
      fmt::format("## {}: final score (% mastered), mean ± std\n\n", report.experiment);
  out += fmt::format("| condition | mean ± std | n | p vs {} (Welch) |\n|---|---|---|---|\n",
                     report.baseline);
  for (const auto& c : report.conditions) {
    std::string p = c.name == report.baseline ? "baseline" : "n/a";
    if (c.p_vs_baseline)
      p = *c.p_vs_baseline < 1e-4 ? fmt::format("{:.1e}", *c.p_vs_baseline)
                                  : fmt::format("{:.4f}", *c.p_vs_baseline);
    const std::string n = c.n < report.expected_runs_per_condition
                              ? fmt::format("{} of {}", c.n, report.expected_runs_per_condition)
                              : fmt::format("{}", c.n);
    out += fmt::format("| {} | {:.1f} ± {:.1f} | {} | {} |\n", c.name, c.mean, c.std, n, p);
  }
  return out;
}

nlohmann::json to_json(const ExperimentReport& report) {
  nlohmann::json conditions = nlohmann::json::object();
  for (const auto& c : report.conditions) {
    conditions[c.name] = {
        {"mean", c.mean},
        {"std", c.std},
        {"n", c.n},
        {"p_vs_baseline", c.p_vs_baseline ? nlohmann::json(*c.p_vs_baseline) : nlohmann::json()}};
  }
  return {
      {"experiment", report.experiment}, {"baseline", report.baseline}, {"conditions", conditions}};
}

}  // namespace metaacl
