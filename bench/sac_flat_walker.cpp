// sac_flat_walker: does the SAC student learn to walk? The default BipedalWalker trained on
// flat tracks (stump height 0, spacing uniform in [0, 6]) with the paper's SAC settings; every
// --eval-every env steps, the mean deterministic test return over 10 fixed flat tasks is
// printed with the wall time. Stops once the mean exceeds --target (230) or at --budget.
// With --checkpoint DIR the student (networks, optimisers, replay) and this loop's state are
// saved there every --checkpoint-every steps, and a later call with the same DIR goes on from
// the last save, so that a run of several hours survives an interrupted session.
// --precision bf16 trains with sac.precision: bf16 (the update's products in bfloat16).
//   build/bench/sac_flat_walker [--budget 3000000] [--eval-every 50000] [--seed 1]
//                               [--checkpoint DIR] [--checkpoint-every 250000]
//                               [--precision fp32|bf16]
#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "flags.hpp"
#include "metaacl/envs/box2d/box2d_env.hpp"
#include "metaacl/students/drl_student.hpp"
#include "timing.hpp"

using namespace metaacl;

namespace {

// What the training loop needs besides the student to go on where it stopped.
struct LoopState {
  long long episodes = 0, next_eval = 0, next_checkpoint = 0;
  double wall_before = 0;         // seconds spent by earlier calls
  std::string student_dir = "-";  // the checkpoint's student save, named by its step count
  std::array<std::uint64_t, 7> task_rng{};
};

bool read_loop_state(const std::filesystem::path& file, LoopState& state) {
  std::ifstream in(file);
  if (!in) return false;
  in >> state.episodes >> state.next_eval >> state.next_checkpoint >> state.wall_before >>
      state.student_dir;
  for (std::uint64_t& word : state.task_rng) in >> word;
  if (!in) {
    fmt::print(stderr, "{} is corrupted; remove the checkpoint folder to start over\n",
               file.string());
    std::exit(2);
  }
  return true;
}

void write_loop_state(const std::filesystem::path& file, const LoopState& state) {
  const std::filesystem::path partial = file.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::trunc);
    out << state.episodes << " " << state.next_eval << " " << state.next_checkpoint << " "
        << fmt::format("{:.3f}", state.wall_before) << " " << state.student_dir;
    for (const std::uint64_t word : state.task_rng) out << " " << word;
    out << "\n";
  }
  std::filesystem::rename(partial, file);  // only now does the state name the new save
}

}  // namespace

int main(int argc, char** argv) {
  metaacl::bench::report_blas_environment();
  bench::Flags flags(argc, argv,
                     "usage: sac_flat_walker [--budget N] [--eval-every E] [--seed S] [--target R] "
                     "[--checkpoint DIR] [--checkpoint-every C] [--precision fp32|bf16]");
  const long long budget = flags.get("--budget", 3000000LL);
  const long long eval_every = flags.get("--eval-every", 50000LL);
  const auto seed = flags.get<std::uint64_t>("--seed", 1);
  const double target = flags.get("--target", 230.0);
  const std::filesystem::path checkpoint = flags.get("--checkpoint", "");
  const long long checkpoint_every = flags.get("--checkpoint-every", 250000LL);
  const std::string precision = flags.get("--precision", "fp32");
  flags.finish();
  const box2d::Box2dEnvSpec spec{box2d::WorldKind::kBipedalWalker, box2d::BodyChoice::kWalker, 1.0};
  DrlStudentConfig config;           // the paper's SAC settings, one thread
  config.sac.precision = precision;  // the agent refuses anything but fp32 and bf16
  std::vector<Task> test_tasks;
  for (int i = 0; i < 10; ++i) test_tasks.push_back(Task{{0.0, 6.0 * i / 9}});
  config.test_tasks = test_tasks;
  DrlStudent student(std::make_unique<box2d::Box2dEnv>(spec),
                     std::make_unique<box2d::Box2dEnv>(spec), config, seed);
  Rng rng(seed);
  LoopState state;
  state.next_checkpoint = checkpoint_every;
  const std::filesystem::path state_file = checkpoint / "loop_state.txt";
  if (!checkpoint.empty() && read_loop_state(state_file, state)) {
    student.load(checkpoint / state.student_dir);
    rng.restore_state(state.task_rng);
    fmt::print(stderr, "resumed from {} at {} steps\n", checkpoint.string(), student.steps());
  } else {
    fmt::print("steps,mean_test_return,mastered_pct,train_episodes,wall_s\n");
  }
  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] { return state.wall_before + bench::seconds_since(start); };
  while (student.steps() < budget) {
    if (student.steps() >= state.next_eval) {
      double total = 0;
      int mastered = 0;
      for (const Task& task : test_tasks) {
        const double ret = student.test_episode(task);
        total += ret;
        mastered += ret > 230.0;
      }
      const double mean = total / static_cast<double>(test_tasks.size());
      fmt::print("{},{:.1f},{:.0f},{},{:.0f}\n", student.steps(), mean, 10.0 * mastered,
                 state.episodes, wall());
      std::fflush(stdout);
      if (mean > target) return 0;
      state.next_eval += eval_every;
    }
    if (!checkpoint.empty() && student.steps() >= state.next_checkpoint) {
      const std::string previous = state.student_dir;
      state.student_dir = fmt::format("student-{}", student.steps());
      student.save(checkpoint / state.student_dir);
      state.next_checkpoint += checkpoint_every;
      state.task_rng = rng.save_state();
      LoopState saved = state;
      saved.wall_before = wall();
      write_loop_state(state_file, saved);
      if (previous != "-") std::filesystem::remove_all(checkpoint / previous);
    }
    student.train_episode(Task{{0.0, rng.uniform(0.0, 6.0)}});
    ++state.episodes;
  }
  return 0;
}
