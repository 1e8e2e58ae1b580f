#include "metaacl/stats/summary.hpp"

#include <gtest/gtest.h>

namespace metaacl::stats {
namespace {

TEST(StatsTest, MeanStdSem) {
  const std::vector<double> v = {2, 4, 4, 4, 5, 5, 7, 9};
  EXPECT_DOUBLE_EQ(mean(v), 5.0);
  EXPECT_NEAR(standard_deviation(v), 2.138089935, 1e-9);  // sample std (n-1)
  EXPECT_NEAR(standard_error(v), 2.138089935 / std::sqrt(8.0), 1e-9);
}

TEST(StatsTest, WelchMatchesScipy) {
  // scipy 1.10: ttest_ind(a, b, equal_var=False) gives t = -3.6007094407700695, p =
  // 0.0012904331306382985.
  const std::vector<double> a = {19.7, 20.6, 21.2, 20.1, 20.9, 18.6, 20.4, 20.3,
                                 21.7, 19.8, 20.5, 19.2, 20.0, 21.1, 20.8};
  const std::vector<double> b = {21.4, 20.1, 22.7, 21.8, 20.9, 23.2, 21.3, 22.0,
                                 20.2, 22.5, 21.6, 19.8, 22.9, 21.0, 21.7};
  const WelchResult result = welch_t_test(a, b);
  EXPECT_NEAR(result.t, -3.6007094407700695, 1e-10);
  EXPECT_NEAR(result.p_two_sided, 0.0012904331306382985, 1e-10);
  EXPECT_NEAR(welch_t_test(a, a).p_two_sided, 1.0, 1e-12);
}

TEST(StatsTest, WelchKnownValue) {
  // a = {1..6} (var 3.5) and b = a − δ with δ = 2·√(2·3.5/6): t = 2, df = 10 exactly;
  // scipy: 2·t.sf(2, 10) = 0.07338803477074039.
  std::vector<double> a = {1, 2, 3, 4, 5, 6}, b;
  const double delta = 2.0 * std::sqrt(2.0 * 3.5 / 6.0);
  for (double v : a) b.push_back(v - delta);
  const WelchResult result = welch_t_test(a, b);
  EXPECT_NEAR(result.t, 2.0, 1e-12);
  EXPECT_NEAR(result.degrees_of_freedom, 10.0, 1e-9);
  EXPECT_NEAR(result.p_two_sided, 0.07338803477074, 1e-9);  // 2·(1 − T_10(2))
}

TEST(StatsTest, PcaFindsTheMainAxis) {
  Eigen::MatrixXd data(5, 3);
  data << 0, 0, 1, 1, 1, 1, 2, 2, 1, 3, 3, 1, 4, 4, 1.001;
  const Eigen::MatrixXd projected = pca_project(data, 2);
  ASSERT_EQ(projected.cols(), 2);
  // Along (1,1,0)/√2 the points are spread by √2 per step.
  EXPECT_NEAR(std::abs(projected(4, 0) - projected(0, 0)), 4.0 * std::sqrt(2.0), 1e-3);
  EXPECT_LT(projected.col(1).cwiseAbs().maxCoeff(), 1e-2);
}

}  // namespace
}  // namespace metaacl::stats
