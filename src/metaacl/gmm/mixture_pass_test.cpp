#include "metaacl/gmm/mixture_pass.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>

#include "metaacl/core/error.hpp"
#include "metaacl/core/rng.hpp"
#include "metaacl/gmm/em.hpp"
#include "metaacl/gmm/gaussian_mixture.hpp"
#include "metaacl/gmm/model_selection.hpp"

namespace metaacl::gmm {
namespace {

// A random mixture of k full-covariance Gaussians in `dim` dimensions.
GaussianMixture random_mixture(int k, int dim, Rng& rng) {
  std::vector<double> weights;
  std::vector<Eigen::VectorXd> means;
  std::vector<Eigen::MatrixXd> covariances;
  for (int c = 0; c < k; ++c) {
    weights.push_back(0.1 + rng.uniform());
    Eigen::VectorXd mean(dim);
    Eigen::MatrixXd root(dim, dim);
    for (int d = 0; d < dim; ++d) mean[d] = rng.uniform(-1.0, 1.0);
    for (int i = 0; i < dim * dim; ++i) root.data()[i] = 0.3 * rng.normal();
    means.push_back(mean);
    covariances.push_back(root * root.transpose() + 0.01 * Eigen::MatrixXd::Identity(dim, dim));
  }
  return GaussianMixture(weights, means, covariances);
}

Eigen::MatrixXd random_points(int dim, int n, Rng& rng) {
  Eigen::MatrixXd points(dim, n);
  for (int i = 0; i < dim * n; ++i) points.data()[i] = rng.uniform(-1.5, 1.5);
  return points;
}

// The pass's quantities computed the textbook way, point by point, with Eigen's LLT.
struct Expected {
  Eigen::VectorXd log_p;
  ResponsibilitySums sums;
};

Expected textbook(const GaussianMixture& model, const Eigen::MatrixXd& x) {
  const int k = model.size(), dim = model.dimension();
  const auto n = x.cols();
  Expected out;
  out.log_p.resize(n);
  out.sums.count.assign(k, 0.0);
  out.sums.first.assign(k * dim, 0.0);
  out.sums.second.assign(k * dim * dim, 0.0);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::VectorXd lp(k);
    for (int c = 0; c < k; ++c) {
      const auto& comp = model.component(c);
      const Eigen::LLT<Eigen::MatrixXd> llt(comp.covariance);
      const Eigen::VectorXd y = x.col(i) - comp.mean;
      const double mahalanobis = y.dot(llt.solve(y));
      const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
      lp[c] = std::log(comp.weight) -
              0.5 * (dim * std::log(2.0 * std::numbers::pi) + log_det + mahalanobis);
    }
    const double top = lp.maxCoeff();
    out.log_p[i] = top + std::log((lp.array() - top).exp().sum());
    for (int c = 0; c < k; ++c) {
      const double r = std::exp(lp[c] - out.log_p[i]);
      const Eigen::VectorXd y = x.col(i) - model.component(c).mean;
      out.sums.count[c] += r;
      for (int a = 0; a < dim; ++a) {
        out.sums.first[c * dim + a] += r * y[a];
        for (int b = 0; b < dim; ++b) out.sums.second[(c * dim + a) * dim + b] += r * y[a] * y[b];
      }
    }
  }
  return out;
}

void expect_close(const std::vector<double>& actual, const std::vector<double>& expected,
                  const char* what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t i = 0; i < actual.size(); ++i)
    EXPECT_NEAR(actual[i], expected[i], 1e-10 * (1.0 + std::abs(expected[i]))) << what << " " << i;
}

// Every specialised dimension (1-4), the generic one (6), a single point, a partial last block
// and whole blocks only.
TEST(MixturePassTest, MatchesTheTextbookComputation) {
  Rng rng(5);
  for (int dim : {1, 2, 3, 4, 6}) {
    for (int n : {1, 7, 16, 250}) {
      for (int k : {1, 3, 10}) {
        SCOPED_TRACE(testing::Message() << "D = " << dim << ", n = " << n << ", k = " << k);
        const GaussianMixture model = random_mixture(k, dim, rng);
        const Eigen::MatrixXd x = random_points(dim, n, rng);
        const Expected expected = textbook(model, x);
        MixturePass pass{PointBlock(x)};
        ResponsibilitySums sums;
        std::vector<double> log_p(n);
        const double total = pass.run(model.pass_parameters(), &sums, log_p.data());
        EXPECT_NEAR(total, expected.log_p.sum(), 1e-10 * (1.0 + std::abs(total)));
        expect_close(log_p, {expected.log_p.begin(), expected.log_p.end()}, "log p");
        expect_close(sums.count, expected.sums.count, "R");
        expect_close(sums.first, expected.sums.first, "F");
        expect_close(sums.second, expected.sums.second, "S");
      }
    }
  }
}

TEST(MixturePassTest, RefusesAMixtureOfAnotherDimension) {
  Rng rng(2);
  MixturePass pass{PointBlock(random_points(3, 10, rng))};
  EXPECT_THROW(pass.run(random_mixture(2, 2, rng).pass_parameters()), InvalidArgument);
}

// The AVX-512 kernels and the build's own (AVX2) ones give the same bits, so a seed gives the
// same numbers on either CPU: a whole model selection, k-means included.
TEST(MixturePassTest, BothKernelsGiveTheSameSelection) {
  if (!widest_is_avx512()) GTEST_SKIP() << "this CPU has no AVX-512";
  Rng rng(9);
  for (int dim : {2, 3, 5}) {
    const PointBlock points(random_points(dim, 251, rng));
    SelectionOptions wide, build_target;
    build_target.em.kernel = Kernel::kBuildTarget;
    const auto a = select_gaussian_mixture(points, wide, 17);
    const auto b = select_gaussian_mixture(points, build_target, 17);
    EXPECT_EQ(a.scores, b.scores) << "D = " << dim;
    EXPECT_EQ(a.iterations, b.iterations) << "D = " << dim;
    for (int c = 0; c < a.k; ++c) {
      EXPECT_EQ(a.model.component(c).mean, b.model.component(c).mean);
      EXPECT_EQ(a.model.component(c).covariance, b.model.component(c).covariance);
    }
  }
}

}  // namespace
}  // namespace metaacl::gmm
