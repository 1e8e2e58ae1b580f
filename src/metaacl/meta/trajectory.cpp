#include "metaacl/meta/trajectory.hpp"

#include <algorithm>

#include "metaacl/core/check.hpp"

namespace metaacl {

const KcVector* Trajectory::kc_at(long long steps) const {
  for (std::size_t i = 0; i < kc_steps.size(); ++i) {
    if (kc_steps[i] == steps) return &kc[i];
  }
  return nullptr;
}

double Trajectory::largest_lp() const {
  double largest = 0.0;
  for (const AlpGmmFit& fit : fits)
    for (int c = 0; c < fit.gmm.size(); ++c) largest = std::max(largest, fit.mean_alp(c));
  return largest;
}

std::vector<double> compute_fit_reward_means(const std::vector<AlpGmmFit>& fits,
                                             const std::vector<double>& source_lps,
                                             const std::vector<double>& rewards,
                                             double lp_threshold, int last_tasks) {
  std::vector<double> means;
  const long long total = static_cast<long long>(std::min(source_lps.size(), rewards.size()));
  for (std::size_t t = 0; t < fits.size(); ++t) {
    const long long begin = std::min(fits[t].episode, total);
    const long long end = t + 1 < fits.size() ? std::min(fits[t + 1].episode, total) : total;
    double sum = 0.0, window_sum = 0.0;
    int count = 0;
    for (long long e = end - 1; e >= begin; --e) {
      window_sum += rewards[e];
      if (count < last_tasks && source_lps[e] > lp_threshold) {  // false for NaN
        sum += rewards[e];
        ++count;
      }
    }
    if (count > 0) {
      means.push_back(sum / count);
    } else {
      means.push_back(end > begin ? window_sum / static_cast<double>(end - begin) : 0.0);
    }
  }
  return means;
}

void complete_trajectory(Trajectory& trajectory, std::vector<AlpGmmFit> fits,
                         const std::vector<double>& source_lps, const std::vector<double>& rewards,
                         double lp_threshold) {
  METAACL_CHECK(!trajectory.kc.empty(), "a trajectory without its final KC vector");
  trajectory.fits = std::move(fits);
  trajectory.reward_lp_threshold = lp_threshold;
  trajectory.fit_reward_means =
      compute_fit_reward_means(trajectory.fits, source_lps, rewards, lp_threshold);
  trajectory.score = trajectory.kc.back().sum();  // j_s
}

}  // namespace metaacl
