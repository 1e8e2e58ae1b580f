#include "metaacl/students/drl_test_sets.hpp"

#include <gtest/gtest.h>

#include "metaacl/envs/box2d/box2d_env.hpp"

namespace metaacl {
namespace {

using box2d::Box2dEnv;

TEST(DrlTestSets, GridsFollowTheReference) {
  const std::vector<Task> grid = parkour_grid_225();
  ASSERT_EQ(grid.size(), 225u);
  EXPECT_EQ(grid[0], (Task{{2.5, 0.0}}));
  EXPECT_EQ(grid[1][1], 0.0);  // gate_y varies fastest
  EXPECT_NEAR(grid[1][0], 2.5 + 5.0 / 14, 1e-12);
  EXPECT_EQ(grid[224], (Task{{7.5, 6.0}}));
  const std::vector<Task> walkers = parkour_walker_test_set();
  ASSERT_EQ(walkers.size(), 100u);
  EXPECT_NEAR(walkers[9][0], 3.6, 1e-12);
  EXPECT_NEAR(walkers[99][1], 6.0, 1e-12);
  Box2dEnv env({box2d::WorldKind::kBipedalWalker, box2d::BodyChoice::kWalker, 1.0});
  const std::vector<Task> bw = bipedal_walker_test_set(env.task_space());
  ASSERT_EQ(bw.size(), 100u);
  EXPECT_EQ(bw, bipedal_walker_test_set(env.task_space()));  // fixed for every student
  for (const Task& t : bw) EXPECT_TRUE(env.task_space().contains(t));
}

}  // namespace
}  // namespace metaacl
