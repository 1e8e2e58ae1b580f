// sac_step: the cost of SAC training on the BipedalWalker (default walker), one process.
//   - training steps per second: a DrlStudent trains for --steps env steps with the policy
//     acting from the first step (start_steps 0), ceil(len/10) gradient steps after each episode
//     (batch 1000, (400, 300) networks): env, action and gradient steps all included;
//   - ms per gradient step and µs per action, measured alone; the update's GEMM bound (every
//     matrix product of an update timed alone at its shape, bench/sac_gemm_bound.hpp) and the
//     ratio to it; on a CPU with AVX512-BF16 the same for sac.precision: bf16;
//   - where python3-torch is installed, bench/reference/sac_step.py measures the same network
//     sizes and update in PyTorch in the same run, and the ratios are printed.
//   build/bench/sac_step [--steps 20000] [--threads 1]
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <memory>

#include "flags.hpp"
#include "metaacl/envs/box2d/box2d_env.hpp"
#include "metaacl/students/drl_student.hpp"
#include "metaacl/students/drl_test_sets.hpp"
#include "sac_gemm_bound.hpp"
#include "timing.hpp"

using namespace metaacl;

namespace {

// ms per SAC update (batch of the config) on a buffer of 5000 random transitions.
double update_time_ms(const SacConfig& sac, Rng& rng) {
  SacAgent agent(24, 4, sac, 5);
  ReplayBuffer replay(24, 4, 10000);
  std::vector<float> obs(24), act(4);
  for (int i = 0; i < 5000; ++i) {
    for (float& o : obs) o = static_cast<float>(rng.normal());
    agent.act(obs, false, act);
    replay.add(obs, act, static_cast<float>(rng.normal()), obs, false);
  }
  TransitionBatch batch;
  for (int i = 0; i < 3; ++i) {  // warm-up
    replay.sample(sac.batch_size, rng, batch);
    agent.update(batch);
  }
  const int update_count = 100;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < update_count; ++i) {
    replay.sample(sac.batch_size, rng, batch);
    agent.update(batch);
  }
  return bench::seconds_since(start) * 1000 / update_count;
}

}  // namespace

int main(int argc, char** argv) {
  metaacl::bench::report_blas_environment();
  bench::Flags flags(argc, argv, "usage: sac_step [--steps N] [--threads T]");
  const long long steps = flags.get("--steps", 20000LL);
  const int threads = flags.get("--threads", 1);
  flags.finish();
  const box2d::Box2dEnvSpec spec{box2d::WorldKind::kBipedalWalker, box2d::BodyChoice::kWalker, 1.0};
  DrlStudentConfig config;
  config.sac.start_steps = 0;
  config.sac.threads = threads;
  auto train_env = std::make_unique<box2d::Box2dEnv>(spec);
  config.test_tasks = bipedal_walker_test_set(train_env->task_space());
  DrlStudent student(std::move(train_env), std::make_unique<box2d::Box2dEnv>(spec), config, 1);

  Rng rng(3);
  // Warm-up: fill the buffer past one batch.
  while (student.steps() < 2000) student.train_episode(student.task_space().sample_uniform(rng));
  const long long start_steps = student.steps(), start_updates = student.gradient_steps();
  auto start = std::chrono::steady_clock::now();
  while (student.steps() - start_steps < steps) {
    student.train_episode(student.task_space().sample_uniform(rng));
  }
  const double train_seconds = bench::seconds_since(start);
  const long long trained = student.steps() - start_steps;
  const long long updates = student.gradient_steps() - start_updates;

  // The two SAC costs alone.
  const double update_ms = update_time_ms(config.sac, rng);
  SacAgent agent(24, 4, config.sac, 5);
  std::vector<float> obs(24, 0.5f), act(4);
  const int act_count = 20000;
  start = std::chrono::steady_clock::now();
  for (int i = 0; i < act_count; ++i) agent.act(obs, false, act);
  const double act_us = bench::seconds_since(start) * 1e6 / act_count;

  fmt::print(
      "sac_step: BipedalWalker default walker, (400, 300) networks, batch 1000, {} torch "
      "thread(s)\n",
      threads);
  fmt::print(
      "metaacl_train_steps_per_s={:.0f}  ({} env steps, {} gradient steps, {:.1f} s; "
      "peak RSS {:.0f} MiB)\n",
      trained / train_seconds, trained, updates, train_seconds, bench::peak_rss_mib());
  fmt::print("metaacl_update_ms={:.2f}\nmetaacl_act_us={:.1f}\n", update_ms, act_us);
  const auto fp32 =
      bench::sac_gemm_bound(24, 4, config.sac.hidden_sizes, config.sac.batch_size, torch::kFloat32);
  fmt::print(
      "update_gflop={:.2f}\nfp32_bound_ms={:.2f}  (its matrix products alone, {:.0f} GFLOP/s; "
      "torch::mm {:.2f} ms, oneDNN {:.2f} ms, each product at the faster)\n"
      "fp32_update_over_bound={:.2f}x\n",
      fp32.gflop, fp32.bound_ms, fp32.gflop / fp32.bound_ms * 1e3, fp32.torch_ms, fp32.onednn_ms,
      update_ms / fp32.bound_ms);
  if (cpu_has_bf16()) {
    SacConfig bf16 = config.sac;
    bf16.precision = "bf16";
    const double bf16_ms = update_time_ms(bf16, rng);
    const auto bound = bench::sac_gemm_bound(24, 4, config.sac.hidden_sizes, config.sac.batch_size,
                                             torch::kBFloat16);
    fmt::print(
        "bf16_update_ms={:.2f}\nbf16_bound_ms={:.2f}  ({:.0f} GFLOP/s; torch::mm {:.2f} ms, "
        "oneDNN {:.2f} ms)\nbf16_update_over_bound={:.2f}x\nbf16_speedup_vs_fp32={:.2f}x\n",
        bf16_ms, bound.bound_ms, bound.gflop / bound.bound_ms * 1e3, bound.torch_ms,
        bound.onednn_ms, bf16_ms / bound.bound_ms, update_ms / bf16_ms);
  } else {
    fmt::print("(no bf16 timing: this CPU has no AVX512-BF16)\n");
  }
  const double schedule = 1.0 / (act_us * 1e-6 + update_ms * 1e-3 / config.sac.train_frequency);
  fmt::print("metaacl_sac_only_steps_per_s={:.0f}  (1 / (act + update / 10), no env)\n", schedule);

  const auto output = bench::run_command(
      fmt::format("/usr/bin/python3 {}/bench/reference/sac_step.py --threads {} 2>/dev/null",
                  METAACL_SOURCE_DIR, threads));
  if (!output) {
    fmt::print("(python3-torch not available: no side-by-side; scripts/install-deps --bench)\n");
    return 0;
  }
  fmt::print("{}", *output);
  const auto py_update = bench::parse_value(*output, "pytorch_update_ms");
  const auto py_act = bench::parse_value(*output, "pytorch_act_us");
  const auto py_schedule = bench::parse_value(*output, "pytorch_sac_only_steps_per_s");
  if (py_update && py_act && py_schedule) {
    fmt::print(
        "ratio_update={:.2f}x  ratio_act={:.1f}x  ratio_sac_only_steps={:.2f}x  "
        "ratio_train_steps_vs_pytorch_sac_only={:.2f}x\n",
        *py_update / update_ms, *py_act / act_us, schedule / *py_schedule,
        (trained / train_seconds) / *py_schedule);
  }
  return 0;
}
