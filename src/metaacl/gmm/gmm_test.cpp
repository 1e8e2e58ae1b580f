#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "metaacl/core/error.hpp"
#include "metaacl/gmm/em.hpp"
#include "metaacl/gmm/model_selection.hpp"

namespace metaacl::gmm {
namespace {

// n points around each of the given centres (columns), with the given spread.
Eigen::MatrixXd clusters(const Eigen::MatrixXd& centres, int per_cluster, double spread, Rng& rng) {
  Eigen::MatrixXd points(centres.rows(), centres.cols() * per_cluster);
  for (int c = 0; c < centres.cols(); ++c) {
    for (int i = 0; i < per_cluster; ++i) {
      for (int d = 0; d < centres.rows(); ++d)
        points(d, c * per_cluster + i) = centres(d, c) + spread * rng.normal();
    }
  }
  return points;
}

Eigen::MatrixXd three_centres() {
  Eigen::MatrixXd centres(3, 3);
  centres << 0.1, 0.5, 0.9,  //
      0.1, 0.8, 0.3,         //
      0.05, 0.3, 0.0;
  return centres;
}

TEST(GaussianMixtureTest, LogDensityOfOneGaussianMatchesClosedForm) {
  Eigen::MatrixXd cov(2, 2);
  cov << 2.0, 0.3, 0.3, 0.5;
  const GaussianMixture model({1.0}, {Eigen::Vector2d(1.0, -1.0)}, {cov});
  const Eigen::Vector2d x(0.2, 0.4);
  const Eigen::Vector2d diff = x - Eigen::Vector2d(1.0, -1.0);
  const double expected = -0.5 * (2 * std::log(2 * M_PI) + std::log(cov.determinant()) +
                                  diff.dot(cov.inverse() * diff));
  EXPECT_NEAR(model.log_density(Eigen::MatrixXd(x))[0], expected, 1e-12);
}

TEST(GaussianMixtureTest, AicAndBicFollowTheirFormulas) {
  Rng rng(3);
  const Eigen::MatrixXd points = clusters(three_centres(), 40, 0.05, rng);
  Rng fit_rng(1);
  const auto fit = fit_gaussian_mixture(points, 3, fit_rng);
  const int k = 3, dim = 3;
  const int parameters = k * dim * (dim + 1) / 2 + k * dim + k - 1;
  EXPECT_EQ(fit.model.parameter_count(), parameters);
  EXPECT_EQ(parameters, 10 * k - 1);  // docs/reference.md §1.1: p = 10k − 1 for D = 3
  const double n = static_cast<double>(points.cols());
  const double loglik = fit.model.log_density(points).sum();
  EXPECT_NEAR(fit.model.aic(points), -2.0 * loglik + 2.0 * parameters, 1e-9);
  EXPECT_NEAR(fit.model.bic(points), -2.0 * loglik + parameters * std::log(n), 1e-9);
}

TEST(EmTest, LowerBoundNeverDecreases) {
  Rng rng(11);
  // Overlapping clusters make EM take many iterations.
  const Eigen::MatrixXd points = clusters(three_centres(), 80, 0.25, rng);
  for (int k = 2; k <= 6; ++k) {
    Rng fit_rng(k);
    EmOptions options;
    options.tol = 1e-10;
    const auto fit = fit_gaussian_mixture(points, k, fit_rng, options);
    ASSERT_GT(fit.lower_bounds.size(), 3u);
    for (std::size_t i = 1; i < fit.lower_bounds.size(); ++i) {
      EXPECT_GE(fit.lower_bounds[i], fit.lower_bounds[i - 1] - 1e-12)
          << "k=" << k << " iteration " << i;
    }
  }
}

TEST(EmTest, StopsWhenTheChangeIsBelowTol) {
  Rng rng(5);
  const Eigen::MatrixXd points = clusters(three_centres(), 50, 0.2, rng);
  Rng fit_rng(2);
  const auto fit = fit_gaussian_mixture(points, 4, fit_rng);
  ASSERT_TRUE(fit.converged);
  const auto& lb = fit.lower_bounds;
  ASSERT_GE(lb.size(), 2u);
  EXPECT_LT(std::abs(lb[lb.size() - 1] - lb[lb.size() - 2]), 1e-3);
  for (std::size_t i = 1; i + 1 < lb.size(); ++i) EXPECT_GE(std::abs(lb[i] - lb[i - 1]), 1e-3);
}

TEST(EmTest, RecoversWellSeparatedClusters) {
  Rng rng(7);
  const Eigen::MatrixXd centres = three_centres();
  const Eigen::MatrixXd points = clusters(centres, 100, 0.02, rng);
  Rng fit_rng(9);
  const auto fit = fit_gaussian_mixture(points, 3, fit_rng);
  for (int c = 0; c < 3; ++c) {
    double closest = 1e9;
    const GaussianComponent* match = nullptr;
    for (const auto& comp : fit.model.components()) {
      const double dist = (comp.mean - centres.col(c)).norm();
      if (dist < closest) {
        closest = dist;
        match = &comp;
      }
    }
    EXPECT_LT(closest, 0.01) << "centre " << c;
    EXPECT_NEAR(match->weight, 1.0 / 3.0, 1e-9);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(match->covariance(d, d), 0.02 * 0.02, 2e-4);
  }
}

TEST(ModelSelectionTest, BicPicksTheTrueNumberOfClusters) {
  Rng rng(21);
  const Eigen::MatrixXd points = clusters(three_centres(), 80, 0.02, rng);
  SelectionOptions options;
  options.criterion = Criterion::kBic;
  const auto selection = select_gaussian_mixture(points, options, 42);
  EXPECT_EQ(selection.k, 3);
  ASSERT_EQ(selection.candidate_ks.size(), 9u);
  for (double score : selection.scores) EXPECT_GE(score, selection.scores[3 - 2]);
}

TEST(ModelSelectionTest, MatchesScikitLearnWhereTheInitIsUnambiguous) {
  // Reference AICs from scikit-learn 1.2.1, GaussianMixture(k, covariance_type='full',
  // random_state=42).fit(X).aic(X) on these exact points (written out with %.17g). With two
  // or three well-separated clusters every k-means++ draw gives the same partition, so the
  // fits must agree to rounding; for larger k the random init streams differ.
  Rng rng(21);
  const Eigen::MatrixXd points = clusters(three_centres(), 80, 0.02, rng);
  const auto selection = select_gaussian_mixture(points, SelectionOptions{}, 42);
  EXPECT_NEAR(selection.scores[0], -2347.531, 1e-3);  // k = 2
  EXPECT_NEAR(selection.scores[1], -3036.215, 1e-3);  // k = 3
  EXPECT_EQ(selection.iterations[0], 2);
  EXPECT_EQ(selection.iterations[1], 2);
}

TEST(ModelSelectionTest, SameSeedSameModel) {
  Rng rng(4);
  const Eigen::MatrixXd points = clusters(three_centres(), 60, 0.15, rng);
  const auto a = select_gaussian_mixture(points, SelectionOptions{}, 7);
  const auto b = select_gaussian_mixture(points, SelectionOptions{}, 7);
  ASSERT_EQ(a.k, b.k);
  for (int c = 0; c < a.k; ++c) EXPECT_EQ(a.model.component(c).mean, b.model.component(c).mean);
}

void expect_finite(const GaussianMixture& model, const Eigen::MatrixXd& points) {
  for (const auto& comp : model.components()) {
    EXPECT_TRUE(std::isfinite(comp.weight));
    EXPECT_TRUE(comp.mean.allFinite());
    EXPECT_TRUE(comp.covariance.allFinite());
  }
  EXPECT_TRUE(std::isfinite(model.aic(points)));
}

TEST(DegenerateWindowTest, DuplicatePointsGiveFiniteFits) {
  Eigen::MatrixXd points(3, 250);
  for (int i = 0; i < 250; ++i)
    points.col(i) = (i % 2 == 0) ? Eigen::Vector3d(0, 0, 0) : Eigen::Vector3d(1, 1, 0);
  const auto selection =
      select_gaussian_mixture(points, SelectionOptions{}, 1);  // 2 distinct points, k up to 10
  expect_finite(selection.model, points);
  EXPECT_EQ(selection.candidate_ks.size(), 9u);
  for (double score : selection.scores) EXPECT_TRUE(std::isfinite(score));
}

TEST(DegenerateWindowTest, ConstantColumnGivesFiniteFits) {
  Rng rng(2);
  Eigen::MatrixXd points(3, 250);
  for (int i = 0; i < 250; ++i) points.col(i) << rng.uniform(), rng.uniform(), 0.0;  // ALP all zero
  const auto selection = select_gaussian_mixture(points, SelectionOptions{}, 1);
  expect_finite(selection.model, points);
}

TEST(DegenerateWindowTest, AllPointsIdenticalGivesFiniteFits) {
  const Eigen::MatrixXd points = Eigen::MatrixXd::Constant(3, 250, 0.5);
  const auto selection = select_gaussian_mixture(points, SelectionOptions{}, 1);
  expect_finite(selection.model, points);
}

TEST(DegenerateWindowTest, FewerPointsThanComponentsSkipsLargeK) {
  Rng rng(2);
  Eigen::MatrixXd points = Eigen::MatrixXd::Random(3, 4);
  const auto selection = select_gaussian_mixture(points, SelectionOptions{}, 1);
  EXPECT_EQ(selection.candidate_ks, (std::vector<int>{2, 3, 4}));
}

TEST(DegenerateWindowTest, NonFiniteInputIsRejected) {
  Eigen::MatrixXd points = Eigen::MatrixXd::Zero(2, 10);
  points(1, 3) = std::nan("");
  Rng rng(1);
  EXPECT_THROW(fit_gaussian_mixture(points, 2, rng), InvalidArgument);
}

TEST(SamplingTest, ComponentSamplesFollowItsMoments) {
  Eigen::MatrixXd cov(3, 3);
  cov << 0.04, 0.01, 0.002, 0.01, 0.09, -0.003, 0.002, -0.003, 0.01;
  const Eigen::Vector3d mean(0.3, 0.6, 0.1);
  const GaussianMixture model({1.0}, {mean}, {cov});
  Rng rng(8);
  const int n = 200000;
  Eigen::MatrixXd draws(3, n);
  for (int i = 0; i < n; ++i) draws.col(i) = model.sample_component(0, rng);
  const Eigen::Vector3d sample_mean = draws.rowwise().mean();
  const Eigen::MatrixXd centred = draws.colwise() - sample_mean;
  const Eigen::MatrixXd sample_cov = centred * centred.transpose() / (n - 1);
  EXPECT_LT((sample_mean - mean).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT((sample_cov - cov).cwiseAbs().maxCoeff(), 1.5e-3);

  // The marginal of the first two coordinates has the leading block of the covariance.
  Eigen::MatrixXd marginal(2, n);
  for (int i = 0; i < n; ++i) marginal.col(i) = model.sample_component(0, rng, 2);
  const Eigen::Vector2d marginal_mean = marginal.rowwise().mean();
  const Eigen::MatrixXd marginal_centred = marginal.colwise() - marginal_mean;
  const Eigen::MatrixXd marginal_cov = marginal_centred * marginal_centred.transpose() / (n - 1);
  EXPECT_LT((marginal_cov - cov.topLeftCorner(2, 2)).cwiseAbs().maxCoeff(), 1.5e-3);
}

TEST(SamplingTest, MixtureSamplesFollowTheWeights) {
  const Eigen::MatrixXd tiny = Eigen::MatrixXd::Identity(1, 1) * 1e-6;
  const GaussianMixture model(
      {0.25, 0.75}, {Eigen::VectorXd::Constant(1, -5.0), Eigen::VectorXd::Constant(1, 5.0)},
      {tiny, tiny});
  Rng rng(1);
  int positive = 0;
  for (int i = 0; i < 40000; ++i) positive += model.sample(rng)[0] > 0 ? 1 : 0;
  EXPECT_NEAR(positive / 40000.0, 0.75, 0.01);
}

}  // namespace
}  // namespace metaacl::gmm
