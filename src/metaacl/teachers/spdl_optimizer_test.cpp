#include "metaacl/teachers/spdl_optimizer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "metaacl/teachers/spdl_gaussian.hpp"

namespace metaacl {
namespace {

// The moment match of the mixture w·t + (1 − w)·o: the Gaussian p minimising
// w·KL(t‖p) + (1 − w)·KL(o‖p).
SpdlGaussian moment_match(const SpdlGaussian& t, const SpdlGaussian& o, double w) {
  const Eigen::VectorXd mean = w * t.mean + (1 - w) * o.mean;
  const Eigen::VectorXd gap = t.mean - o.mean;
  const Eigen::MatrixXd cov =
      w * t.covariance() + (1 - w) * o.covariance() + w * (1 - w) * gap * gap.transpose();
  return SpdlGaussian::from_covariance(mean, cov);
}

// min_p KL(t‖p) subject to KL(o‖p) <= ε over p's weights.
SpdlProblem move_toward(const SpdlGaussian& t, const SpdlGaussian& o, double eps) {
  const int d = t.dim();
  return SpdlProblem{.objective =
                         [t, d](const Eigen::VectorXd& w, Eigen::VectorXd* g) {
                           return spdl_kl(t, SpdlGaussian::from_weights(w, d), g);
                         },
                     .constraints = {[o, d, eps](const Eigen::VectorXd& w, Eigen::VectorXd* g) {
                       return spdl_kl(o, SpdlGaussian::from_weights(w, d), g) - eps;
                     }}};
}

SpdlGaussian old_2d() {
  Eigen::Matrix2d sigma;
  sigma << 0.04, 0.01, 0.01, 0.09;
  return SpdlGaussian::from_covariance(Eigen::Vector2d(0.2, 0.3), sigma);
}
SpdlGaussian target_2d() {
  Eigen::Matrix2d sigma;
  sigma << 1.0, -0.3, -0.3, 0.5;
  return SpdlGaussian::from_covariance(Eigen::Vector2d(1.5, -0.5), sigma);
}

// Rule: a KL-bounded move of a Gaussian toward a target ends where the closed form does: the
// moment match of the mixture w·t + (1 − w)·o whose KL(o‖·) is ε (w found by bisection), with
// the bound active (full 2-D covariances).
TEST(SpdlOptimizerTest, KlBoundedMoveTowardATargetReachesTheClosedForm) {
  const SpdlGaussian o = old_2d(), t = target_2d();
  for (double eps : {0.05, 0.25, 1.0}) {
    double lo = 0.0, hi = 1.0;  // KL(o‖p(w)) grows with w
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (spdl_kl(o, moment_match(t, o, mid)) > eps ? hi : lo) = mid;
    }
    const SpdlGaussian expected = moment_match(t, o, 0.5 * (lo + hi));
    const SpdlSolution s = spdl_minimise(move_toward(t, o, eps), o.weights());
    ASSERT_TRUE(s.converged) << eps;
    const SpdlGaussian got = SpdlGaussian::from_weights(s.x, 2);
    EXPECT_LT((got.mean - expected.mean).cwiseAbs().maxCoeff(), 1e-7) << eps;
    EXPECT_LT((got.covariance() - expected.covariance()).cwiseAbs().maxCoeff(), 1e-7) << eps;
    EXPECT_NEAR(spdl_kl(o, got), eps, 1e-9) << eps;  // active
    EXPECT_GT(s.multipliers[0], 0.0) << eps;
  }
}

// Rule: with a bound that does not bind, the solution is the unconstrained optimum (the target
// itself) and the constraint's multiplier is 0.
TEST(SpdlOptimizerTest, InactiveConstraintLeavesTheUnconstrainedOptimum) {
  const SpdlGaussian o = old_2d(), t = target_2d();
  const double eps = 2.0 * spdl_kl(o, t);
  const SpdlSolution s = spdl_minimise(move_toward(t, o, eps), o.weights());
  ASSERT_TRUE(s.converged);
  EXPECT_LT((s.x - t.weights()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(s.multipliers[0], 0.0);
}

// Rule: a linear objective of the mean under ½ (μ − μ₀)ᵀ Σ⁻¹ (μ − μ₀) <= ε ends at
// μ₀ + sqrt(2ε / gᵀΣg) Σ g.
TEST(SpdlOptimizerTest, LinearObjectiveUnderAQuadraticBoundEndsOnTheEllipse) {
  const Eigen::Vector2d mu0(0.5, -1.0), g(1.0, 2.0);
  Eigen::Matrix2d sigma;
  sigma << 0.5, 0.2, 0.2, 0.3;
  const Eigen::Matrix2d inv = sigma.inverse();
  const double eps = 0.3;
  SpdlProblem problem{.objective =
                          [g](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
                            if (grad != nullptr) *grad = -g;
                            return -g.dot(x);
                          },
                      .constraints = {[&](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
                        const Eigen::VectorXd r = x - mu0;
                        if (grad != nullptr) *grad = inv * r;
                        return 0.5 * r.dot(inv * r) - eps;
                      }}};
  const SpdlSolution s = spdl_minimise(problem, mu0);
  ASSERT_TRUE(s.converged);
  const Eigen::Vector2d expected = mu0 + std::sqrt(2 * eps / g.dot(sigma * g)) * sigma * g;
  EXPECT_LT((s.x - expected).cwiseAbs().maxCoeff(), 1e-8);
}

// Rule: a lower bound on a variable holds exactly at the end, and is active where the
// unconstrained optimum lies below it (1-D: target std 0.1, bound log σ >= log 0.5, ε large:
// σ = 0.5, μ = the target's).
TEST(SpdlOptimizerTest, BoundsHoldAtTheEnd) {
  const SpdlGaussian t{.mean = Eigen::VectorXd::Constant(1, 0.7),
                       .chol = Eigen::MatrixXd::Constant(1, 1, 0.1)};
  const SpdlGaussian o{.mean = Eigen::VectorXd::Zero(1), .chol = Eigen::MatrixXd::Ones(1, 1)};
  SpdlProblem problem = move_toward(t, o, 100.0);
  problem.lower = Eigen::Vector2d(-1e300, std::log(0.5));
  const SpdlSolution s = spdl_minimise(problem, o.weights());
  ASSERT_TRUE(s.converged);
  EXPECT_GE(s.x[1], std::log(0.5));
  EXPECT_NEAR(s.x[1], std::log(0.5), 1e-9);
  EXPECT_NEAR(s.x[0], 0.7, 1e-7);
}

// Rule: the solver is deterministic: the same problem gives the same bits.
TEST(SpdlOptimizerTest, SameProblemSameBits) {
  const SpdlSolution a =
      spdl_minimise(move_toward(target_2d(), old_2d(), 0.25), old_2d().weights());
  const SpdlSolution b =
      spdl_minimise(move_toward(target_2d(), old_2d(), 0.25), old_2d().weights());
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

}  // namespace
}  // namespace metaacl
