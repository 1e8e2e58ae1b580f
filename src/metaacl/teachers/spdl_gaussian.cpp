#include "metaacl/teachers/spdl_gaussian.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>

#include "metaacl/core/check.hpp"

namespace metaacl {
namespace {

// The weights of a gradient G = ∂f/∂L (only its lower triangle read): ∂f/∂log L_ii = G_ii L_ii,
// ∂f/∂L_ik = G_ik (i > k), written from `out[offset]` on in the weight order.
void put_chol_gradient(const Eigen::MatrixXd& g, const Eigen::MatrixXd& chol, int offset,
                       Eigen::Ref<Eigen::VectorXd> out) {
  const int d = static_cast<int>(chol.rows());
  for (int i = 0; i < d; ++i) out[offset + i] = g(i, i) * chol(i, i);
  int at = offset + d;
  for (int i = 1; i < d; ++i) {
    for (int k = 0; k < i; ++k) out[at++] = g(i, k);
  }
}

}  // namespace

int spdl_weight_count(int dim) { return dim + dim + dim * (dim - 1) / 2; }

Eigen::VectorXd SpdlGaussian::weights() const {
  const int d = dim();
  Eigen::VectorXd w(spdl_weight_count(d));
  w.head(d) = mean;
  for (int i = 0; i < d; ++i) w[d + i] = std::log(chol(i, i));
  int at = 2 * d;
  for (int i = 1; i < d; ++i) {
    for (int k = 0; k < i; ++k) w[at++] = chol(i, k);
  }
  return w;
}

SpdlGaussian SpdlGaussian::from_covariance(Eigen::VectorXd mean, const Eigen::MatrixXd& sigma) {
  Eigen::LLT<Eigen::MatrixXd> llt(sigma);
  METAACL_CHECK(llt.info() == Eigen::Success, "SPDL: a covariance must be positive definite");
  return SpdlGaussian{.mean = std::move(mean), .chol = llt.matrixL()};
}

SpdlGaussian SpdlGaussian::from_weights(const Eigen::VectorXd& w, int d) {
  METAACL_CHECK(w.size() == spdl_weight_count(d), "SPDL: weights of the wrong size");
  SpdlGaussian g{.mean = w.head(d), .chol = Eigen::MatrixXd::Zero(d, d)};
  for (int i = 0; i < d; ++i) g.chol(i, i) = std::exp(w[d + i]);
  int at = 2 * d;
  for (int i = 1; i < d; ++i) {
    for (int k = 0; k < i; ++k) g.chol(i, k) = w[at++];
  }
  return g;
}

Eigen::VectorXd spdl_log_densities(const SpdlGaussian& g, const Eigen::MatrixXd& points,
                                   Eigen::MatrixXd* gradients) {
  const int d = g.dim();
  const Eigen::Index n = points.cols();
  const auto lower = g.chol.triangularView<Eigen::Lower>();
  // z = L⁻¹ (x − μ), one column per point.
  const Eigen::MatrixXd z = lower.solve(points.colwise() - g.mean);
  const double log_det = g.chol.diagonal().array().log().sum();
  const double constant = -0.5 * d * std::log(2.0 * std::numbers::pi) - log_det;
  Eigen::VectorXd out = (constant - 0.5 * z.colwise().squaredNorm().array()).matrix().transpose();
  if (gradients != nullptr) {
    const Eigen::MatrixXd v = lower.transpose().solve(z);  // v = L⁻ᵀ z = Σ⁻¹ (x − μ)
    gradients->resize(spdl_weight_count(d), n);
    gradients->topRows(d) = v;
    for (Eigen::Index j = 0; j < n; ++j) {
      // ∂/∂L = v zᵀ − diag(1/L_ii) (lower triangle).
      Eigen::MatrixXd dl = v.col(j) * z.col(j).transpose();
      dl.diagonal() -= g.chol.diagonal().cwiseInverse();
      put_chol_gradient(dl, g.chol, d, gradients->col(j));
    }
  }
  return out;
}

double spdl_kl(const SpdlGaussian& p, const SpdlGaussian& q, Eigen::VectorXd* grad_q) {
  const int d = q.dim();
  const auto lower = q.chol.triangularView<Eigen::Lower>();
  const Eigen::MatrixXd m = lower.solve(p.chol);               // M = L_q⁻¹ L_p
  const Eigen::VectorXd delta = lower.solve(q.mean - p.mean);  // δ = L_q⁻¹ (μ_q − μ_p)
  const double log_det_q = q.chol.diagonal().array().log().sum();
  const double log_det_p = p.chol.diagonal().array().log().sum();
  const double kl = 0.5 * (m.squaredNorm() + delta.squaredNorm() - d) + log_det_q - log_det_p;
  if (grad_q != nullptr) {
    grad_q->resize(spdl_weight_count(d));
    grad_q->head(d) = lower.transpose().solve(delta);  // Σ_q⁻¹ (μ_q − μ_p)
    // ∂/∂L_q = −L_q⁻ᵀ (M Mᵀ + δ δᵀ) + diag(1/L_ii).
    const Eigen::MatrixXd inner = m * m.transpose() + delta * delta.transpose();
    Eigen::MatrixXd dl = -lower.transpose().solve(inner);
    dl.diagonal() += q.chol.diagonal().cwiseInverse();
    put_chol_gradient(dl, q.chol, d, *grad_q);
  }
  return kl;
}

}  // namespace metaacl
