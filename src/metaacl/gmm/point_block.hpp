// PointBlock: points stored by dimension (D × n, row-major), so that a loop over the points of
// one dimension is contiguous and vectorises. The EM and k-means kernels work on this layout.
#pragma once

#include <Eigen/Core>

namespace metaacl::gmm {

using PointBlock = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// log N(x_i | μ, Σ) for every point, from μ and L⁻¹ (Σ = L Lᵀ, L lower triangular):
// −½ (D log 2π + |L⁻¹(x − μ)|²) − log|L|. `scratch` is resized to n and overwritten.
void gaussian_log_density(const PointBlock& points, const Eigen::VectorXd& mean,
                          const Eigen::MatrixXd& precision_cholesky, double log_det_cholesky,
                          Eigen::ArrayXd& scratch, Eigen::Ref<Eigen::ArrayXd> out);

// Weighted moments of the points with weights r_i (EM's M-step for one component):
// N = Σ r_i + 10·eps (scikit-learn's floor), μ = Σ r_i x_i / N, Σ = Σ r_i (x_i − μ)(x_i − μ)ᵀ / N.
// Returns N; `mean` and `covariance` must already have the points' dimension.
double weighted_moments(const PointBlock& points, const double* weights, Eigen::VectorXd& mean,
                        Eigen::MatrixXd& covariance);

// In-place lower Cholesky factor of a small symmetric matrix (only the lower triangle is read).
// Returns false when the matrix is not positive definite.
bool cholesky_in_place(Eigen::MatrixXd& matrix);

// Lower Cholesky factor; adds the smallest diagonal jitter (1e-10·scale upwards) that makes a
// matrix that is not positive definite factorise. Throws NumericalError if none does.
Eigen::MatrixXd robust_cholesky(const Eigen::MatrixXd& symmetric);

// L⁻¹ of a lower-triangular L (forward substitution), written into `inverse`.
void lower_triangular_inverse(const Eigen::MatrixXd& lower, Eigen::MatrixXd& inverse);

}  // namespace metaacl::gmm
