#include "metaacl/teachers/covar_gmm.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {
namespace {

TaskSpace unit_square() { return TaskSpace({{"x", 0.0, 1.0}, {"y", 0.0, 1.0}}); }

// Within each window of N episodes, the reward rises with time where x < 0.5 and falls with
// time elsewhere: progress on the left, forgetting on the right.
double progress_left(const Task& task, long long episode, int n) {
  const double time = CovarGmmTeacher::time_of(episode, n);
  return task[0] < 0.5 ? time : 1.0 - time;
}

// Rule: the time of an episode is its place in the current window of N, (i mod N) · (1/N).
TEST(CovarGmmTest, TimeIsThePlaceInTheWindow) {
  EXPECT_EQ(CovarGmmTeacher::time_of(0, 250), 0.0);
  EXPECT_EQ(CovarGmmTeacher::time_of(1, 250), 1.0 / 250);
  EXPECT_EQ(CovarGmmTeacher::time_of(249, 250), 249 * (1.0 / 250));
  EXPECT_EQ(CovarGmmTeacher::time_of(250, 250), 0.0);
  EXPECT_EQ(CovarGmmTeacher::time_of(263, 250), 13 * (1.0 / 250));
}

// Rule: a Gaussian's LP is its covariance of time (second last) and reward (last):
// max(0, c), or |c| with CovarLp::kAbsolute.
TEST(CovarGmmTest, LearningProgressIsTheTimeRewardCovariance) {
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Identity(4, 4);
  covariance(2, 3) = covariance(3, 2) = -0.3;
  covariance(1, 3) = covariance(3, 1) = 0.9;  // task-reward: not progress
  EXPECT_EQ(CovarGmmTeacher::learning_progress(covariance, CovarLp::kPositive), 0.0);
  EXPECT_EQ(CovarGmmTeacher::learning_progress(covariance, CovarLp::kAbsolute), 0.3);
  covariance(2, 3) = covariance(3, 2) = 0.2;
  EXPECT_EQ(CovarGmmTeacher::learning_progress(covariance, CovarLp::kPositive), 0.2);
}

// Rules: uniform tasks for the first N episodes; a fit at N, 2N, ...; each fit is the GMM
// selection on the points [task, time, reward] of the last N episodes, with the teacher's fit
// seed (the same model, bit for bit, when refitted here on points laid out so).
TEST(CovarGmmTest, FitsEveryNEpisodesOnTaskTimeAndReward) {
  CovarGmmOptions options;
  options.fit_rate = 100;
  const std::uint64_t seed = 3;
  CovarGmmTeacher teacher(unit_square(), options, seed);
  std::vector<Task> tasks;
  std::vector<double> rewards;
  for (long long episode = 0; episode < 300; ++episode) {
    const Task task = teacher.sample();
    if (episode < 100) {
      EXPECT_EQ(teacher.TEST_gaussians().back(), -1) << episode;
      EXPECT_EQ(teacher.last_origin(), TaskOrigin::kRandom);
    }
    tasks.push_back(task);
    rewards.push_back(progress_left(task, episode, 100));
    teacher.update(task, rewards.back());
    EXPECT_EQ(teacher.fits().size(), static_cast<std::size_t>((episode + 1) / 100)) << episode;
  }
  for (int f = 0; f < 3; ++f) {
    const CovarGmmFit& fit = teacher.fits()[f];
    EXPECT_EQ(fit.episode, 100 * (f + 1));
    ASSERT_EQ(fit.gmm.dimension(), 4);
    gmm::PointBlock points(4, 100);
    for (int i = 0; i < 100; ++i) {
      const int e = 100 * f + i;
      points.col(i) << tasks[e][0], tasks[e][1], i * (1.0 / 100), rewards[e];
    }
    const auto expected =
        gmm::select_gaussian_mixture(points, options.selection, Rng(seed).split("gmm-fit").seed());
    ASSERT_EQ(expected.model.size(), fit.gmm.size());
    for (int c = 0; c < fit.gmm.size(); ++c) {
      EXPECT_EQ(fit.gmm.component(c).mean, expected.model.component(c).mean) << f << " " << c;
      EXPECT_EQ(fit.gmm.component(c).covariance, expected.model.component(c).covariance);
      EXPECT_EQ(fit.lps[c], std::max(0.0, fit.gmm.component(c).covariance(2, 3)));
    }
  }
}

// Rules: a Gaussian is chosen in proportion to its LP, the task its marginal, clipped; uniform
// with probability random_ratio. With max(0, c) the forgetting half is never aimed at; with
// |c| it is.
TEST(CovarGmmTest, SamplesGaussiansByTheirTimeRewardCovariance) {
  for (CovarLp lp : {CovarLp::kPositive, CovarLp::kAbsolute}) {
    CovarGmmOptions options;
    options.lp = lp;
    CovarGmmTeacher teacher(unit_square(), options, 7);
    for (long long episode = 0; episode < 500; ++episode) {
      const Task task = teacher.sample();
      teacher.update(task, progress_left(task, episode, 250));
    }
    const CovarGmmFit& fit = teacher.fits().back();
    double total = 0.0;
    for (double v : fit.lps) total += v;
    ASSERT_GT(total, 0.0);
    const int n = 40000;
    std::vector<int> chosen(fit.gmm.size(), 0);
    int uniform = 0, left = 0;
    for (int i = 0; i < n; ++i) {
      const Task task = teacher.sample();
      ASSERT_TRUE(unit_square().contains(task));
      const int g = teacher.TEST_gaussians().back();
      if (g < 0) {
        ++uniform;
        EXPECT_EQ(teacher.last_origin(), TaskOrigin::kRandom);
        continue;
      }
      EXPECT_EQ(teacher.last_origin(), TaskOrigin::kAlpGmm);
      ++chosen[g];
      left += task[0] < 0.5;
    }
    EXPECT_NEAR(uniform / double(n), 0.2, 0.01);
    for (int c = 0; c < fit.gmm.size(); ++c)
      EXPECT_NEAR(chosen[c] / double(n - uniform), fit.lps[c] / total, 0.01) << c;
    const double left_share = left / double(n - uniform);
    if (lp == CovarLp::kPositive) {
      EXPECT_GT(left_share, 0.9);
    } else {
      EXPECT_GT(left_share, 0.3);
      EXPECT_LT(left_share, 0.7);
    }
  }
}

TEST(CovarGmmTest, SameSeedSameTasks) {
  auto run = [](std::uint64_t seed) {
    CovarGmmOptions options;
    options.fit_rate = 60;
    CovarGmmTeacher teacher(unit_square(), options, seed);
    std::vector<Task> tasks;
    for (long long episode = 0; episode < 400; ++episode) {
      tasks.push_back(teacher.sample());
      teacher.update(tasks.back(), progress_left(tasks.back(), episode, 60));
    }
    return tasks;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_NE(run(4), run(5));
}

TEST(CovarGmmTest, BuiltByTheRegistryWithItsOptions) {
  const TaskSpace space = unit_square();
  TeacherOptions options("covar-gmm");
  options.set("covar_fit_rate", 80, "test");
  options.set("covar_lp", "absolute", "test");
  options.set("covar_k_max", 4, "test");
  auto teacher = make_teacher(options, {.space = space, .seed = 2});
  ASSERT_EQ(teacher->name(), "covar-gmm");
  const auto& covar = dynamic_cast<const CovarGmmTeacher&>(*teacher);
  EXPECT_EQ(covar.options().fit_rate, 80);
  EXPECT_EQ(covar.options().lp, CovarLp::kAbsolute);
  EXPECT_EQ(covar.options().selection.k_max, 4);
  EXPECT_EQ(covar.options().random_ratio, 0.2);
  EXPECT_THROW(options.set("covar_fit_rate", 1, "test"), InvalidArgument);
  EXPECT_THROW(options.set("covar_lp", "negative", "test"), InvalidArgument);
  EXPECT_THROW(options.set("random_ratio", 0.5, "test"), InvalidArgument);  // ALP-GMM's
}

}  // namespace
}  // namespace metaacl
