#include "metaacl/students/drl_student.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "metaacl/core/rng.hpp"
#include "metaacl/envs/box2d/box2d_env.hpp"
#include "metaacl/testing/scratch_path.hpp"

namespace metaacl {
namespace {

using box2d::Box2dEnv;

DrlStudent small_student(std::uint64_t seed) {
  const box2d::Box2dEnvSpec spec{box2d::WorldKind::kBipedalWalker, box2d::BodyChoice::kShortWalker,
                                 1.0};
  DrlStudentConfig config;
  config.sac.hidden_sizes = {16};
  config.sac.batch_size = 32;
  config.sac.start_steps = 100;
  config.sac.replay_capacity = 20000;
  config.test_tasks = {Task{{0.0, 6.0}}, Task{{3.0, 0.0}}};
  config.pretest_tasks = {Task{{0.5, 3.0}}, Task{{1.0, 1.0}}, Task{{2.0, 2.0}}};
  return DrlStudent(std::make_unique<Box2dEnv>(spec), std::make_unique<Box2dEnv>(spec), config,
                    seed);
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

// A point that drifts with the action: cut by a 30-step limit, or over (terminal) when it leaves
// [-1, 1] — which it does not, as it moves by at most 0.01 a step.
class CutEnv : public Environment {
 public:
  std::vector<float> reset(const Task&, std::uint64_t) override {
    steps_ = 0;
    x_ = 0.0f;
    return {x_};
  }
  StepResult step(std::span<const float> action) override {
    x_ += 0.01f * std::clamp(action[0], -1.0f, 1.0f);
    StepResult result{{x_}, x_, false, false};
    if (std::abs(x_) > 1.0f) result.done = true;
    if (++steps_ == max_episode_steps() && !result.done) result.done = result.truncated = true;
    return result;
  }
  std::string name() const override { return "cut"; }
  int observation_size() const override { return 1; }
  int action_size() const override { return 1; }
  const std::vector<ObservationEntry>& observation_layout() const override { return layout_; }
  const TaskSpace& task_space() const override { return space_; }
  RewardRange reward_range() const override { return {-1.0, 1.0}; }
  BodyDescriptor body() const override { return {"point", 1.0}; }
  int max_episode_steps() const override { return 30; }
  int episode_steps() const override { return steps_; }

 private:
  std::vector<ObservationEntry> layout_ = {{"x", -1.0, 1.0}};
  TaskSpace space_ = TaskSpace({{"t", 0.0, 1.0}});
  int steps_ = 0;
  float x_ = 0.0f;
};

// A time-limit cut is not a terminal state: the last transition of an episode that ran into the
// limit is stored with d = 0, so the backup still bootstraps from V_targ(s') (reference §6).
TEST(DrlStudent, ATimeLimitCutIsStoredAsNotTerminal) {
  DrlStudentConfig config;
  config.sac.hidden_sizes = {8};
  config.sac.batch_size = 8;
  config.sac.start_steps = 10;
  config.test_tasks = {Task{{0.5}}};
  config.pretest_tasks = {Task{{0.5}}};
  DrlStudent student(std::make_unique<CutEnv>(), std::make_unique<CutEnv>(), config, 2);
  for (int episode = 0; episode < 3; ++episode) student.train_episode(Task{{0.5}});
  ASSERT_EQ(student.steps(), 90);
  Rng rng(4);
  TransitionBatch batch;
  student.replay().sample(4000, rng, batch);  // every one of the 90 rows, almost surely
  for (const float done : batch.dones) ASSERT_EQ(done, 0.0f);
}

// score(): the % of test tasks whose return is above 230 (the paper's mastery threshold).
TEST(DrlStudent, ScoreCountsTestReturnsAboveTheMasteryThreshold) {
  EXPECT_EQ(DrlStudentConfig{}.mastery_return, 230.0);
  DrlStudent student = small_student(6);
  const double first = student.test_episode(Task{{0.0, 6.0}});
  const double second = student.test_episode(Task{{3.0, 0.0}});
  ASSERT_NE(first, second);
  // Thresholds between and around the two returns of the test set.
  const auto score_with = [](double threshold) {
    const box2d::Box2dEnvSpec spec{box2d::WorldKind::kBipedalWalker,
                                   box2d::BodyChoice::kShortWalker, 1.0};
    DrlStudentConfig config;
    config.sac.hidden_sizes = {16};
    config.test_tasks = {Task{{0.0, 6.0}}, Task{{3.0, 0.0}}};
    config.pretest_tasks = {Task{{0.5, 3.0}}};
    config.mastery_return = threshold;
    DrlStudent s(std::make_unique<Box2dEnv>(spec), std::make_unique<Box2dEnv>(spec), config, 6);
    return s.score();
  };
  EXPECT_EQ(score_with(std::min(first, second) - 1.0), 100.0);
  EXPECT_EQ(score_with(std::max(first, second) + 1.0), 0.0);
  EXPECT_EQ(score_with((first + second) / 2), 50.0);
}

}  // namespace
}  // namespace metaacl
