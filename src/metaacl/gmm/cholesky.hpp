// Cholesky factors of the small covariance matrices of a Gaussian mixture.
#pragma once

#include <Eigen/Core>

namespace metaacl::gmm {

// In-place lower Cholesky factor of a small symmetric matrix (only the lower triangle is read).
// Returns false when the matrix is not positive definite.
bool cholesky_in_place(Eigen::MatrixXd& matrix);

// Lower Cholesky factor; adds the smallest diagonal jitter (1e-10·scale upwards) that makes a
// matrix that is not positive definite factorise. Throws NumericalError if none does.
Eigen::MatrixXd robust_cholesky(const Eigen::MatrixXd& symmetric);

// L⁻¹ of a lower-triangular L (forward substitution), written into `inverse`.
void lower_triangular_inverse(const Eigen::MatrixXd& lower, Eigen::MatrixXd& inverse);

}  // namespace metaacl::gmm
