#include "metaacl/experiments/history_export.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "metaacl/core/error.hpp"
#include "metaacl/experiments/config.hpp"
#include "metaacl/meta/history.hpp"
#include "metaacl/meta/priors.hpp"
#include "metaacl/store/experiment_store.hpp"

namespace metaacl {
namespace {

std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

nlohmann::json matrix_rows(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) rows.push_back(to_std(m.row(r).transpose()));
  return rows;
}

double final_score(const Trajectory& t) {
  return t.curve_scores.empty() ? 0.0 : t.curve_scores.back();
}

}  // namespace

HistoryExport load_history_export(const std::filesystem::path& dir_or_db,
                                  const std::string& condition) {
  const std::filesystem::path db = store::existing_database(dir_or_db);
  store::ExperimentStore store(db, store::Database::Mode::kReadOnly);
  HistoryExport history{
      db, 0.2, 0, condition.empty() ? store.trajectories() : store.test_trajectories(condition)};
  if (const auto config_text = store.config_json()) {
    const ExperimentConfig config =
        parse_saved_config(*config_text, db.string() + ", table config, row 'resolved'");
    history.lp_threshold = config.lp_threshold;
    history.pretest_at = config.pretest_at;
  }
  if (history.trajectories.empty() && !condition.empty()) {
    throw InvalidArgument(
        fmt::format("{} holds no trajectory of condition {} (only an online "
                    "history keeps those of its test runs)",
                    db.string(), condition));
  }
  if (history.trajectories.empty()) {
    throw InvalidArgument(
        fmt::format("{} holds no classroom trajectory yet{}", db.string(),
                    store.has_test_trajectories() ? " (an online history: give --condition)" : ""));
  }
  return history;
}

void keep_students(HistoryExport& history, const std::vector<int>& students) {
  std::vector<Trajectory> kept;
  for (const int student : students) {
    const auto found = std::find_if(history.trajectories.begin(), history.trajectories.end(),
                                    [&](const Trajectory& t) { return t.id == student; });
    if (found == history.trajectories.end()) {
      throw InvalidArgument(fmt::format("{} holds no classroom student {} (it has {})",
                                        history.db.string(), student, history.trajectories.size()));
    }
    kept.push_back(*found);
  }
  history.trajectories = std::move(kept);
}

std::string to_markdown(const HistoryExport& history) {
  std::string out = fmt::format(
      "history {} ({} students, δ_LP = {})\n\n"
      "| student | who | fits | GMMs kept | largest LP | j_s | final score | kept by filter |\n"
      "|---|---|---|---|---|---|---|---|\n",
      history.db.string(), history.trajectories.size(), history.lp_threshold);
  int kept = 0;
  for (const Trajectory& t : history.trajectories) {
    const StudentDescriptor& d = t.descriptor;
    const std::string who = d.env == "toy"
                                ? fmt::format("toy {} type {}", d.variant, d.student_type)
                                : fmt::format("{} {} leg_s {:.2f}", d.env, d.variant, d.limb_scale);
    const bool eligible = passes_classroom_filter(t, history.lp_threshold);
    kept += eligible;
    out += fmt::format("| {} | {} | {} | {} | {:.3f} | {:.1f} | {:.1f} | {} |\n", t.id, who,
                       t.fits.size(), extract_priors(t, history.lp_threshold).steps.size(),
                       t.largest_lp(), t.score, final_score(t), eligible ? "yes" : "no");
  }
  out +=
      fmt::format("\n{} of {} trajectories can be selected.\n", kept, history.trajectories.size());
  return out;
}

nlohmann::json to_json(const HistoryExport& history, bool with_kc) {
  nlohmann::json trajectories = nlohmann::json::array();
  for (const Trajectory& t : history.trajectories) {
    nlohmann::json fits = nlohmann::json::array();
    for (std::size_t f = 0; f < t.fits.size(); ++f) {
      nlohmann::json gaussians = nlohmann::json::array();
      for (const gmm::GaussianComponent& c : t.fits[f].gmm.components()) {
        gaussians.push_back({{"weight", c.weight},
                             {"mean", to_std(c.mean)},
                             {"covariance", matrix_rows(c.covariance)}});
      }
      const double reward_mean = f < t.fit_reward_means.size() ? t.fit_reward_means[f] : 0.0;
      fits.push_back(
          {{"episode", t.fits[f].episode}, {"reward_mean", reward_mean}, {"gaussians", gaussians}});
    }
    const StudentDescriptor& d = t.descriptor;
    nlohmann::json entry = {{"student", t.id},
                            {"env", d.env},
                            {"variant", d.variant},
                            {"type", d.student_type},
                            {"limb_scale", d.limb_scale},
                            {"seed", d.seed},
                            {"score", t.score},
                            {"final_score", final_score(t)},
                            {"eligible", passes_classroom_filter(t, history.lp_threshold)},
                            {"fits", fits}};
    if (with_kc) {
      entry["kc_steps"] = t.kc_steps;
      nlohmann::json kc = nlohmann::json::array();
      for (const KcVector& v : t.kc) kc.push_back(to_std(v));
      entry["kc"] = kc;
    }
    trajectories.push_back(std::move(entry));
  }
  return {{"db", history.db.string()},
          {"lp_threshold", history.lp_threshold},
          {"trajectories", trajectories}};
}

}  // namespace metaacl
