// Expectation-maximisation for a full-covariance Gaussian mixture, with scikit-learn's
// GaussianMixture semantics: k-means initialisation (n_init = 1), then EM until the mean
// log-likelihood lower bound changes by less than `tol`, at most `max_iter` iterations.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "metaacl/core/rng.hpp"
#include "metaacl/gmm/gaussian_mixture.hpp"
#include "metaacl/gmm/kmeans.hpp"
#include "metaacl/gmm/mixture_pass.hpp"

namespace metaacl::gmm {

struct EmOptions {
  double tol = 1e-3;        // on the change of the mean log-likelihood lower bound
  double reg_covar = 1e-6;  // added to every covariance diagonal
  int max_iter = 100;
  KMeansOptions kmeans;
  Kernel kernel = Kernel::kWidest;  // gmm/kernel_choice.hpp: both give the same bits
};

struct EmResult {
  GaussianMixture model;
  int iterations = 0;
  bool converged = false;
  std::vector<double> lower_bounds;  // mean log-likelihood at each E-step
};

// Fits k components; requires 1 <= k <= n.
EmResult fit_gaussian_mixture(const PointBlock& points, int k, Rng& rng,
                              const EmOptions& options = {});

// The same for points given one column per point (D × n, column-major).
inline EmResult fit_gaussian_mixture(const Eigen::MatrixXd& points, int k, Rng& rng,
                                     const EmOptions& options = {}) {
  return fit_gaussian_mixture(PointBlock(points), k, rng, options);
}

}  // namespace metaacl::gmm
