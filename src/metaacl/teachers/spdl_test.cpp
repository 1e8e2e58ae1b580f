#include "metaacl/teachers/spdl.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/teacher_type.hpp"

namespace metaacl {
namespace {

TaskSpace parkour_like_space() { return TaskSpace({{"gate_y", 2.5, 7.5}, {"spacing", 0.0, 6.0}}); }

// Runs `episodes` episodes, the return of a task given by `ret`.
template <class Return>
void run(SpdlTeacher& teacher, int episodes, Return ret) {
  for (int e = 0; e < episodes; ++e) {
    const Task t = teacher.sample();
    teacher.update(t, ret(t));
  }
}

// Rule: the initial p_ν is the centre with a quarter of each width as std (spdl_init: centre),
// or a mean inside the space with a tenth of each width (random), the same for the same seed.
TEST(SpdlTest, InitialDistributionFollowsSpdlInit) {
  const SpdlTeacher centre(parkour_like_space(), SpdlOptions{}, 1);
  EXPECT_EQ(centre.distribution().mean, Eigen::Vector2d(5.0, 3.0));
  EXPECT_EQ(centre.distribution().covariance(),
            Eigen::Vector2d(1.25 * 1.25, 1.5 * 1.5).asDiagonal().toDenseMatrix());
  const SpdlOptions random{.init = SpdlInit::kRandom};
  const SpdlTeacher a(parkour_like_space(), random, 1), b(parkour_like_space(), random, 1);
  const SpdlTeacher c(parkour_like_space(), random, 2);
  EXPECT_TRUE(parkour_like_space().contains(a.distribution().mean));
  EXPECT_EQ(a.distribution().mean, b.distribution().mean);
  EXPECT_NE(a.distribution().mean, c.distribution().mean);
  EXPECT_DOUBLE_EQ(a.distribution().chol(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(a.distribution().chol(1, 1), 0.6);
}

// Rule: no update before N episodes; the N-th episode's update reads those N and the batch
// starts again.
TEST(SpdlTest, UpdatesEveryNEpisodes) {
  SpdlTeacher teacher(parkour_like_space(), SpdlOptions{.episodes_per_update = 20}, 3);
  const SpdlGaussian initial = teacher.distribution();
  run(teacher, 19, [](const Task& t) { return t[0] > 5.0 ? 1.0 : 0.0; });
  EXPECT_TRUE(teacher.updates().empty());
  EXPECT_EQ(teacher.distribution().mean, initial.mean);
  run(teacher, 1, [](const Task& t) { return t[0] > 5.0 ? 1.0 : 0.0; });
  ASSERT_EQ(teacher.updates().size(), 1u);
  EXPECT_EQ(teacher.updates()[0].episode, 20);
  run(teacher, 39, [](const Task& t) { return t[0] > 5.0 ? 1.0 : 0.0; });
  EXPECT_EQ(teacher.updates().size(), 2u);
  EXPECT_EQ(teacher.updates()[1].episode, 40);
}

// Rule: below δ the update maximises the importance-weighted return: with returns 1 only where
// gate_y > 5 the mean moves up in gate_y (the first steps; later ones, the mean above 5, move it
// by the noise of the batch), each step on the bound KL(old ‖ new) = ε.
TEST(SpdlTest, BelowDeltaTheDistributionMovesTowardHighReturns) {
  SpdlTeacher teacher(parkour_like_space(), SpdlOptions{.episodes_per_update = 50}, 5);
  const double start = teacher.distribution().mean[0];
  run(teacher, 250, [](const Task& t) { return t[0] > 5.0 ? 0.7 : 0.0; });  // never reaches 0.8
  ASSERT_EQ(teacher.updates().size(), 5u);
  for (const SpdlUpdate& u : teacher.updates()) {
    EXPECT_EQ(u.phase, SpdlPhase::kPerformance);
    EXPECT_TRUE(u.accepted);
    EXPECT_LE(u.kl_old, 0.1 + 1e-8);
    EXPECT_GT(u.kl_old, 0.1 - 1e-6);  // the bound is what stops it
  }
  EXPECT_GT(teacher.updates()[0].distribution.mean[0], start + 0.2);
  EXPECT_GT(teacher.updates()[1].distribution.mean[0], teacher.updates()[0].distribution.mean[0]);
  EXPECT_GT(teacher.distribution().mean[0], 5.5);
  EXPECT_FALSE(teacher.perf_lb_reached());
}

// Rule: once a batch's mean return reaches δ, updates minimise KL to the target, keep Ĵ >= δ
// and stay in that phase; with a Gaussian target p_ν approaches it (the closed-form KL falls).
TEST(SpdlTest, AboveDeltaTheDistributionMovesTowardTheTarget) {
  const SpdlOptions options{.target = SpdlTarget::kGaussian, .init = SpdlInit::kRandom};
  SpdlTeacher teacher(parkour_like_space(), options, 7);
  const SpdlGaussian target{.mean = Eigen::Vector2d(5.0, 3.0),
                            .chol = Eigen::Vector2d(1.25, 1.5).asDiagonal()};
  double last_kl = spdl_kl(teacher.distribution(), target);
  run(teacher, 300, [](const Task&) { return 0.9; });
  ASSERT_EQ(teacher.updates().size(), 6u);
  EXPECT_TRUE(teacher.perf_lb_reached());
  for (const SpdlUpdate& u : teacher.updates()) {
    EXPECT_EQ(u.phase, SpdlPhase::kTargetKl);
    ASSERT_TRUE(u.accepted);
    EXPECT_GE(u.performance, 0.8 - 1e-8);
    EXPECT_LE(u.kl_old, 0.1 + 1e-8);
    const double kl = spdl_kl(u.distribution, target);
    EXPECT_LT(kl, last_kl);
    last_kl = kl;
  }
  // Returns fall to 0: the phase stays, and an update that cannot bring Ĵ back within 95 % of
  // δ is refused (the distribution kept).
  const SpdlGaussian before = teacher.distribution();
  run(teacher, 50, [](const Task&) { return 0.0; });
  EXPECT_EQ(teacher.updates().back().phase, SpdlPhase::kTargetKl);
  EXPECT_FALSE(teacher.updates().back().accepted);
  EXPECT_EQ(teacher.distribution().mean, before.mean);
}

// Rule: with the uniform target, an update above δ widens p_ν (the estimate of KL to the
// uniform target rewards spread), within the KL bound.
TEST(SpdlTest, UniformTargetWidensTheDistribution) {
  SpdlTeacher teacher(parkour_like_space(), SpdlOptions{.init = SpdlInit::kRandom}, 11);
  const double det0 = teacher.distribution().covariance().determinant();
  run(teacher, 50, [](const Task&) { return 1.0; });
  ASSERT_EQ(teacher.updates().size(), 1u);
  ASSERT_TRUE(teacher.updates()[0].accepted);
  EXPECT_GT(teacher.distribution().covariance().determinant(), det0);
}

// Rule: the std lower bound holds on log L_ii (as a share of each width) while the KL to the
// target is above the threshold; without it the same run goes below.
TEST(SpdlTest, StdLowerBoundHolds) {
  auto narrow = [](const Task& t) { return std::abs(t[0] - 4.0) < 0.3 ? 0.5 : 0.0; };
  SpdlTeacher free(parkour_like_space(), SpdlOptions{.max_kl = 0.5}, 13);
  SpdlTeacher bounded(parkour_like_space(),
                      SpdlOptions{.max_kl = 0.5, .std_lower_bound = 0.15, .kl_threshold = 0.0}, 13);
  run(free, 500, narrow);
  run(bounded, 500, narrow);
  EXPECT_LT(free.distribution().chol(0, 0), 0.15 * 5.0);
  for (const SpdlUpdate& u : bounded.updates()) {
    EXPECT_TRUE(u.std_bounded);
    EXPECT_GE(u.distribution.chol(0, 0), 0.15 * 5.0 * (1 - 1e-12));
    EXPECT_GE(u.distribution.chol(1, 1), 0.15 * 6.0 * (1 - 1e-12));
  }
}

// Rule: tasks lie in the space: draws outside it are redrawn (up to 100 times), then a uniform
// task when the mean is inside, else the last draw clipped.
TEST(SpdlTest, TasksAreRedrawnThenUniformOrClipped) {
  const TaskSpace space = parkour_like_space();
  SpdlTeacher teacher(space, SpdlOptions{}, 17);
  for (int i = 0; i < 200; ++i) EXPECT_TRUE(space.contains(teacher.sample()));
  // Mean inside, std a thousand widths: all 100 draws fall outside; the task is uniform, so
  // never on the boundary.
  teacher.TEST_set_distribution(
      {.mean = Eigen::Vector2d(5.0, 3.0), .chol = Eigen::Vector2d(5e3, 6e3).asDiagonal()});
  for (int i = 0; i < 50; ++i) {
    const Task t = teacher.sample();
    EXPECT_TRUE(space.contains(t));
    EXPECT_TRUE(t[0] > 2.5 && t[0] < 7.5 && t[1] > 0.0 && t[1] < 6.0);
  }
  // Mean far above the box: the last draw clipped, on the upper bounds.
  teacher.TEST_set_distribution(
      {.mean = Eigen::Vector2d(100.0, 100.0), .chol = Eigen::Vector2d(0.1, 0.1).asDiagonal()});
  EXPECT_EQ(teacher.sample(), Eigen::Vector2d(7.5, 6.0));
}

// Rule: the teacher is a deterministic function of its seed and the returns (what checkpoint
// replay needs): same seed and returns, same tasks and distributions bit for bit; another
// seed, other tasks.
TEST(SpdlTest, SameSeedSameTasks) {
  auto ret = [](const Task& t) { return t[0] > 5.0 ? 1.0 : 0.2; };
  SpdlTeacher a(parkour_like_space(), SpdlOptions{.episodes_per_update = 25}, 21);
  SpdlTeacher b(parkour_like_space(), SpdlOptions{.episodes_per_update = 25}, 21);
  SpdlTeacher c(parkour_like_space(), SpdlOptions{.episodes_per_update = 25}, 22);
  bool differs = false;
  for (int e = 0; e < 200; ++e) {
    const Task ta = a.sample(), tb = b.sample(), tc = c.sample();
    ASSERT_EQ(ta, tb) << e;
    differs = differs || ta != tc;
    a.update(ta, ret(ta));
    b.update(tb, ret(tb));
    c.update(tc, ret(tc));
  }
  EXPECT_TRUE(differs);
  EXPECT_TRUE(a.perf_lb_reached());  // both phases ran
  EXPECT_EQ(a.distribution().weights(), b.distribution().weights());
}

// Rule: the registry builds it by name with the reference's defaults, and refuses options out
// of their bounds by name.
TEST(SpdlTest, RegistryBuildsItWithItsDefaults) {
  const TaskSpace space = parkour_like_space();
  TeacherOptions options("spdl");
  auto teacher = make_teacher(options, TeacherSetup{.space = space, .seed = 1});
  EXPECT_EQ(teacher->name(), "spdl");
  const auto resolved = find_teacher_type("spdl").resolved(options);
  EXPECT_EQ(resolved.at("spdl_episodes_per_update"), 50);
  EXPECT_EQ(resolved.at("spdl_max_kl"), 0.1);
  EXPECT_EQ(resolved.at("spdl_target"), "uniform");
  EXPECT_THROW(SpdlTeacher(space, SpdlOptions{.max_kl = 0.0}, 1), InvalidArgument);
}

}  // namespace
}  // namespace metaacl
