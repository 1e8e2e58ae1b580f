#include "metaacl/gmm/model_selection.hpp"

#include <limits>

#include <fmt/format.h>

#include "metaacl/core/error.hpp"

namespace metaacl::gmm {

SelectionResult select_gaussian_mixture(const PointBlock& points, const SelectionOptions& options,
                                        std::uint64_t seed) {
  if (options.k_min < 1 || options.k_max < options.k_min) {
    throw InvalidArgument(fmt::format("GMM selection: need 1 <= k_min <= k_max, got k_min = {}, k_max = {}",
                                      options.k_min, options.k_max));
  }
  const auto n = points.cols();
  if (n < options.k_min) {
    throw InvalidArgument(fmt::format("GMM selection: {} points are fewer than k_min = {}", n, options.k_min));
  }
  const Rng base(seed);
  SelectionResult result;
  double best_score = std::numeric_limits<double>::infinity();
  for (int k = options.k_min; k <= options.k_max && k <= n; ++k) {
    Rng rng = base.split(static_cast<std::uint64_t>(k));
    EmResult fit = fit_gaussian_mixture(points, k, rng, options.em);
    const double score =
        options.criterion == Criterion::kAic ? fit.model.aic(points) : fit.model.bic(points);
    result.candidate_ks.push_back(k);
    result.scores.push_back(score);
    result.iterations.push_back(fit.iterations);
    if (score < best_score || result.k == 0) {  // ties keep the smaller k
      best_score = score;
      result.k = k;
      result.model = std::move(fit.model);
    }
  }
  return result;
}

}  // namespace metaacl::gmm
