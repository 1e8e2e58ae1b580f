#include "metaacl/meta/priors.hpp"

namespace metaacl {

CurriculumPriors extract_priors(const Trajectory& trajectory, double lp_threshold) {
  CurriculumPriors priors;
  for (std::size_t t = 0; t < trajectory.fits.size(); ++t) {
    const auto& fit = trajectory.fits[t];
    CurriculumStep step;
    step.episode = fit.episode;
    step.reward_threshold =
        t < trajectory.fit_reward_means.size() ? trajectory.fit_reward_means[t] : 0.0;
    for (int c = 0; c < fit.gmm.size(); ++c) {
      if (fit.mean_alp(c) > lp_threshold) {
        const auto& component = fit.gmm.component(c);
        step.niches.push_back({component.mean, component.covariance, fit.mean_alp(c)});
      }
    }
    if (!step.niches.empty()) priors.steps.push_back(std::move(step));
  }
  return priors;
}

}  // namespace metaacl
