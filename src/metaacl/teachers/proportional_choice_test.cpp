#include "metaacl/teachers/proportional_choice.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "metaacl/core/rng.hpp"
#include "metaacl/teachers/in_schedule.hpp"

namespace metaacl {
namespace {

// The rule as the published code writes it: subtract the weights from u·Σ until one exceeds it.
int by_subtraction(const std::vector<double>& values, Rng& rng) {
  double total = 0.0;
  for (double v : values) total += std::max(v, 0.0);
  if (!(total > 0.0)) return static_cast<int>(rng.below(values.size()));
  double target = rng.uniform() * total;
  int last_positive = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = std::max(values[i], 0.0);
    if (v <= 0.0) continue;
    last_positive = static_cast<int>(i);
    if (target < v) return last_positive;
    target -= v;
  }
  return last_positive;
}

// Weights that are multiples of 1/8: every sum is exact, so both rules must agree draw for draw.
std::vector<double> eighths(Rng& rng, int count) {
  std::vector<double> values;
  for (int i = 0; i < count; ++i) values.push_back(static_cast<double>(rng.below(40)) / 8.0 - 1.0);
  return values;
}

TEST(ProportionalChoiceTest, SameChoicesAsSubtractingWeights) {
  Rng lists(3);
  for (int trial = 0; trial < 200; ++trial) {
    const auto values = eighths(lists, 1 + static_cast<int>(lists.below(60)));
    Rng a(trial), b(trial);
    for (int draw = 0; draw < 50; ++draw)
      ASSERT_EQ(proportional_choice(values, a), by_subtraction(values, b)) << trial;
  }
}

TEST(ProportionalChoiceTest, KeptValuesThenMoreIsTheConcatenation) {
  Rng lists(5);
  for (int trial = 0; trial < 100; ++trial) {
    const auto kept = eighths(lists, static_cast<int>(lists.below(30)));
    const auto more = eighths(lists, 1 + static_cast<int>(lists.below(10)));
    std::vector<double> all = kept;
    all.insert(all.end(), more.begin(), more.end());
    CumulativeWeights weights;
    weights.assign(kept);
    Rng a(trial), b(trial);
    for (int draw = 0; draw < 50; ++draw)
      ASSERT_EQ(weights.choose(a, more), by_subtraction(all, b)) << trial;
  }
}

TEST(ProportionalChoiceTest, FrequenciesFollowThePositiveWeights) {
  const std::vector<double> values = {1.0, 0.0, 3.0, -2.0};
  Rng rng(11);
  std::vector<int> counts(values.size());
  const int draws = 40000;
  for (int i = 0; i < draws; ++i) ++counts[proportional_choice(values, rng)];
  EXPECT_EQ(counts[1], 0);
  EXPECT_EQ(counts[3], 0);
  EXPECT_NEAR(counts[2] / static_cast<double>(draws), 0.75, 0.01);
}

TEST(ProportionalChoiceTest, AllZeroIsUniformOverEveryIndex) {
  CumulativeWeights weights;
  weights.assign(std::vector<double>{0.0, -1.0});
  const std::vector<double> more = {0.0};
  Rng rng(2);
  std::vector<int> counts(3);
  for (int i = 0; i < 3000; ++i) ++counts[weights.choose(rng, more)];
  for (int c : counts) EXPECT_GT(c, 900);
  EXPECT_DEATH(CumulativeWeights().choose(rng), "empty set");
}

TEST(ProportionalChoiceTest, TruncateAndPushKeepTheSums) {
  CumulativeWeights weights;
  weights.assign(std::vector<double>{1.0, -1.0, 2.0, 4.0});
  EXPECT_EQ(weights.total(), 7.0);
  weights.truncate(2);
  EXPECT_EQ(weights.total(), 1.0);
  weights.push_back(0.5);
  EXPECT_EQ(weights.size(), 3u);
  EXPECT_EQ(weights.total(), 1.5);
}

Niche niche_with_lp(double lp) {
  Niche niche;
  niche.mean = Eigen::VectorXd::Zero(3);
  niche.covariance = Eigen::MatrixXd::Identity(3, 3);
  niche.lp = lp;
  return niche;
}

TEST(ProportionalChoiceTest, InScheduleWeightsFollowItsNiches) {
  CurriculumPriors priors;
  priors.steps.push_back({250, {niche_with_lp(1.0), niche_with_lp(2.0)}, 0.5});
  priors.steps.push_back({500, {niche_with_lp(4.0)}, 0.5});
  InScheduleOptions pool;
  pool.mode = CurriculumMode::kPool;
  InSchedule all(priors, pool);
  EXPECT_EQ(all.lp_weights().size(), 3u);
  EXPECT_EQ(all.lp_weights().total(), 7.0);
  all.set_lp(0, 0.25);
  EXPECT_EQ(all.lp_weights().total(), 6.25);
  all.add_niches({niche_with_lp(0.75)});
  EXPECT_EQ(all.lp_weights().total(), 7.0);

  InScheduleOptions time;
  time.mode = CurriculumMode::kTime;
  time.period = 2;
  InSchedule stepping(priors, time);
  EXPECT_EQ(stepping.lp_weights().total(), 3.0);
  stepping.record(0.0, true);
  EXPECT_TRUE(stepping.record(0.0, true));  // the second GMM
  EXPECT_EQ(stepping.lp_weights().size(), 1u);
  EXPECT_EQ(stepping.lp_weights().total(), 4.0);
}

}  // namespace
}  // namespace metaacl
