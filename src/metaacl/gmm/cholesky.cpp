#include "metaacl/gmm/cholesky.hpp"

#include <algorithm>
#include <cmath>

#include "metaacl/core/error.hpp"

namespace metaacl::gmm {

namespace {

// The factorisation on a column-major dim × dim array; Dim > 0 fixes dim at compile time (the
// loops unroll), 0 takes it at run time.
template <int Dim>
bool cholesky_on(double* m, int dim) {
  if constexpr (Dim > 0) dim = Dim;
  auto at = [m, dim](int row, int col) -> double& { return m[col * dim + row]; };
  for (int j = 0; j < dim; ++j) {
    double diagonal = at(j, j);
    for (int l = 0; l < j; ++l) diagonal -= at(j, l) * at(j, l);
    if (!(diagonal > 0.0)) return false;  // also catches NaN
    const double root = std::sqrt(diagonal);
    at(j, j) = root;
    for (int i = j + 1; i < dim; ++i) {
      double value = at(i, j);
      for (int l = 0; l < j; ++l) value -= at(i, l) * at(j, l);
      at(i, j) = value / root;
    }
    for (int i = 0; i < j; ++i) at(i, j) = 0.0;  // clear the upper triangle
  }
  return true;
}

template <int Dim>
void inverse_on(const double* lower, double* inverse, int dim) {
  if constexpr (Dim > 0) dim = Dim;
  for (int i = 0; i < dim * dim; ++i) inverse[i] = 0.0;
  for (int col = 0; col < dim; ++col) {
    inverse[col * dim + col] = 1.0 / lower[col * dim + col];
    for (int row = col + 1; row < dim; ++row) {
      double sum = 0.0;
      for (int l = col; l < row; ++l) sum += lower[l * dim + row] * inverse[col * dim + l];
      inverse[col * dim + row] = -sum / lower[row * dim + row];
    }
  }
}

}  // namespace

bool cholesky_in_place(Eigen::MatrixXd& matrix) {
  const int dim = static_cast<int>(matrix.rows());
  switch (dim) {
    case 2:
      return cholesky_on<2>(matrix.data(), dim);
    case 3:
      return cholesky_on<3>(matrix.data(), dim);
    case 4:
      return cholesky_on<4>(matrix.data(), dim);
    default:
      return cholesky_on<0>(matrix.data(), dim);
  }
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
  const int dim = static_cast<int>(lower.rows());
  inverse.resize(dim, dim);
  switch (dim) {
    case 2:
      return inverse_on<2>(lower.data(), inverse.data(), dim);
    case 3:
      return inverse_on<3>(lower.data(), inverse.data(), dim);
    case 4:
      return inverse_on<4>(lower.data(), inverse.data(), dim);
    default:
      return inverse_on<0>(lower.data(), inverse.data(), dim);
  }
}

}  // namespace metaacl::gmm
