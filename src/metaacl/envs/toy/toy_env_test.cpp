#include "metaacl/envs/toy/toy_env.hpp"

#include <gtest/gtest.h>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

Task at(double x, double y) {
  Task t(2);
  t << x, y;
  return t;
}

// The centre of parameter-space cell (a, b).
Task cell_centre(int a, int b) { return at((a + 0.5) / 20.0, (b + 0.5) / 20.0); }

void train_times(ToyEnv& env, const Task& task, int times) {
  for (int i = 0; i < times; ++i) env.train(task);
}

TEST(ToyEnvTest, RewardIsTheCountOverHundredAndCapsAtOne) {
  ToyEnv env(ToyVariant::kV1, 0);
  EXPECT_DOUBLE_EQ(env.train(cell_centre(0, 0)), 0.01);
  EXPECT_DOUBLE_EQ(env.train(cell_centre(0, 0)), 0.02);
  train_times(env, cell_centre(0, 0), 200);
  EXPECT_EQ(env.count(0), 100);
  EXPECT_DOUBLE_EQ(env.train(cell_centre(0, 0)), 1.0);
  EXPECT_DOUBLE_EQ(env.test(cell_centre(0, 0)), 1.0);
}

TEST(ToyEnvTest, LockedCellsGiveZeroAndDoNotLearn) {
  ToyEnv env(ToyVariant::kV1, 0);
  EXPECT_EQ(env.train(cell_centre(5, 5)), 0.0);
  EXPECT_EQ(env.count(5 * 20 + 5), 0);
  EXPECT_EQ(env.train(cell_centre(1, 0)), 0.0);  // a neighbour, but the start has 0 < 75
}

TEST(ToyEnvTest, UnlockAtSeventyFiveMasteredAboveSeventyFive) {
  ToyEnv env(ToyVariant::kV1, 0);
  train_times(env, cell_centre(0, 0), 74);
  EXPECT_FALSE(env.unlocked(1 * 20 + 0));
  EXPECT_EQ(env.score(), 0.0);
  env.train(cell_centre(0, 0));  // 75: unlocks the neighbours, not yet mastered
  EXPECT_TRUE(env.unlocked(1 * 20 + 0));
  EXPECT_TRUE(env.unlocked(0 * 20 + 1));
  EXPECT_TRUE(env.unlocked(1 * 20 + 1));  // v1: the diagonal (i-1, j-1) counts
  EXPECT_EQ(env.score(), 0.0);
  env.train(cell_centre(0, 0));  // 76 > 75: mastered
  EXPECT_DOUBLE_EQ(env.score(), 100.0 / 400.0);
  EXPECT_DOUBLE_EQ(env.train(cell_centre(1, 0)), 0.01);
}

TEST(ToyEnvTest, V1SpreadsOnlyTowardsHigherIndices) {
  ToyEnv env(ToyVariant::kV1, 0);
  train_times(env, cell_centre(0, 0), 75);
  train_times(env, cell_centre(1, 1), 75);
  EXPECT_TRUE(env.unlocked(2 * 20 + 2));
  EXPECT_TRUE(env.unlocked(2 * 20 + 1));
  EXPECT_TRUE(env.unlocked(1 * 20 + 2));
  // (1, 0) is unlocked by (0, 0) anyway; (0, 2) has (0, 1) and (-1 -> 0, 1) as previous cells.
  EXPECT_FALSE(env.unlocked(0 * 20 + 2));
  ToyEnv from_far(ToyVariant::kV1, 0);
  train_times(from_far, cell_centre(0, 0), 75);
  EXPECT_FALSE(from_far.unlocked(2 * 20 + 0));
}

TEST(ToyEnvTest, StudentTypesAreRotationsOfTheStartCorner) {
  const Task corners[4] = {at(0.01, 0.01), at(0.01, 0.99), at(0.99, 0.99), at(0.99, 0.01)};
  for (int type = 0; type < 4; ++type) {
    for (int corner = 0; corner < 4; ++corner) {
      ToyEnv env(ToyVariant::kV1, type);
      const double reward = env.train(corners[corner]);
      EXPECT_EQ(reward, corner == type ? 0.01 : 0.0) << "type " << type << " corner " << corner;
    }
  }
  // Exact bounds are moved just inside: (1, 1) is type 2's start.
  ToyEnv env(ToyVariant::kV1, 2);
  EXPECT_DOUBLE_EQ(env.train(at(1.0, 1.0)), 0.01);
}

TEST(ToyEnvTest, KcVectorIsInParameterSpaceOrder) {
  ToyEnv env(ToyVariant::kV1, 1);  // starts at the parameter corner (0, 1): cell (0, 19)
  train_times(env, at(0.01, 0.99), 80);
  const KcVector kc = env.kc();
  ASSERT_EQ(kc.size(), 400);
  EXPECT_EQ(kc[0 * 20 + 19], 80);
  EXPECT_EQ(kc.sum(), 80);
  // Type 1's v1 spreading goes "previous → next" in its rotated frame; in parameter space the
  // cells next to (0, 19) are (1, 19) and (0, 18).
  EXPECT_DOUBLE_EQ(env.train(cell_centre(1, 19)), 0.01);
  EXPECT_DOUBLE_EQ(env.train(cell_centre(0, 18)), 0.01);
}

TEST(ToyEnvTest, V2StartsAtItsCellAndSpreadsToFourNeighbours) {
  const int type = 7 * 20 + 3;  // start cell (type % 20, type / 20) = (3, 7)
  ToyEnv env(ToyVariant::kV2, type);
  EXPECT_EQ(env.start_cell(), 3 * 20 + 7);
  EXPECT_DOUBLE_EQ(env.train(cell_centre(3, 7)), 0.01);
  train_times(env, cell_centre(3, 7), 74);
  for (auto [a, b] : {std::pair{2, 7}, {4, 7}, {3, 6}, {3, 8}}) {
    EXPECT_TRUE(env.unlocked(a * 20 + b)) << a << "," << b;
  }
  for (auto [a, b] : {std::pair{2, 6}, {4, 8}, {5, 7}}) {
    EXPECT_FALSE(env.unlocked(a * 20 + b)) << a << "," << b;
  }
}

TEST(ToyEnvTest, RejectsBadTasksAndTypes) {
  ToyEnv env(ToyVariant::kV1, 0);
  EXPECT_THROW(env.train(at(1.2, 0.5)), InvalidArgument);
  EXPECT_THROW(env.train(at(std::nan(""), 0.5)), InvalidArgument);
  EXPECT_THROW(ToyEnv(ToyVariant::kV1, 4), InvalidArgument);
  EXPECT_THROW(ToyEnv(ToyVariant::kV2, 400), InvalidArgument);
  EXPECT_THROW(parse_toy_variant("v3"), InvalidArgument);
}

}  // namespace
}  // namespace metaacl
