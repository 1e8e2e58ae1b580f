#include "metaacl/gmm/cholesky.hpp"

#include <algorithm>
#include <cmath>

#include "metaacl/core/error.hpp"

namespace metaacl::gmm {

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
