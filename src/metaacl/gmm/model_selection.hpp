// Model selection: fit k = k_min..k_max components and keep the lowest AIC (or BIC),
// as ALP-GMM does at every fit.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "metaacl/gmm/em.hpp"

namespace metaacl::gmm {

enum class Criterion { kAic, kBic };

struct SelectionOptions {
  int k_min = 2;
  int k_max = 10;  // inclusive
  Criterion criterion = Criterion::kAic;
  EmOptions em;
  int threads = 1;  // candidates fitted in parallel; the result does not depend on it
};

struct SelectionResult {
  GaussianMixture model;          // the selected mixture
  int k = 0;                      // its number of components
  std::vector<int> candidate_ks;  // the k that were fitted (k > n is skipped)
  std::vector<double> scores;     // the criterion of each candidate
  std::vector<int> iterations;    // EM iterations of each candidate
};

// Every candidate k starts from its own generator derived from `seed` and k, so a refit on
// new data restarts from the same random state (scikit-learn's fixed random_state).
SelectionResult select_gaussian_mixture(const PointBlock& points, const SelectionOptions& options,
                                        std::uint64_t seed);
inline SelectionResult select_gaussian_mixture(const Eigen::MatrixXd& points,
                                               const SelectionOptions& options,
                                               std::uint64_t seed) {
  return select_gaussian_mixture(PointBlock(points), options, seed);
}

}  // namespace metaacl::gmm
