// checkpoint_cost: what a mid-run checkpoint of a Parkour walker costs (docs/decisions.md,
// "Checkpoints replay the teacher"; README, "Running on a cluster").
//   1. A walker (the paper's SAC: (400, 300) networks, batch 1000, 2M replay capacity) takes
//      --fill env steps, through the TapedStudent a run uses, with one gradient step per
//      episode instead of one per 10 env steps, so that its replay buffer holds --fill real
//      transitions in a minute rather than hours (a checkpoint's size depends on the buffer's
//      fill, the networks and the tape, not on how well the policy learned).
//   2. The checkpoint is written (RunCheckpoint::save: files, fsync, rename) --repeats times:
//      its size and the median write time; then read back.
//   3. Training throughput with the paper's schedule (a gradient step per 10 env steps) over
//      --steps env steps, and the overhead of one checkpoint every --every env steps:
//      write time / (--every / throughput).
//   build/bench/checkpoint_cost [--fill 1000000] [--steps 4000] [--every 250000] [--repeats 3]
#include <fmt/format.h>

#include <chrono>
#include <memory>

#include "flags.hpp"
#include "metaacl/envs/box2d/box2d_env.hpp"
#include "metaacl/experiments/run_checkpoint.hpp"
#include "metaacl/students/drl_student.hpp"
#include "metaacl/students/drl_test_sets.hpp"
#include "timing.hpp"

using namespace metaacl;

namespace {

std::uintmax_t folder_bytes(const std::filesystem::path& dir) {
  std::uintmax_t bytes = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) bytes += entry.file_size();
  }
  return bytes;
}

std::unique_ptr<DrlStudent> make_walker(int train_frequency) {
  const box2d::Box2dEnvSpec spec{box2d::WorldKind::kParkour, box2d::BodyChoice::kWalker, 1.0};
  DrlStudentConfig config;  // the paper's SAC settings
  config.sac.train_frequency = train_frequency;
  config.test_tasks = parkour_walker_test_set();
  return std::make_unique<DrlStudent>(std::make_unique<box2d::Box2dEnv>(spec),
                                      std::make_unique<box2d::Box2dEnv>(spec), config, 1);
}

}  // namespace

int main(int argc, char** argv) {
  metaacl::bench::report_blas_environment();
  bench::Flags flags(argc, argv,
                     "usage: checkpoint_cost [--fill N] [--steps N] [--every N] [--repeats R] "
                     "[--dir DIR]");
  const long long fill = flags.get("--fill", 1000000LL);
  const long long steps = flags.get("--steps", 4000LL);
  const long long every = flags.get("--every", 250000LL);
  const int repeats = flags.get("--repeats", 3);
  const std::string dir = flags.get("--dir", "/tmp/metaacl_checkpoint_cost");
  flags.finish();

  auto walker = make_walker(1 << 30);
  TapedStudent taped(*walker);
  Rng rng(7);
  auto start = std::chrono::steady_clock::now();
  while (taped.steps() < fill) taped.train_episode(taped.task_space().sample_uniform(rng));
  fmt::print("fill_steps={} fill_episodes={} replay_size={} fill_s={:.1f}\n", taped.steps(),
             taped.tape().entries.size(), walker->replay().size(), bench::seconds_since(start));

  std::filesystem::remove_all(dir);
  const RunCheckpoint checkpoint(dir, "checkpoint_cost");
  std::vector<double> write_s;
  for (int i = 0; i < repeats; ++i) {
    start = std::chrono::steady_clock::now();
    checkpoint.save(taped, taped.tape(), 0.0);
    write_s.push_back(bench::seconds_since(start));
  }
  const double write = bench::median(write_s);
  const std::uintmax_t bytes = folder_bytes(dir);
  start = std::chrono::steady_clock::now();
  const auto loaded = checkpoint.latest();
  auto restored = make_walker(1 << 30);
  restored->load(loaded->student_dir);
  const double read = bench::seconds_since(start);
  fmt::print("checkpoint_mib={:.1f} write_s={:.2f} (median of {}) read_s={:.2f}\n",
             bytes / 1048576.0, write, repeats, read);

  // The paper's schedule, from the filled state: env steps per second, updates included.
  auto trainer = make_walker(10);
  trainer->load(loaded->student_dir);
  const long long from = trainer->steps();
  start = std::chrono::steady_clock::now();
  while (trainer->steps() < from + steps) trainer->train_episode(trainer->task_space().sample_uniform(rng));
  const double rate = (trainer->steps() - from) / bench::seconds_since(start);
  const double interval_s = every / rate;
  fmt::print("train_steps_per_s={:.0f} interval_s={:.0f} overhead_pct={:.2f} peak_rss_mib={:.0f}\n",
             rate, interval_s, 100.0 * write / interval_s, bench::peak_rss_mib());
  std::filesystem::remove_all(dir);
  return 0;
}
