// Trajectory: what the history H keeps of one trained (ALP-GMM) student (paper §3):
// who it was, every GMM fitted along its training (C_raw), the mean reward of each GMM's
// niche-sampled tasks (R_raw), its KC vector at every evaluation, and its score j_s.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "metaacl/core/kc_vector.hpp"
#include "metaacl/teachers/alp_gmm.hpp"

namespace metaacl {

struct StudentDescriptor {
  std::string env;          // "toy", "parkour", ...
  std::string variant;      // toy: "v1"/"v2"; Box2D: the body ("walker", "climber")
  int student_type = 0;     // toy: the type; Box2D: body index
  double limb_scale = 1.0;  // Box2D: leg_s
  std::uint64_t seed = 0;
};

struct Trajectory {
  int id = 0;  // the classroom index
  StudentDescriptor descriptor;
  std::vector<AlpGmmFit> fits;           // C_raw
  std::vector<double> fit_reward_means;  // R_raw, one per fit (see compute_fit_reward_means)
  double reward_lp_threshold = 0.2;      // the δ_LP R_raw was computed with
  std::vector<long long> kc_steps;       // when each KC vector was taken
  std::vector<KcVector> kc;              // the KC vectors
  double score = 0.0;                    // j_s: the sum of the final KC vector
  std::vector<double> curve_scores;      // the environment's score at each evaluation

  // The KC vector taken at `steps` (the pre-test), or nullptr.
  const KcVector* kc_at(long long steps) const;
  // The largest mean ALP (LP_ti) of any Gaussian of any fit; 0 without fits.
  double largest_lp() const;
};

// R_raw (docs/reference.md §3.1): for the fit t made at episode e_t, the mean reward of the last
// <= 50 tasks of episodes [e_t, e_{t+1}) that were drawn from a Gaussian (or an IN niche) whose
// LP was above lp_threshold when the task was drawn: `source_lps` holds that LP per task (NaN
// for a task not drawn from one, Teacher::last_source_lp). When no task of the window
// qualifies, the mean reward of the whole window (the published code's mean of nothing is NaN,
// a threshold no student can reach).
std::vector<double> compute_fit_reward_means(const std::vector<AlpGmmFit>& fits,
                                             const std::vector<double>& source_lps,  // per task
                                             const std::vector<double>& rewards,
                                             double lp_threshold, int last_tasks = 50);
// What a run gives H once its KC vectors are in `trajectory`: C_raw (the fits of the ALP-GMM
// that heard every episode), R_raw from the normalised rewards (one per update) and the
// source LPs of the tasks at `lp_threshold`, and j_s, the sum of the final KC vector.
void complete_trajectory(Trajectory& trajectory, std::vector<AlpGmmFit> fits,
                         const std::vector<double>& source_lps, const std::vector<double>& rewards,
                         double lp_threshold);

}  // namespace metaacl
