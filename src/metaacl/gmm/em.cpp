#include "metaacl/gmm/em.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "metaacl/core/error.hpp"
#include "metaacl/gmm/cholesky.hpp"
#include "metaacl/gmm/mixture_pass.hpp"

namespace metaacl::gmm {
namespace {

// The parameters EM iterates on. An iteration is one MixturePass (the E-step and the sums of
// the M-step), then the M-step from those sums.
class EmState {
 public:
  EmState(const PointBlock& points, PaddedPoints padded, int k, Kernel kernel)
      : points_(points),
        k_(k),
        pass_(std::move(padded), kernel),
        parameters_(k, static_cast<int>(points.rows())),
        weights_(k),
        means_(k, Eigen::VectorXd(points.rows())),
        covariances_(k, Eigen::MatrixXd(points.rows(), points.rows())),
        factor_(points.rows(), points.rows()),
        precision_cholesky_(points.rows(), points.rows()),
        shift_(points.rows()) {}

  // The first M-step, from k-means' hard labels (r_ic = 1 for the point's cluster), with the
  // sums taken about the k-means centres.
  void initialise(const KMeansResult& init, double reg_covar) {
    const int dim = static_cast<int>(points_.rows());
    sums_.count.assign(k_, 0.0);
    sums_.first.assign(static_cast<std::size_t>(k_) * dim, 0.0);
    sums_.second.assign(static_cast<std::size_t>(k_) * dim * dim, 0.0);
    for (int c = 0; c < k_; ++c) means_[c] = init.centers.col(c);
    Eigen::VectorXd y(dim);
    for (Eigen::Index i = 0; i < points_.cols(); ++i) {
      const int c = init.labels[i];
      for (int d = 0; d < dim; ++d) y[d] = points_(d, i) - means_[c][d];
      sums_.count[c] += 1.0;
      for (int a = 0; a < dim; ++a) {
        sums_.first[c * dim + a] += y[a];
        for (int b = 0; b < dim; ++b) sums_.second[(c * dim + a) * dim + b] += y[a] * y[b];
      }
    }
    maximisation(reg_covar);
  }

  // E-step and M-step; returns the mean log-likelihood under the parameters before the step.
  double iterate(double reg_covar) {
    const double total = pass_.run(parameters_, &sums_);
    maximisation(reg_covar);
    return total / static_cast<double>(points_.cols());
  }

  GaussianMixture model() const { return GaussianMixture(weights_, means_, covariances_); }

 private:
  // M-step from sums about the current means μ_c (y = x − μ_c): N_c = R_c + 10·eps
  // (scikit-learn's floor), δ = F_c / N_c, μ_c ← μ_c + δ, π_c = N_c / n,
  // Σ_c = Σ_i r_ic (y_i − δ)(y_i − δ)ᵀ / N_c + reg·I = (S_c − (2N_c − R_c) δδᵀ) / N_c + reg·I.
  void maximisation(double reg_covar) {
    const int dim = static_cast<int>(points_.rows());
    const double n = static_cast<double>(points_.cols());
    for (int c = 0; c < k_; ++c) {
      const double count = sums_.count[c];
      const double total = count + 10.0 * std::numeric_limits<double>::epsilon();
      const double* first = sums_.first.data() + c * dim;
      const double* second = sums_.second.data() + c * dim * dim;
      for (int d = 0; d < dim; ++d) shift_[d] = first[d] / total;
      const double outer_scale = 2.0 * total - count;
      Eigen::MatrixXd& covariance = covariances_[c];
      for (int a = 0; a < dim; ++a) {
        for (int b = 0; b < dim; ++b)
          covariance(a, b) = (second[a * dim + b] - outer_scale * shift_[a] * shift_[b]) / total;
        covariance(a, a) += reg_covar;
      }
      means_[c] += shift_;
      weights_[c] = total / n;
      factorise(c);
    }
  }

  void factorise(int c) {
    factor_ = covariances_[c];
    if (!cholesky_in_place(factor_)) factor_ = robust_cholesky(covariances_[c]);
    lower_triangular_inverse(factor_, precision_cholesky_);
    parameters_.set(c, weights_[c], means_[c], precision_cholesky_,
                    factor_.diagonal().array().log().sum());
  }

  const PointBlock& points_;
  int k_;
  MixturePass pass_;
  MixtureParameters parameters_;
  ResponsibilitySums sums_;
  std::vector<double> weights_;
  std::vector<Eigen::VectorXd> means_;
  std::vector<Eigen::MatrixXd> covariances_;
  Eigen::MatrixXd factor_;
  Eigen::MatrixXd precision_cholesky_;
  Eigen::VectorXd shift_;  // δ of the component being updated
};

}  // namespace

EmResult fit_gaussian_mixture(const PointBlock& points, int k, Rng& rng, const EmOptions& options) {
  const auto n = points.cols();
  if (n == 0 || k < 1 || k > n) {
    throw InvalidArgument(fmt::format("Gaussian mixture: k = {} needs 1 <= k <= n = {}", k, n));
  }
  PaddedPoints padded(points);
  if (!padded.all_finite())
    throw InvalidArgument("Gaussian mixture: the points contain NaN or infinity");

  // Initialisation: hard responsibilities from k-means labels, then one M-step.
  const KMeansResult init = kmeans(padded, k, rng, options.kmeans, options.kernel);
  EmState state(points, std::move(padded), k, options.kernel);
  state.initialise(init, options.reg_covar);

  EmResult result;
  double lower_bound = -std::numeric_limits<double>::infinity();
  for (int iteration = 1; iteration <= options.max_iter; ++iteration) {
    const double previous = lower_bound;
    lower_bound = state.iterate(options.reg_covar);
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
