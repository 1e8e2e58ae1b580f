// What an experiment's history H holds, for a person (a Markdown table) or another program
// (JSON): per classroom student its descriptor, score j_s, GMM fits (C_raw) with their reward
// thresholds (R_raw), and whether the classroom filter keeps it (`metaacl history`).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "metaacl/meta/trajectory.hpp"

namespace metaacl {

struct HistoryExport {
  std::filesystem::path db;
  double lp_threshold = 0.2;  // δ_LP: the experiment's meta.lp_threshold when it has one
  long long pretest_at = 0;   // K_pre: when its classroom took the KC vectors compared (0: unknown)
  std::vector<Trajectory> trajectories;
};

// Reads DIR/experiment.db (or the .db file itself): its classroom's trajectories, or with
// `condition` those that condition's test runs left in an online history. Throws
// InvalidArgument when there is no database or it holds no such trajectory.
HistoryExport load_history_export(const std::filesystem::path& dir_or_db,
                                  const std::string& condition = "");

// Keeps the trajectories of these classroom students, in their order; throws InvalidArgument
// naming a student the history does not hold.
void keep_students(HistoryExport& history, const std::vector<int>& students);

// One row per trajectory: student, body or type, fits, GMMs kept at δ_LP, largest LP, j_s,
// final score, and whether the classroom filter keeps it.
std::string to_markdown(const HistoryExport& history);

// {"db", "lp_threshold", "trajectories": [{"student", "env", "variant", "type", "limb_scale",
//  "seed", "score", "final_score", "eligible", "fits": [{"episode", "reward_mean",
//  "gaussians": [{"weight", "mean", "covariance"}]}]}]}; with `with_kc` also "kc_steps"/"kc".
nlohmann::json to_json(const HistoryExport& history, bool with_kc = false);

}  // namespace metaacl
