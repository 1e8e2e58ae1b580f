#include "metaacl/gmm/em.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "metaacl/core/error.hpp"
#include "metaacl/gmm/vector_exp.hpp"

namespace metaacl::gmm {
namespace {

// The parameters EM iterates on, kept in preallocated buffers so that an iteration does not
// allocate. Responsibilities and log-probabilities are n × k, one contiguous column per component.
class EmState {
 public:
  EmState(const PointBlock& points, int k)
      : points_(points),
        k_(k),
        weights_(k),
        means_(k, Eigen::VectorXd(points.rows())),
        covariances_(k, Eigen::MatrixXd(points.rows(), points.rows())),
        precision_cholesky_(k, Eigen::MatrixXd(points.rows(), points.rows())),
        log_det_cholesky_(k),
        log_prob_(points.cols(), k),
        responsibilities_(points.cols(), k) {}

  Eigen::ArrayXXd& responsibilities() { return responsibilities_; }

  // M-step: π_c = N_c/n, μ_c = Σ_i r_ic x_i / N_c, Σ_c = Σ_i r_ic (x_i − μ_c)(x_i − μ_c)ᵀ / N_c +
  // reg·I.
  void maximisation(double reg_covar) {
    const double n = static_cast<double>(points_.cols());
    for (int c = 0; c < k_; ++c) {
      const double count =
          weighted_moments(points_, responsibilities_.col(c).data(), means_[c], covariances_[c]);
      weights_[c] = count / n;
      covariances_[c].diagonal().array() += reg_covar;
      factorise(c);
    }
  }

  // E-step: responsibilities r_ic ∝ π_c N(x_i | μ_c, Σ_c); returns the mean log-likelihood.
  double expectation() {
    Eigen::ArrayXd& row_max = scratch_max_;
    Eigen::ArrayXd& sums = scratch_sum_;
    weighted_log_prob();
    row_max = log_prob_.col(0);
    for (int c = 1; c < k_; ++c) row_max = row_max.max(log_prob_.col(c));
    sums.setZero(points_.cols());
    for (int c = 0; c < k_; ++c) {
      responsibilities_.col(c) = log_prob_.col(c) - row_max;
      exp_in_place(responsibilities_.col(c));
      sums += responsibilities_.col(c);
    }
    scratch_ = sums.inverse();
    for (int c = 0; c < k_; ++c) responsibilities_.col(c) *= scratch_;
    return (row_max + sums.log()).mean();
  }

  GaussianMixture model() const { return GaussianMixture(weights_, means_, covariances_); }

 private:
  void factorise(int c) {
    Eigen::MatrixXd& factor = factor_;
    factor = covariances_[c];
    if (!cholesky_in_place(factor)) factor = robust_cholesky(covariances_[c]);
    lower_triangular_inverse(factor, precision_cholesky_[c]);
    log_det_cholesky_[c] = factor.diagonal().array().log().sum();
  }

  void weighted_log_prob() {
    for (int c = 0; c < k_; ++c) {
      gaussian_log_density(points_, means_[c], precision_cholesky_[c], log_det_cholesky_[c],
                           scratch_, log_prob_.col(c));
      log_prob_.col(c) += std::log(weights_[c]);
    }
  }

  const PointBlock& points_;
  int k_;
  std::vector<double> weights_;
  std::vector<Eigen::VectorXd> means_;
  std::vector<Eigen::MatrixXd> covariances_;
  std::vector<Eigen::MatrixXd> precision_cholesky_;
  std::vector<double> log_det_cholesky_;
  Eigen::ArrayXXd log_prob_;
  Eigen::ArrayXXd responsibilities_;
  Eigen::MatrixXd factor_;
  Eigen::ArrayXd scratch_, scratch_max_, scratch_sum_;
};

}  // namespace

EmResult fit_gaussian_mixture(const PointBlock& points, int k, Rng& rng, const EmOptions& options) {
  const auto n = points.cols();
  if (n == 0 || k < 1 || k > n) {
    throw InvalidArgument(fmt::format("Gaussian mixture: k = {} needs 1 <= k <= n = {}", k, n));
  }
  if (!points.allFinite())
    throw InvalidArgument("Gaussian mixture: the points contain NaN or infinity");

  // Initialisation: hard responsibilities from k-means labels, then one M-step.
  const KMeansResult init = kmeans(points, k, rng, options.kmeans);
  EmState state(points, k);
  state.responsibilities().setZero();
  for (Eigen::Index i = 0; i < n; ++i) state.responsibilities()(i, init.labels[i]) = 1.0;
  state.maximisation(options.reg_covar);

  EmResult result;
  double lower_bound = -std::numeric_limits<double>::infinity();
  for (int iteration = 1; iteration <= options.max_iter; ++iteration) {
    const double previous = lower_bound;
    lower_bound = state.expectation();
    state.maximisation(options.reg_covar);
    result.lower_bounds.push_back(lower_bound);
    result.iterations = iteration;
    if (std::abs(lower_bound - previous) < options.tol) {
      result.converged = true;
      break;
    }
  }
  result.model = state.model();
  return result;
}

}  // namespace metaacl::gmm
