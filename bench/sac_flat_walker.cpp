// sac_flat_walker: does the SAC student learn to walk? The default BipedalWalker trained on
// flat tracks (stump height 0, spacing uniform in [0, 6]) with the paper's SAC settings; every
// --eval-every env steps, the mean deterministic test return over 10 fixed flat tasks is
// printed with the wall time. Stops once the mean exceeds --target (230) or at --budget.
//   build/bench/sac_flat_walker [--budget 3000000] [--eval-every 50000] [--seed 1]
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "metaacl/envs/box2d/box2d_env.hpp"
#include "metaacl/students/drl_student.hpp"
#include "timing.hpp"

using namespace metaacl;

int main(int argc, char** argv) {
  long long budget = 3000000, eval_every = 50000;
  std::uint64_t seed = 1;
  double target = 230.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--budget") == 0) budget = std::atoll(argv[i + 1]);
    if (std::strcmp(argv[i], "--eval-every") == 0) eval_every = std::atoll(argv[i + 1]);
    if (std::strcmp(argv[i], "--seed") == 0) seed = std::strtoull(argv[i + 1], nullptr, 10);
    if (std::strcmp(argv[i], "--target") == 0) target = std::atof(argv[i + 1]);
  }
  const box2d::Box2dEnvSpec spec{box2d::WorldKind::kBipedalWalker, box2d::BodyChoice::kWalker, 1.0};
  DrlStudentConfig config;  // the paper's SAC settings, one thread
  std::vector<Task> test_tasks;
  for (int i = 0; i < 10; ++i) test_tasks.push_back(Task{{0.0, 6.0 * i / 9}});
  config.test_tasks = test_tasks;
  DrlStudent student(std::make_unique<box2d::Box2dEnv>(spec), std::make_unique<box2d::Box2dEnv>(spec),
                     config, seed);
  Rng rng(seed);
  const auto start = std::chrono::steady_clock::now();
  fmt::print("steps,mean_test_return,mastered_pct,train_episodes,wall_s\n");
  long long episodes = 0, next_eval = 0;
  while (student.steps() < budget) {
    if (student.steps() >= next_eval) {
      double total = 0;
      int mastered = 0;
      for (const Task& task : test_tasks) {
        const double ret = student.test_episode(task);
        total += ret;
        mastered += ret > 230.0;
      }
      const double mean = total / static_cast<double>(test_tasks.size());
      fmt::print("{},{:.1f},{:.0f},{},{:.0f}\n", student.steps(), mean, 10.0 * mastered, episodes,
                 bench::seconds_since(start));
      std::fflush(stdout);
      if (mean > target) return 0;
      next_eval += eval_every;
    }
    student.train_episode(Task{{0.0, rng.uniform(0.0, 6.0)}});
    ++episodes;
  }
  return 0;
}
