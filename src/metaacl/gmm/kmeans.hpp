// k-means with greedy k-means++ seeding, scikit-learn's KMeans semantics (Lloyd, n_init=1):
// it initialises GaussianMixture's EM.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "metaacl/core/rng.hpp"
#include "metaacl/gmm/kernel_choice.hpp"
#include "metaacl/gmm/padded_points.hpp"
#include "metaacl/gmm/point_block.hpp"

namespace metaacl::gmm {

struct KMeansOptions {
  int max_iter = 300;
  double tol = 1e-4;  // relative: the absolute tolerance is tol * mean per-dimension variance
};

struct KMeansResult {
  Eigen::MatrixXd centers;  // D × k, one column per cluster
  std::vector<int> labels;  // cluster of each point
  int iterations = 0;
};

// Greedy k-means++ (Arthur & Vassilvitskii 2007, 2 + floor(ln k) local trials per centre).
// Requires 1 <= k <= n.
Eigen::MatrixXd kmeans_plus_plus(const PointBlock& points, int k, Rng& rng,
                                 Kernel kernel = Kernel::kWidest);

KMeansResult kmeans(const PointBlock& points, int k, Rng& rng, const KMeansOptions& options = {},
                    Kernel kernel = Kernel::kWidest);
// The same on points already laid out for the kernels.
KMeansResult kmeans(const PaddedPoints& points, int k, Rng& rng, const KMeansOptions& options,
                    Kernel kernel);

}  // namespace metaacl::gmm
