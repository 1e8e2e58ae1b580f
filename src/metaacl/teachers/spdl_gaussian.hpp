// SPDL's context distribution: a Gaussian N(μ, L Lᵀ) over the task space held as the published
// code's weight vector (currot's and TeachMyAgent's GaussianTorchDistribution): w = [μ (D),
// log L_ii (D), L's strictly lower entries (D(D−1)/2) in numpy's tril_indices(D, −1) order, row
// by row: (1,0), (2,0), (2,1), ...]. The functions below give what the SPDL update needs of it,
// each with its gradient with respect to the weights of the Gaussian being optimised.
//   SpdlGaussian g = SpdlGaussian::from_covariance(mean, sigma);
//   Eigen::VectorXd w = g.weights();                   // SpdlGaussian::from_weights(w, D)
//   double kl = spdl_kl(old_g, g, &grad);              // KL(old‖g), ∂/∂w
#pragma once

#include <Eigen/Core>

namespace metaacl {

struct SpdlGaussian {
  Eigen::VectorXd mean;  // μ
  Eigen::MatrixXd chol;  // L: lower triangular, positive diagonal, Σ = L Lᵀ

  int dim() const { return static_cast<int>(mean.size()); }
  Eigen::MatrixXd covariance() const { return chol * chol.transpose(); }
  Eigen::VectorXd weights() const;
  // REQUIRES: `covariance` symmetric positive definite.
  static SpdlGaussian from_covariance(Eigen::VectorXd mean, const Eigen::MatrixXd& covariance);
  // REQUIRES: weights.size() == spdl_weight_count(dim).
  static SpdlGaussian from_weights(const Eigen::VectorXd& weights, int dim);
};

// D + D + D(D−1)/2.
int spdl_weight_count(int dim);

// log N(x_j; μ, Σ) for each column x_j of `points` (D × n). With `gradients`, its column j is
// ∂ log N(x_j) / ∂w: with z = L⁻¹(x − μ) and v = L⁻ᵀ z, ∂/∂μ = v, ∂/∂log L_ii = v_i z_i L_ii − 1,
// ∂/∂L_ik = v_i z_k (i > k).
Eigen::VectorXd spdl_log_densities(const SpdlGaussian& g, const Eigen::MatrixXd& points,
                                   Eigen::MatrixXd* gradients = nullptr);

// KL(p‖q) = ½ [tr(Σ_q⁻¹ Σ_p) + (μ_q − μ_p)ᵀ Σ_q⁻¹ (μ_q − μ_p) − D] + log det L_q − log det L_p,
// and with `grad_q`, its gradient with respect to q's weights (p fixed).
double spdl_kl(const SpdlGaussian& p, const SpdlGaussian& q, Eigen::VectorXd* grad_q = nullptr);

}  // namespace metaacl
