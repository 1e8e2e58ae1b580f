#include "metaacl/teachers/again.hpp"

#include <gtest/gtest.h>

#include <deque>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/gaussian_oracle.hpp"

namespace metaacl {
namespace {

TaskSpace unit_square() { return TaskSpace({{"x", 0.0, 1.0}, {"y", 0.0, 1.0}}); }

Niche niche_at(double x, double y, double lp) {
  Eigen::VectorXd mean(3);
  mean << x, y, lp;
  return {mean, Eigen::MatrixXd::Identity(3, 3) * 1e-6, lp};
}

// Three GMMs with one niche each, at x = 0.1, 0.5, 0.9, thresholds 0.3, 0.6, 0.9.
CurriculumPriors three_steps() {
  CurriculumPriors priors;
  for (int i = 0; i < 3; ++i)
    priors.steps.push_back({250LL * (i + 1), {niche_at(0.1 + 0.4 * i, 0.5, 0.5)}, 0.3 * (i + 1)});
  return priors;
}

TEST(InScheduleTest, RewardModeStepsOnlyWhenTheWindowMeanReachesTheThreshold) {
  InSchedule curriculum(three_steps(), {CurriculumMode::kReward, 250, 10, 1.0});
  for (int i = 0; i < 9; ++i) curriculum.record(1.0, true);
  EXPECT_EQ(curriculum.index(), 0);                            // the window is not full yet
  for (int i = 0; i < 20; ++i) curriculum.record(1.0, false);  // tasks from elsewhere do not count
  EXPECT_EQ(curriculum.index(), 0);
  curriculum.record(0.0, true);  // full: mean 0.9 >= 0.3
  EXPECT_EQ(curriculum.index(), 1);
  for (int i = 0; i < 10; ++i) curriculum.record(0.59, true);
  EXPECT_EQ(curriculum.index(), 1);  // 0.59 < 0.6
  curriculum.record(0.7, true);      // the window slides: mean (9·0.59 + 0.7)/10 = 0.601
  EXPECT_EQ(curriculum.index(), 2);
  EXPECT_TRUE(curriculum.at_last());
  for (int i = 0; i < 30; ++i) curriculum.record(1.0, true);
  EXPECT_EQ(curriculum.index(), 2);
}

TEST(InScheduleTest, RewardModeReachesAThresholdOfOneAfterMixedRewards) {
  // Rounding in a running sum once left the mean of ten 1.0 rewards just below 1.0.
  CurriculumPriors priors = three_steps();
  priors.steps[0].reward_threshold = 1.0;
  InSchedule curriculum(priors, {CurriculumMode::kReward, 250, 10, 1.0});
  // With this sequence a running sum gives 0.9999999999999998 after ten 1.0 rewards.
  for (double r : {0.9, 0.03, 0.03, 0.54, 0.94, 0.38, 0.22, 0.42, 0.03}) curriculum.record(r, true);
  for (int i = 0; i < 9; ++i) curriculum.record(1.0, true);
  EXPECT_EQ(curriculum.index(), 0);
  curriculum.record(1.0, true);
  EXPECT_EQ(curriculum.index(), 1);
}

TEST(InScheduleTest, TimeModeStepsEveryPeriodFromItsStart) {
  InSchedule curriculum(three_steps(), {CurriculumMode::kTime, 250, 10, 1.0});
  for (int i = 0; i < 249; ++i) curriculum.record(0.0, true);
  EXPECT_EQ(curriculum.index(), 0);
  curriculum.record(0.0, false);
  EXPECT_EQ(curriculum.index(), 1);
  for (int i = 0; i < 1000; ++i) curriculum.record(0.0, true);
  EXPECT_EQ(curriculum.index(), 2);
}

TEST(InScheduleTest, PoolModeSamplesEveryNiche) {
  InSchedule curriculum(three_steps(), {CurriculumMode::kPool, 250, 10, 1.0});
  EXPECT_EQ(curriculum.current().size(), 3u);
  EXPECT_TRUE(curriculum.at_last());
  AgainOptions options;
  options.use_alp_gmm = false;
  options.curriculum.mode = CurriculumMode::kPool;
  AgainTeacher in_pool(unit_square(), options, three_steps(), 1);
  int near[3] = {0, 0, 0};
  for (int i = 0; i < 3000; ++i) {
    const Task t = in_pool.sample();
    in_pool.update(t, 0.0);
    near[static_cast<int>(std::lround((t[0] - 0.1) / 0.4))]++;
  }
  for (int count : near) EXPECT_NEAR(count / 3000.0, 1.0 / 3.0, 0.04);
}

TEST(InScheduleTest, EmptyPriorsAreRejected) {
  EXPECT_THROW(InSchedule(CurriculumPriors{}, {}), InvalidArgument);
}

TEST(AgainTest, RejectsBadOptionsWhicheverTheSelection) {
  AgainOptions options;
  options.random_ratio_low = -0.1;
  EXPECT_THROW(AgainTeacher(unit_square(), options, three_steps(), 1), InvalidArgument);
  EXPECT_THROW(AgainTeacher(
                   unit_square(), options, [](const KcVector&) { return three_steps(); }, 1),
               InvalidArgument);
  options.random_ratio_low = 0.02;
  EXPECT_THROW(AgainTeacher(unit_square(), options, PriorsProvider{}, 1), InvalidArgument);
}

TEST(AgainTest, InAloneSamplesOnlyItsCurrentNiche) {
  AgainOptions options;
  options.use_alp_gmm = false;
  AgainTeacher in(unit_square(), options, three_steps(), 3);
  EXPECT_FALSE(in.pretraining());
  for (int i = 0; i < 500; ++i) {
    const Task t = in.sample();
    EXPECT_NEAR(t[0], 0.1, 0.01);
    EXPECT_EQ(in.origins().back(), TaskOrigin::kNiche);
    in.update(t, 0.0);  // rewards below the threshold: no step
  }
  EXPECT_EQ(in.curriculum()->index(), 0);
}

TEST(AgainTest, PretrainsWithAlpGmmUntilThePretestThenSelects) {
  AgainOptions options;
  KcVector seen;
  AgainTeacher again(
      unit_square(), options,
      [&](const KcVector& kc) {
        seen = kc;
        return three_steps();
      },
      5);
  for (int i = 0; i < 300; ++i) {
    const Task t = again.sample();
    again.update(t, t[0] < 0.2 ? 0.5 * (i % 2) : 0.0);
  }
  EXPECT_TRUE(again.pretraining());
  EXPECT_EQ(again.alp_gmm().fits().size(), 1u);
  again.observe_kc(KcVector::Constant(3, 7.0));
  EXPECT_FALSE(again.pretraining());
  EXPECT_EQ(seen.size(), 3);
  // The composite GMM: the IN niche (LP 0.5) plus ALP-GMM's Gaussians, and 2% random tasks.
  int niche = 0, alp_gmm = 0, random = 0;
  for (int i = 0; i < 4000; ++i) {
    const Task t = again.sample();
    switch (again.origins().back()) {
      case TaskOrigin::kNiche:
        ++niche;
        break;
      case TaskOrigin::kAlpGmm:
        ++alp_gmm;
        break;
      case TaskOrigin::kRandom:
        ++random;
        break;
    }
    again.update(t, 0.0);
  }
  EXPECT_GT(niche, 0);
  EXPECT_GT(alp_gmm, 0);
  EXPECT_NEAR(random / 4000.0, 0.02, 0.01);
  EXPECT_EQ(again.alp_gmm().updates(), 4300);  // ALP-GMM continued: no new instance
}

TEST(AgainTest, RefreshesNicheLpAtTheEndOfTheCurriculum) {
  CurriculumPriors one_step;
  one_step.steps.push_back({250, {niche_at(0.2, 0.2, 0.9), niche_at(0.8, 0.8, 0.9)}, 0.0});
  AgainOptions options;
  options.random_ratio_low = 0.0;
  AgainTeacher again(unit_square(), options, one_step, 9);
  // Rewards constant everywhere: the ALPs of IN-sampled tasks are 0 (after the first tasks).
  for (int i = 0; i < 600; ++i) {
    const Task t = again.sample();
    again.update(t, 0.5);
  }
  ASSERT_TRUE(again.alp_gmm().has_gmm());
  EXPECT_TRUE(again.TEST_refreshing_lp());
  for (const auto& niche : again.curriculum()->current()) EXPECT_LT(niche.lp, 0.05);
}

// A niche is drawn with probability proportional to its LP (the composite GMM of paper §3).
TEST(AgainTest, ChoosesNichesInProportionToTheirLp) {
  CurriculumPriors one_step;
  one_step.steps.push_back({250, {niche_at(0.2, 0.2, 0.9), niche_at(0.8, 0.8, 0.1)}, 0.0});
  AgainOptions options;
  options.use_alp_gmm = false;
  options.curriculum.mode = CurriculumMode::kPool;
  AgainTeacher in(unit_square(), options, one_step, 4);
  const int n = 20000;
  int first = 0;
  for (int i = 0; i < n; ++i) first += in.sample()[0] < 0.5;
  EXPECT_NEAR(first / static_cast<double>(n), 0.9, 0.01);
}

// At the end of the curriculum each niche's LP becomes the mean of the ALPs of the last
// lp_window episodes drawn from it (this episode's ALP included), refreshed every
// lp_refresh_every such episodes. Checked against windows kept here from the teacher's own ALP.
TEST(AgainTest, RefreshedNicheLpIsTheMeanOfItsLastAlps) {
  CurriculumPriors one_step;
  one_step.steps.push_back({250, {niche_at(0.2, 0.2, 0.7), niche_at(0.8, 0.8, 0.3)}, 0.0});
  AgainOptions options;
  options.random_ratio_low = 0.0;
  options.lp_refresh_every = 20;
  options.lp_window = 30;
  AgainTeacher again(unit_square(), options, one_step, 5);
  Rng rewards(17);
  std::vector<std::deque<double>> windows(2);
  std::vector<double> expected = {0.7, 0.3};
  int added = 0, refreshes = 0;
  for (int i = 0; i < 3000; ++i) {
    const bool was_refreshing = again.TEST_refreshing_lp();
    const Task t = again.sample();
    const bool from_niche = again.last_origin() == TaskOrigin::kNiche;
    again.update(t, rewards.uniform());  // rewards of no pattern: ALPs far from 0
    if (!was_refreshing || !from_niche) continue;
    auto& window = windows[t[0] < 0.5 ? 0 : 1];
    window.push_back(again.alp_gmm().last_alp());
    if (window.size() > 30) window.pop_front();
    if (++added < 20) continue;
    added = 0;
    ++refreshes;
    for (int n = 0; n < 2; ++n) {
      double sum = 0.0;
      for (double alp : windows[n]) sum += alp;
      expected[n] = windows[n].empty() ? 0.0 : sum / windows[n].size();
    }
    for (int n = 0; n < 2; ++n) ASSERT_DOUBLE_EQ(again.curriculum()->current()[n].lp, expected[n]);
  }
  EXPECT_GT(refreshes, 10);
  EXPECT_GT(expected[0] + expected[1], 0.05);  // non-zero ALPs were averaged
}

TEST(OracleTest, StepsWhenTheWindowMeanReachesTheThreshold) {
  const TaskSpace space({{"stump_height", 0.0, 3.0}, {"spacing", 0.0, 6.0}});
  GaussianOracleOptions options;
  options.start = Eigen::Vector2d(0.0, 6.0);
  options.end = Eigen::Vector2d(3.0, 0.0);
  GaussianOracleTeacher oracle(space, options, 2);
  for (int i = 0; i < 100; ++i) oracle.update(oracle.sample(), 0.75);  // just below 230 → 0.76
  EXPECT_EQ(oracle.index(), 0);
  for (int i = 0; i < 49; ++i) oracle.update(oracle.sample(), 0.76);
  EXPECT_EQ(oracle.index(), 0);
  oracle.update(oracle.sample(), 0.77);  // the window of 50 now means >= 0.76
  EXPECT_EQ(oracle.index(), 1);
  EXPECT_NEAR(oracle.current_mean()[0], 3.0 / 49.0, 1e-12);
  double mean_x = 0;
  for (int i = 0; i < 4000; ++i) mean_x += oracle.sample()[0] / 4000;
  EXPECT_GT(mean_x, 0.0);  // clipped at 0, centred at 3/49 with std 0.224
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(space.contains(oracle.sample()));
}

}  // namespace
}  // namespace metaacl
