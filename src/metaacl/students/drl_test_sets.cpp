#include "metaacl/students/drl_test_sets.hpp"

#include "metaacl/core/rng.hpp"
#include "metaacl/envs/box2d/box2d_env.hpp"

namespace metaacl {
namespace {

double linspace(double low, double high, int count, int i) {
  return count == 1 ? low : low + (high - low) * i / (count - 1);
}

}  // namespace

std::vector<Task> task_grid(double low0, double high0, int count0, double low1, double high1,
                            int count1) {
  std::vector<Task> tasks;
  for (int j = 0; j < count1; ++j) {
    for (int i = 0; i < count0; ++i) {
      tasks.push_back(Task{{linspace(low0, high0, count0, i), linspace(low1, high1, count1, j)}});
    }
  }
  return tasks;
}

std::vector<Task> parkour_grid_225() { return task_grid(2.5, 7.5, 15, 0.0, 6.0, 15); }

std::vector<Task> parkour_walker_test_set() { return task_grid(2.5, 3.6, 10, 0.0, 6.0, 10); }

std::vector<Task> bipedal_walker_test_set(const TaskSpace& space) {
  Rng rng(4222);  // fixed: every student is tested on the same 100 tasks
  std::vector<Task> tasks;
  for (int i = 0; i < 100; ++i) tasks.push_back(space.sample_uniform(rng));
  return tasks;
}

DrlTaskSets drl_task_sets(box2d::WorldKind world, box2d::BodyChoice body, const TaskSpace& space) {
  if (world == box2d::WorldKind::kParkour) {
    return {body == box2d::BodyChoice::kWalker ? parkour_walker_test_set() : parkour_grid_225(),
            parkour_grid_225()};
  }
  std::vector<Task> test = bipedal_walker_test_set(space);
  return {test, test};
}

}  // namespace metaacl
