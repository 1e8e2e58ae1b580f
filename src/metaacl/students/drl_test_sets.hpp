// The fixed task sets of the DRL experiments (docs/reference.md §5.7, §5.8):
//   - the uniform 15 × 15 Parkour grid (gate_y = linspace(2.5, 7.5, 15) varying fastest,
//     spacing = linspace(0, 6, 15)): the KC / pre-test set and the climbers' test set;
//   - the Parkour walkers' test set: gate_y = linspace(2.5, 3.6, 10) × spacing linspace(0, 6, 10);
//   - the BipedalWalker test set: 100 tasks drawn uniformly from a fixed seeded stream.
#pragma once

#include <vector>

#include "metaacl/core/task.hpp"
#include "metaacl/core/task_space.hpp"

namespace metaacl {
namespace box2d {
enum class WorldKind;   // box2d_env.hpp
enum class BodyChoice;  // box2d_env.hpp
}  // namespace box2d

// A grid over [low_0, high_0] × [low_1, high_1], the first dimension varying fastest.
std::vector<Task> task_grid(double low0, double high0, int count0, double low1, double high1,
                            int count1);
std::vector<Task> parkour_grid_225();
std::vector<Task> parkour_walker_test_set();
std::vector<Task> bipedal_walker_test_set(const TaskSpace& space);

// The sets a SAC student of `world` and `body` is scored on (test: the % above 230) and
// pre-tested on (pretest: its KC vector); `space` is the world's task space.
struct DrlTaskSets {
  std::vector<Task> test;
  std::vector<Task> pretest;
};
DrlTaskSets drl_task_sets(box2d::WorldKind world, box2d::BodyChoice body, const TaskSpace& space);

}  // namespace metaacl
