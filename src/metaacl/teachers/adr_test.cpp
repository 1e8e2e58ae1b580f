// ADR (docs/reference.md §4): each bound of each dimension has its queue of the rewards of tasks
// sampled exactly on it; a full queue whose mean reaches the threshold moves the bound out by
// Δ (the low bound down, the high bound up) and is emptied; with probability ρ_b one dimension of
// a sample is put on one of its bounds.
#include "metaacl/teachers/adr.hpp"

#include <gtest/gtest.h>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

TaskSpace unit_square() { return TaskSpace({{"x", 0.0, 1.0}, {"y", 0.0, 1.0}}); }

Task at(double x, double y) {
  Task task(2);
  task << x, y;
  return task;
}

AdrOptions centred(double boundary_probability) {
  AdrOptions options;
  options.initial_task = at(0.5, 0.5);
  options.step_sizes = {0.05, 0.1};
  options.reward_threshold = 0.8;
  options.queue_length = 10;
  options.boundary_probability = boundary_probability;
  return options;
}

TEST(AdrTest, ExpandsABoundOnlyAfterSuccessesThere) {
  AdrOptions options;
  const Task start = at(0.0, 0.0);
  options.initial_task = start;
  options.step_sizes = {0.05, 0.1};
  options.reward_threshold = 1.0;
  options.queue_length = 10;
  AdrTeacher adr(unit_square(), options, 1);
  // Failures never move the box.
  for (int i = 0; i < 100; ++i) {
    const Task t = adr.sample();
    EXPECT_EQ(t, start);
    adr.update(t, 0.5);
  }
  EXPECT_EQ(adr.highs(), start);
  // Ten successes on the degenerate box: both bounds of both dims would move, the lows are capped.
  for (int i = 0; i < 10; ++i) adr.update(adr.sample(), 1.0);
  EXPECT_DOUBLE_EQ(adr.highs()[0], 0.05);
  EXPECT_DOUBLE_EQ(adr.highs()[1], 0.1);
  EXPECT_EQ(adr.lows(), start);
  // Interior tasks (not on a bound) never count.
  for (int i = 0; i < 50; ++i) adr.update(at(0.02, 0.05), 1.0);
  EXPECT_DOUBLE_EQ(adr.highs()[0], 0.05);
  for (int i = 0; i < 200; ++i) EXPECT_TRUE(unit_square().contains(adr.sample()));
}

TEST(AdrTest, RejectsAStartOutsideTheSpace) {
  AdrOptions options;
  options.initial_task = at(1.5, 0.0);
  options.step_sizes = {0.1, 0.1};
  EXPECT_THROW(AdrTeacher(unit_square(), options, 1), InvalidArgument);
}

TEST(AdrTest, SuccessesMoveTheLowBoundDownAndTheHighBoundUp) {
  AdrTeacher adr(unit_square(), centred(0.5), 1);
  // On the degenerate box a task is on both bounds of both dimensions.
  for (int i = 0; i < 10; ++i) adr.update(at(0.5, 0.5), 0.9);
  EXPECT_DOUBLE_EQ(adr.lows()[0], 0.45);
  EXPECT_DOUBLE_EQ(adr.highs()[0], 0.55);
  EXPECT_DOUBLE_EQ(adr.lows()[1], 0.4);
  EXPECT_DOUBLE_EQ(adr.highs()[1], 0.6);
}

TEST(AdrTest, AMovedBoundStartsAnEmptyQueue) {
  AdrTeacher adr(unit_square(), centred(0.5), 1);
  for (int i = 0; i < 10; ++i) adr.update(at(0.5, 0.5), 0.9);
  // Nine successes on the new low bound of x are not a full queue: the bound stays.
  for (int i = 0; i < 9; ++i) adr.update(at(0.45, 0.45), 0.9);
  EXPECT_DOUBLE_EQ(adr.lows()[0], 0.45);
  adr.update(at(0.45, 0.45), 0.9);  // the tenth
  EXPECT_DOUBLE_EQ(adr.lows()[0], 0.4);
  EXPECT_DOUBLE_EQ(adr.highs()[0], 0.55);  // the high bound heard none of these
  // A failing queue does not move it.
  for (int i = 0; i < 10; ++i) adr.update(at(0.4, 0.45), 0.1);
  EXPECT_DOUBLE_EQ(adr.lows()[0], 0.4);
}

TEST(AdrTest, SamplesABoundWithProbabilityRhoB) {
  for (const double rho : {0.0, 0.2, 0.7}) {
    AdrTeacher adr(unit_square(), centred(rho), 3);
    for (int i = 0; i < 10; ++i) adr.update(at(0.5, 0.5), 0.9);  // box [0.45, 0.55] × [0.4, 0.6]
    const int n = 20000;
    int on_bound = 0;
    for (int i = 0; i < n; ++i) {
      const Task t = adr.sample();
      ASSERT_TRUE(t[0] >= 0.45 && t[0] <= 0.55 && t[1] >= 0.4 && t[1] <= 0.6);
      const bool on_x = t[0] == 0.45 || t[0] == 0.55, on_y = t[1] == 0.4 || t[1] == 0.6;
      on_bound += on_x || on_y;
    }
    EXPECT_NEAR(on_bound / static_cast<double>(n), rho, 0.015) << "rho_b = " << rho;
  }
}

}  // namespace
}  // namespace metaacl
