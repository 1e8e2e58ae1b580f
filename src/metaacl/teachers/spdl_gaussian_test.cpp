#include "metaacl/teachers/spdl_gaussian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace metaacl {
namespace {

SpdlGaussian full_2d(double mx, double my, double sx, double sy, double rho) {
  Eigen::Matrix2d sigma;
  sigma << sx * sx, rho * sx * sy, rho * sx * sy, sy * sy;
  return SpdlGaussian::from_covariance(Eigen::Vector2d(mx, my), sigma);
}

// Rule: the weights are [μ, log L_ii, L's strictly lower entries row by row] and read back to
// the same Gaussian.
TEST(SpdlGaussianTest, WeightsAreMeanLogDiagonalThenLowerEntries) {
  SpdlGaussian g{.mean = Eigen::Vector3d(1, 2, 3), .chol = Eigen::Matrix3d::Zero()};
  g.chol << 2, 0, 0, 0.5, 3, 0, -1, 0.25, 4;
  const Eigen::VectorXd w = g.weights();
  ASSERT_EQ(w.size(), spdl_weight_count(3));
  ASSERT_EQ(w.size(), 9);
  EXPECT_DOUBLE_EQ(w[3], std::log(2.0));
  EXPECT_DOUBLE_EQ(w[5], std::log(4.0));
  EXPECT_EQ(w[6], 0.5);   // (1,0)
  EXPECT_EQ(w[7], -1.0);  // (2,0)
  EXPECT_EQ(w[8], 0.25);  // (2,1)
  const SpdlGaussian back = SpdlGaussian::from_weights(w, 3);
  EXPECT_LT((back.chol - g.chol).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(back.mean, g.mean);
}

// Rule: log N(x; μ, Σ) and KL(p‖q) are the closed forms (1-D values worked by hand).
TEST(SpdlGaussianTest, LogDensityAndKlAreTheClosedForms) {
  const SpdlGaussian p{.mean = Eigen::VectorXd::Zero(1), .chol = Eigen::MatrixXd::Ones(1, 1)};
  const SpdlGaussian q{.mean = Eigen::VectorXd::Ones(1), .chol = 2 * Eigen::MatrixXd::Ones(1, 1)};
  // KL(N(0,1) ‖ N(1,4)) = log 2 + (1 + 1)/8 − 1/2.
  EXPECT_NEAR(spdl_kl(p, q), std::log(2.0) + 0.25 - 0.5, 1e-15);
  EXPECT_NEAR(spdl_kl(q, q), 0.0, 1e-15);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Constant(1, 1, 2.0);
  EXPECT_NEAR(spdl_log_densities(q, x)[0], -0.5 * std::log(2 * std::numbers::pi * 4) - 1.0 / 8,
              1e-14);
}

// Rule: the gradients with respect to the weights are those of the functions (central finite
// differences, full 2-D covariance).
TEST(SpdlGaussianTest, GradientsMatchFiniteDifferences) {
  const SpdlGaussian p = full_2d(0.3, -0.2, 1.1, 0.7, 0.4);
  const SpdlGaussian q = full_2d(-0.5, 0.6, 0.8, 1.3, -0.3);
  Eigen::MatrixXd x(2, 3);
  x << 0.1, -1.0, 2.0, 0.4, 0.9, -0.7;
  const Eigen::VectorXd w = q.weights();
  Eigen::VectorXd kl_grad;
  Eigen::MatrixXd lp_grad;
  spdl_kl(p, q, &kl_grad);
  spdl_log_densities(q, x, &lp_grad);
  const double h = 1e-6;
  for (int k = 0; k < w.size(); ++k) {
    Eigen::VectorXd up = w, down = w;
    up[k] += h;
    down[k] -= h;
    const auto qu = SpdlGaussian::from_weights(up, 2), qd = SpdlGaussian::from_weights(down, 2);
    EXPECT_NEAR(kl_grad[k], (spdl_kl(p, qu) - spdl_kl(p, qd)) / (2 * h), 1e-7) << "weight " << k;
    const Eigen::VectorXd fd = (spdl_log_densities(qu, x) - spdl_log_densities(qd, x)) / (2 * h);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(lp_grad(k, j), fd[j], 1e-7) << k << ", " << j;
  }
}

}  // namespace
}  // namespace metaacl
