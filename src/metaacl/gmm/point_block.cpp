#include "metaacl/gmm/point_block.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "metaacl/core/error.hpp"

namespace metaacl::gmm {

namespace {

// The fused kernel for a compile-time dimension: one pass over the points, everything in
// registers, vectorised over points by the compiler.
template <int Dim>
void gaussian_log_density_fixed(const PointBlock& points, const Eigen::VectorXd& mean,
                                const Eigen::MatrixXd& precision_cholesky, double log_norm,
                                double* __restrict out) {
  const double* rows[Dim];
  double mu[Dim];
  double precision[Dim][Dim];
  for (int d = 0; d < Dim; ++d) {
    rows[d] = points.row(d).data();
    mu[d] = mean[d];
    for (int l = 0; l < Dim; ++l) precision[d][l] = l <= d ? precision_cholesky(d, l) : 0.0;
  }
  const Eigen::Index n = points.cols();
  for (Eigen::Index i = 0; i < n; ++i) {
    double diff[Dim];
    for (int d = 0; d < Dim; ++d) diff[d] = rows[d][i] - mu[d];
    double squared_norm = 0.0;
    for (int j = 0; j < Dim; ++j) {
      double z = 0.0;
      for (int l = 0; l < Dim; ++l) z += precision[j][l] * diff[l];  // full loop: it vectorises
      squared_norm += z * z;
    }
    out[i] = log_norm - 0.5 * squared_norm;
  }
}

template <int Dim>
double weighted_moments_fixed(const PointBlock& points, const double* __restrict weights,
                              Eigen::VectorXd& mean, Eigen::MatrixXd& covariance) {
  const double* rows[Dim];
  for (int d = 0; d < Dim; ++d) rows[d] = points.row(d).data();
  const Eigen::Index n = points.cols();
  double count = 0.0;
  double sums[Dim] = {};
  for (Eigen::Index i = 0; i < n; ++i) {
    count += weights[i];
    for (int d = 0; d < Dim; ++d) sums[d] += weights[i] * rows[d][i];
  }
  count += 10.0 * std::numeric_limits<double>::epsilon();
  double mu[Dim];
  for (int d = 0; d < Dim; ++d) mu[d] = sums[d] / count;
  // Second pass on centred values (numerically safer than raw second moments).
  double products[Dim][Dim] = {};
  for (Eigen::Index i = 0; i < n; ++i) {
    double centred[Dim];
    for (int d = 0; d < Dim; ++d) centred[d] = rows[d][i] - mu[d];
    // All Dim² products, although Σ is symmetric: the full loop vectorises, the triangle does not.
    for (int a = 0; a < Dim; ++a) {
      const double weighted = weights[i] * centred[a];
      for (int b = 0; b < Dim; ++b) products[a][b] += weighted * centred[b];
    }
  }
  for (int a = 0; a < Dim; ++a) {
    mean[a] = mu[a];
    for (int b = 0; b < Dim; ++b) covariance(a, b) = products[a][b] / count;
  }
  return count;
}

}  // namespace

double weighted_moments(const PointBlock& points, const double* weights, Eigen::VectorXd& mean,
                        Eigen::MatrixXd& covariance) {
  switch (points.rows()) {
    case 2:
      return weighted_moments_fixed<2>(points, weights, mean, covariance);
    case 3:
      return weighted_moments_fixed<3>(points, weights, mean, covariance);
    case 4:
      return weighted_moments_fixed<4>(points, weights, mean, covariance);
    default:
      break;
  }
  const auto dim = points.rows();
  const Eigen::Map<const Eigen::ArrayXd> r(weights, points.cols());
  const double count = r.sum() + 10.0 * std::numeric_limits<double>::epsilon();
  for (Eigen::Index d = 0; d < dim; ++d)
    mean[d] = (r * points.row(d).transpose().array()).sum() / count;
  const PointBlock centred = points.colwise() - mean;
  for (Eigen::Index a = 0; a < dim; ++a) {
    for (Eigen::Index b = 0; b <= a; ++b) {
      covariance(a, b) =
          (r * centred.row(a).transpose().array() * centred.row(b).transpose().array()).sum() /
          count;
      covariance(b, a) = covariance(a, b);
    }
  }
  return count;
}

void gaussian_log_density(const PointBlock& points, const Eigen::VectorXd& mean,
                          const Eigen::MatrixXd& precision_cholesky, double log_det_cholesky,
                          Eigen::ArrayXd& scratch, Eigen::Ref<Eigen::ArrayXd> out) {
  const auto dim = points.rows();
  const double log_norm =
      -0.5 * static_cast<double>(dim) * std::log(2.0 * std::numbers::pi) - log_det_cholesky;
  switch (dim) {
    case 2:
      return gaussian_log_density_fixed<2>(points, mean, precision_cholesky, log_norm, out.data());
    case 3:
      return gaussian_log_density_fixed<3>(points, mean, precision_cholesky, log_norm, out.data());
    case 4:
      return gaussian_log_density_fixed<4>(points, mean, precision_cholesky, log_norm, out.data());
    default:
      break;
  }
  scratch.resize(points.cols());
  out.setZero();
  // |z|² with z_j = Σ_{l ≤ j} (L⁻¹)_{jl} (x_l − μ_l), one row of z at a time.
  for (Eigen::Index j = 0; j < dim; ++j) {
    scratch = precision_cholesky(j, 0) * (points.row(0).transpose().array() - mean[0]);
    for (Eigen::Index l = 1; l <= j; ++l) {
      scratch += precision_cholesky(j, l) * (points.row(l).transpose().array() - mean[l]);
    }
    out += scratch.square();
  }
  out = log_norm - 0.5 * out;
}

bool cholesky_in_place(Eigen::MatrixXd& matrix) {
  const auto dim = matrix.rows();
  for (Eigen::Index j = 0; j < dim; ++j) {
    double diagonal = matrix(j, j);
    for (Eigen::Index l = 0; l < j; ++l) diagonal -= matrix(j, l) * matrix(j, l);
    if (!(diagonal > 0.0)) return false;  // also catches NaN
    const double root = std::sqrt(diagonal);
    matrix(j, j) = root;
    for (Eigen::Index i = j + 1; i < dim; ++i) {
      double value = matrix(i, j);
      for (Eigen::Index l = 0; l < j; ++l) value -= matrix(i, l) * matrix(j, l);
      matrix(i, j) = value / root;
    }
    for (Eigen::Index i = 0; i < j; ++i) matrix(i, j) = 0.0;  // clear the upper triangle
  }
  return true;
}

Eigen::MatrixXd robust_cholesky(const Eigen::MatrixXd& symmetric) {
  if (!symmetric.allFinite()) throw NumericalError("covariance has non-finite entries");
  Eigen::MatrixXd factor = symmetric;
  if (cholesky_in_place(factor)) return factor;
  const double scale = std::max(1.0, symmetric.diagonal().cwiseAbs().maxCoeff());
  for (double jitter = 1e-10; jitter <= 1e3; jitter *= 10.0) {
    factor = symmetric;
    factor.diagonal().array() += jitter * scale;
    if (cholesky_in_place(factor)) return factor;
  }
  throw NumericalError("covariance is not positive definite even with diagonal regularisation");
}

void lower_triangular_inverse(const Eigen::MatrixXd& lower, Eigen::MatrixXd& inverse) {
  const auto dim = lower.rows();
  inverse.setZero(dim, dim);
  for (Eigen::Index col = 0; col < dim; ++col) {
    inverse(col, col) = 1.0 / lower(col, col);
    for (Eigen::Index row = col + 1; row < dim; ++row) {
      double sum = 0.0;
      for (Eigen::Index l = col; l < row; ++l) sum += lower(row, l) * inverse(l, col);
      inverse(row, col) = -sum / lower(row, row);
    }
  }
}

}  // namespace metaacl::gmm
