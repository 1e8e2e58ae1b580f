#include "metaacl/students/drl_student.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "metaacl/envs/box2d/box2d_env.hpp"
#include "metaacl/testing/scratch_path.hpp"

namespace metaacl {
namespace {

using box2d::Box2dEnv;

DrlStudent small_student(std::uint64_t seed) {
  const box2d::Box2dEnvSpec spec{box2d::WorldKind::kBipedalWalker, box2d::BodyChoice::kShortWalker, 1.0};
  DrlStudentConfig config;
  config.sac.hidden_sizes = {16};
  config.sac.batch_size = 32;
  config.sac.start_steps = 100;
  config.sac.replay_capacity = 20000;
  config.test_tasks = {Task{{0.0, 6.0}}, Task{{3.0, 0.0}}};
  config.pretest_tasks = {Task{{0.5, 3.0}}, Task{{1.0, 1.0}}, Task{{2.0, 2.0}}};
  return DrlStudent(std::make_unique<Box2dEnv>(spec), std::make_unique<Box2dEnv>(spec), config, seed);
}

TEST(DrlStudent, TrainsCountsStepsAndUpdatesAtTheEndOfEachEpisode) {
  DrlStudent student = small_student(3);
  long long steps = 0, updates = 0;
  for (int episode = 0; episode < 4; ++episode) {
    const double ret = student.train_episode(Task{{0.5, 3.0}});
    EXPECT_TRUE(std::isfinite(ret));
    const long long length = student.steps() - steps;
    EXPECT_GT(length, 0);
    EXPECT_EQ(student.gradient_steps() - updates, (length + 9) / 10);  // ceil(len / 10)
    EXPECT_EQ(student.replay().size(), student.steps());
    steps = student.steps();
    updates = student.gradient_steps();
  }
}

TEST(DrlStudent, TestsDeterministicallyAndSavesAndLoads) {
  DrlStudent student = small_student(5);
  for (int i = 0; i < 3; ++i) student.train_episode(Task{{1.0, 2.0}});
  const double score = student.score();
  EXPECT_GE(score, 0.0);
  EXPECT_LE(score, 100.0);
  const KcVector kc = student.kc();
  ASSERT_EQ(kc.size(), 3);
  EXPECT_TRUE((kc.array() >= 0).all() && (kc.array() <= 1).all());
  EXPECT_EQ(student.kc(), kc);  // the same policy and terrain seeds: the same KC

  const auto dir = testing::scratch_path("drl_student");
  student.save(dir);
  DrlStudent restored = small_student(5);
  restored.load(dir);
  EXPECT_EQ(restored.steps(), student.steps());
  EXPECT_EQ(restored.kc(), kc);
  // Training continues identically from the saved state.
  EXPECT_EQ(restored.train_episode(Task{{2.0, 1.0}}), student.train_episode(Task{{2.0, 1.0}}));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace metaacl
