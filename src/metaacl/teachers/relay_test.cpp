// Several neighbours (docs/beyond.md): the relay after a stall of IN-R and the end pool.
#include <gtest/gtest.h>

#include "metaacl/core/error.hpp"
#include "metaacl/teachers/again.hpp"

namespace metaacl {
namespace {

TaskSpace unit_square() { return TaskSpace({{"x", 0.0, 1.0}, {"y", 0.0, 1.0}}); }

Niche niche_at(double x, double y) {
  Eigen::VectorXd mean(3);
  mean << x, y, 0.5;
  return {mean, Eigen::MatrixXd::Identity(3, 3) * 1e-6, 0.5};
}

// `count` GMMs fitted every 250 episodes from `first`, one niche each at y = `y`, x = 0.1 ·
// (index + 1), threshold `threshold`.
CurriculumPriors line_of_steps(int count, long long first, double y, double threshold) {
  CurriculumPriors priors;
  for (int i = 0; i < count; ++i)
    priors.steps.push_back({first + 250LL * i, {niche_at(0.1 * (i + 1), y)}, threshold});
  return priors;
}

AgainOptions in_r(long long relay_after, int end_pool = 0) {
  AgainOptions options;
  options.use_alp_gmm = false;
  options.curriculum = {CurriculumMode::kReward, 250, 10, 1.0};
  options.relay_after = relay_after;
  options.end_pool = end_pool;
  return options;
}

// Trains `teacher` for `episodes` episodes with reward `reward`; returns the last task.
Task train(AgainTeacher& teacher, int episodes, double reward) {
  Task task;
  for (int i = 0; i < episodes; ++i) {
    task = teacher.sample();
    teacher.update(task, reward);
  }
  return task;
}

TEST(InScheduleRelayTest, StartsWhereToldAndCountsEpisodesBelowTheThreshold) {
  InSchedule curriculum(line_of_steps(4, 0, 0.5, 0.5), {CurriculumMode::kReward, 250, 10, 1.0}, 2);
  EXPECT_EQ(curriculum.index(), 2);
  EXPECT_EQ(curriculum.current_step().episode, 500);
  for (int i = 0; i < 15; ++i) curriculum.record(0.0, true);
  curriculum.record(1.0, false);  // not from a niche: not counted
  EXPECT_EQ(curriculum.episodes_below_threshold(), 15);
  for (int i = 0; i < 4; ++i) curriculum.record(1.0, true);
  EXPECT_EQ(curriculum.episodes_below_threshold(), 19);
  curriculum.record(1.0, true);  // five 0 and five 1: the mean reaches 0.5, a step
  EXPECT_EQ(curriculum.index(), 3);
  EXPECT_EQ(curriculum.episodes_below_threshold(), 0);
  for (int i = 0; i < 9; ++i) curriculum.record(1.0, true);
  EXPECT_EQ(curriculum.episodes_below_threshold(), 9);
  curriculum.record(1.0, true);  // the last GMM: the threshold is reached, no step
  EXPECT_EQ(curriculum.episodes_below_threshold(), 0);
  EXPECT_THROW(InSchedule(line_of_steps(4, 0, 0.5, 0.5), {}, 4), InvalidArgument);
  EXPECT_THROW(InSchedule(line_of_steps(4, 0, 0.5, 0.5), {}, -1), InvalidArgument);
}

TEST(InScheduleRelayTest, TheMatchingPointIsTheFirstGmmFittedAtOrAfterTheEpisode) {
  const CurriculumPriors priors = line_of_steps(4, 100, 0.5, 0.5);  // 100, 350, 600, 850
  EXPECT_EQ(first_step_from(priors, 0), 0);
  EXPECT_EQ(first_step_from(priors, 350), 1);
  EXPECT_EQ(first_step_from(priors, 351), 2);
  EXPECT_EQ(first_step_from(priors, 5000), 3);  // none later: the last
}

TEST(RelayTest, AStalledStudentContinuesOnTheNextCandidateAtTheMatchingPoint) {
  int asked = 0;
  RelayProvider next = [&asked]() -> std::optional<CurriculumPriors> {
    ++asked;
    if (asked > 1) return std::nullopt;
    return line_of_steps(6, 0, 0.9, 0.5);  // fitted at 0, 250, ..., 1250, niches at y = 0.9
  };
  AgainTeacher teacher(unit_square(), in_r(40), line_of_steps(5, 0, 0.1, 0.5), 3, next);
  train(teacher, 10, 1.0);  // step 0 -> 1 (fitted at 250)
  ASSERT_EQ(teacher.curriculum()->index(), 1);
  train(teacher, 39, 0.0);
  EXPECT_EQ(asked, 0);  // 39 episodes below μ_r: not yet
  const Task stalled = train(teacher, 1, 0.0);
  EXPECT_NEAR(stalled[1], 0.1, 0.01);  // the 40th was still on the first curriculum
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(teacher.TEST_relays(), 1);
  EXPECT_EQ(teacher.curriculum()->index(), 1);  // the next one's GMM fitted at 250
  EXPECT_NEAR(train(teacher, 1, 0.0)[1], 0.9, 0.01);
  train(teacher, 200, 0.0);  // stalls again: nothing left, it stays
  EXPECT_EQ(asked, 2);
  EXPECT_EQ(teacher.TEST_relays(), 1);
  EXPECT_NEAR(teacher.sample()[1], 0.9, 0.01);
}

TEST(RelayTest, WithoutRelayAfterTheStudentStaysOnItsCurriculum) {
  int asked = 0;
  RelayProvider next = [&asked]() -> std::optional<CurriculumPriors> {
    ++asked;
    return line_of_steps(3, 0, 0.9, 0.5);
  };
  AgainTeacher teacher(unit_square(), in_r(0), line_of_steps(5, 0, 0.1, 0.5), 3, next);
  train(teacher, 5000, 0.0);
  EXPECT_EQ(asked, 0);
  EXPECT_EQ(teacher.curriculum()->index(), 0);
}

TEST(RelayTest, TheEndPoolJoinsTheLastGmmOnce) {
  std::vector<int> counts;
  PoolProvider pool = [&counts](int count) {
    counts.push_back(count);
    return std::vector<Niche>{niche_at(0.5, 0.9), niche_at(0.6, 0.9)};
  };
  AgainTeacher teacher(unit_square(), in_r(0, 7), line_of_steps(3, 0, 0.1, 0.5), 3, nullptr, pool);
  train(teacher, 10, 1.0);
  EXPECT_TRUE(counts.empty());  // GMM 1 of 3
  train(teacher, 10, 1.0);
  ASSERT_TRUE(teacher.curriculum()->at_last());
  EXPECT_EQ(counts, (std::vector<int>{7}));
  EXPECT_EQ(teacher.curriculum()->current().size(), 3u);
  int pooled = 0;
  for (int i = 0; i < 300; ++i) pooled += train(teacher, 1, 1.0)[1] > 0.5;
  EXPECT_GT(pooled, 150);  // two of the three niches, same LP
  EXPECT_LT(pooled, 250);
  EXPECT_EQ(counts.size(), 1u);
}

TEST(RelayTest, ARelayNeedsTheRewardCurriculum) {
  AgainOptions options = in_r(100);
  options.curriculum.mode = CurriculumMode::kTime;
  EXPECT_THROW(AgainTeacher(unit_square(), options, line_of_steps(3, 0, 0.1, 0.5), 1),
               InvalidArgument);
  EXPECT_THROW(AgainTeacher(unit_square(), in_r(-1), line_of_steps(3, 0, 0.1, 0.5), 1),
               InvalidArgument);
  EXPECT_THROW(AgainTeacher(unit_square(), in_r(0, -1), line_of_steps(3, 0, 0.1, 0.5), 1),
               InvalidArgument);
}

}  // namespace
}  // namespace metaacl
