// GaussianMixture: a fitted mixture of full-covariance Gaussians in D dimensions.
// Points are passed as D × n matrices, one column per point.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "metaacl/core/rng.hpp"
#include "metaacl/gmm/mixture_pass.hpp"
#include "metaacl/gmm/point_block.hpp"

namespace metaacl::gmm {

struct GaussianComponent {
  double weight = 0.0;                 // π_c
  Eigen::VectorXd mean;                // μ_c
  Eigen::MatrixXd covariance;          // Σ_c
  Eigen::MatrixXd cholesky;            // L_c, lower triangular, Σ_c = L_c L_cᵀ
  Eigen::MatrixXd precision_cholesky;  // L_c⁻¹
  double log_det_cholesky = 0.0;       // Σ_d log (L_c)_dd = ½ log |Σ_c|
};

class GaussianMixture {
 public:
  GaussianMixture() = default;
  // Builds components from their parameters; a covariance that is not positive definite gets
  // the smallest added diagonal jitter (1e-10 upwards) that makes it so.
  GaussianMixture(const std::vector<double>& weights, const std::vector<Eigen::VectorXd>& means,
                  const std::vector<Eigen::MatrixXd>& covariances);

  int size() const { return static_cast<int>(components_.size()); }
  int dimension() const { return size() == 0 ? 0 : static_cast<int>(components_[0].mean.size()); }
  const std::vector<GaussianComponent>& components() const { return components_; }
  const GaussianComponent& component(int c) const { return components_[c]; }

  // log p(x_i) for each point.
  Eigen::ArrayXd log_density(const PointBlock& points) const;
  // (1/n) Σ_i log p(x_i): scikit-learn's score().
  double mean_log_likelihood(const PointBlock& points) const;

  // Free parameters p = k·D(D+1)/2 + k·D + k − 1 (full covariance).
  int parameter_count() const;
  double aic(const PointBlock& points) const;  // −2·n·mean_loglik + 2p
  double bic(const PointBlock& points) const;  // −2·n·mean_loglik + p·ln n

  // The same for points given one column per point (D × n, column-major).
  Eigen::ArrayXd log_density(const Eigen::MatrixXd& points) const {
    return log_density(PointBlock(points));
  }
  double mean_log_likelihood(const Eigen::MatrixXd& points) const {
    return mean_log_likelihood(PointBlock(points));
  }
  double aic(const Eigen::MatrixXd& points) const { return aic(PointBlock(points)); }
  double bic(const Eigen::MatrixXd& points) const { return bic(PointBlock(points)); }

  // One draw from the mixture (component by weight, then the Gaussian).
  Eigen::VectorXd sample(Rng& rng) const;
  // One draw of the first `leading_dims` coordinates of component c: the marginal of N(μ_c, Σ_c).
  Eigen::VectorXd sample_component(int c, Rng& rng, int leading_dims = -1) const;

  // The mixture in the form a MixturePass reads.
  MixtureParameters pass_parameters() const;

 private:
  std::vector<GaussianComponent> components_;
};

}  // namespace metaacl::gmm
