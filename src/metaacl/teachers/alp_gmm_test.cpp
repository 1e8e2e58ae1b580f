#include "metaacl/teachers/alp_gmm.hpp"

#include <gtest/gtest.h>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/random_teacher.hpp"

namespace metaacl {
namespace {

TaskSpace parkour_like_space() { return TaskSpace({{"gate_y", 2.5, 7.5}, {"spacing", 0.0, 6.0}}); }

// A student with learning progress only in one corner: noisy rewards there, 0 elsewhere.
double corner_reward(const Task& task, Rng& rng) {
  return (task[0] < 3.5 && task[1] < 1.2) ? rng.uniform() : 0.0;
}

TEST(AlpGmmTest, BootstrapsWithRandomTasksThenFitsEveryWindow) {
  AlpGmmTeacher teacher(parkour_like_space(), AlpGmmOptions{}, 3);
  Rng env_rng(1);
  for (int episode = 0; episode < 1000; ++episode) {
    if (episode < 250) {
      EXPECT_FALSE(teacher.has_gmm());
    }
    const Task task = teacher.sample();
    teacher.update(task, corner_reward(task, env_rng));
  }
  ASSERT_EQ(teacher.fits().size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(teacher.fits()[i].episode, 250 * (i + 1));
  for (int i = 0; i < 250; ++i) EXPECT_EQ(teacher.TEST_gaussians()[i], kUniformTask) << i;
  int from_gaussians = 0;
  for (int i = 250; i < 1000; ++i) from_gaussians += teacher.TEST_gaussians()[i] != kUniformTask;
  EXPECT_NEAR(from_gaussians / 750.0, 0.9, 0.04);  // ρ_rnd = 10%
}

TEST(AlpGmmTest, SamplesStayInsideTheBounds) {
  const TaskSpace space = parkour_like_space();
  AlpGmmTeacher teacher(space, AlpGmmOptions{}, 5);
  Rng env_rng(2);
  for (int episode = 0; episode < 3000; ++episode) {
    const Task task = teacher.sample();
    ASSERT_TRUE(space.contains(task)) << "episode " << episode;
    teacher.update(task, corner_reward(task, env_rng));
  }
}

TEST(AlpGmmTest, FocusesOnTheRegionWithLearningProgress) {
  AlpGmmTeacher teacher(parkour_like_space(), AlpGmmOptions{}, 7);
  Rng env_rng(3);
  int in_corner = 0, gaussian_samples = 0;
  for (int episode = 0; episode < 4000; ++episode) {
    const Task task = teacher.sample();
    if (episode >= 2000 && teacher.TEST_gaussians().back() != kUniformTask) {
      ++gaussian_samples;
      in_corner += (task[0] < 3.5 && task[1] < 1.2);
    }
    teacher.update(task, corner_reward(task, env_rng));
  }
  // The corner is 4% of the space; Gaussians chosen by mean ALP must sample it far more.
  EXPECT_GT(static_cast<double>(in_corner) / gaussian_samples, 0.5);
  // The fitted record holds the Gaussians' ALP means; the best one lies in the corner.
  const auto& last = teacher.fits().back();
  int best = 0;
  for (int c = 0; c < last.gmm.size(); ++c) {
    if (last.mean_alp(c) > last.mean_alp(best)) best = c;
  }
  EXPECT_LT(last.gmm.component(best).mean[0], 3.7);
  EXPECT_LT(last.gmm.component(best).mean[1], 1.5);
}

TEST(AlpGmmTest, SameSeedSameTasks) {
  AlpGmmTeacher a(parkour_like_space(), AlpGmmOptions{}, 11);
  AlpGmmTeacher b(parkour_like_space(), AlpGmmOptions{}, 11);
  Rng rng_a(4), rng_b(4);
  for (int episode = 0; episode < 800; ++episode) {
    const Task ta = a.sample();
    const Task tb = b.sample();
    ASSERT_EQ(ta, tb) << episode;
    a.update(ta, corner_reward(ta, rng_a));
    b.update(tb, corner_reward(tb, rng_b));
  }
}

TEST(AlpGmmTest, RejectsBadUpdatesAndOptions) {
  AlpGmmTeacher teacher(parkour_like_space(), AlpGmmOptions{}, 1);
  Task outside(2);
  outside << 9.0, 1.0;
  EXPECT_THROW(teacher.update(outside, 0.5), InvalidArgument);
  Task inside(2);
  inside << 3.0, 1.0;
  EXPECT_THROW(teacher.update(inside, std::nan("")), InvalidArgument);
  AlpGmmOptions bad;
  bad.random_ratio = 1.5;
  EXPECT_THROW(AlpGmmTeacher(parkour_like_space(), bad, 1), InvalidArgument);
}

TEST(RandomTeacherTest, UniformOverTheSpace) {
  const TaskSpace space = parkour_like_space();
  RandomTeacher teacher(space, 3);
  double sum0 = 0, sum1 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Task t = teacher.sample();
    ASSERT_TRUE(space.contains(t));
    sum0 += t[0];
    sum1 += t[1];
  }
  EXPECT_NEAR(sum0 / n, 5.0, 0.03);
  EXPECT_NEAR(sum1 / n, 3.0, 0.04);
}

// Uniform, not only centred: each tenth of each dimension gets a tenth of the tasks.
TEST(RandomTeacherTest, EveryTenthOfEachDimensionGetsATenth) {
  const TaskSpace space = parkour_like_space();
  RandomTeacher teacher(space, 8);
  const int n = 40000;
  std::vector<std::vector<int>> bins(space.size(), std::vector<int>(10, 0));
  for (int i = 0; i < n; ++i) {
    const Task t = teacher.sample();
    for (int d = 0; d < space.size(); ++d) {
      const double u = (t[d] - space.lows()[d]) / (space.highs()[d] - space.lows()[d]);
      ++bins[d][std::min(9, static_cast<int>(u * 10))];
    }
  }
  for (int d = 0; d < space.size(); ++d)
    for (int b = 0; b < 10; ++b)
      EXPECT_NEAR(bins[d][b] / static_cast<double>(n), 0.1, 0.006) << d << " " << b;
}

}  // namespace
}  // namespace metaacl
