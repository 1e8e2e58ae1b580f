// box2d_step: environment steps per second under uniform random actions, one core, for each
// Box2D env and body. Episodes restart when they end (resets are counted in the time); the
// median of --repeats timings is reported.
//   build/bench/box2d_step [--steps 100000] [--repeats 3]
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "metaacl/envs/box2d/box2d_env.hpp"
#include "metaacl/envs/simple_policy.hpp"
#include "flags.hpp"
#include "timing.hpp"

using namespace metaacl;

namespace {

struct Timing {
  double steps_per_second = 0;
  long long episodes = 0;
};

Timing time_steps(const box2d::Box2dEnvSpec& spec, long long steps, std::uint64_t seed) {
  box2d::Box2dEnv env(spec);
  Rng rng(seed);
  std::vector<float> action(env.action_size());
  const Task task = (env.task_space().lows() + env.task_space().highs()) / 2;
  long long episodes = 1;
  const auto start = std::chrono::steady_clock::now();
  env.reset(task, episode_seed(seed, 0));
  for (long long i = 0; i < steps; ++i) {
    fill_action(SimplePolicy::kRandom, rng, action);
    if (env.step(action).done) env.reset(task, episode_seed(seed, episodes++));
  }
  return {static_cast<double>(steps) / bench::seconds_since(start), episodes};
}

}  // namespace

int main(int argc, char** argv) {
  metaacl::bench::report_blas_environment();
  bench::Flags flags(argc, argv, "usage: box2d_step [--steps N] [--repeats R]");
  const long long steps = flags.get("--steps", 100000LL);
  const int repeats = flags.get("--repeats", 3);
  flags.finish();
  const std::vector<box2d::Box2dEnvSpec> specs = {
      {box2d::WorldKind::kParkour, box2d::BodyChoice::kWalker, 1.0},
      {box2d::WorldKind::kParkour, box2d::BodyChoice::kClimber, 1.0},
      {box2d::WorldKind::kBipedalWalker, box2d::BodyChoice::kWalker, 1.0},
      {box2d::WorldKind::kBipedalWalker, box2d::BodyChoice::kShortWalker, 1.0}};
  fmt::print("box2d_step: {} random-action steps per timing, median of {}, one thread, task at the "
             "centre of the task space\n",
             steps, repeats);
  fmt::print("{:<16} {:<13} {:>14} {:>10}\n", "env", "body", "steps/s", "episodes");
  for (const auto& spec : specs) {
    std::vector<double> rates;
    long long episodes = 0;
    for (int r = 0; r < repeats; ++r) {
      const Timing timing = time_steps(spec, steps, 1 + r);
      rates.push_back(timing.steps_per_second);
      episodes = timing.episodes;
    }
    fmt::print("{:<16} {:<13} {:>14.0f} {:>10}\n", box2d::to_string(spec.world),
               box2d::to_string(spec.body), bench::median(rates), episodes);
  }
  return 0;
}
