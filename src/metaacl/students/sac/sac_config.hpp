// SacConfig: the Soft Actor-Critic settings of the paper's students (docs/reference.md §6;
// SpinningUp v0.1 SAC with a V network).
#pragma once

#include <string>
#include <vector>

namespace metaacl {

struct SacConfig {
  std::vector<int> hidden_sizes = {400, 300};  // π, Q1, Q2 and V: MLPs with ReLU
  double learning_rate = 1e-3;                 // both Adam optimisers
  int batch_size = 1000;
  double entropy_coefficient = 0.005;   // α, fixed
  double discount = 0.99;               // γ
  double polyak = 0.995;                // V_targ ← ρ·V_targ + (1 − ρ)·V
  long long replay_capacity = 2000000;  // FIFO, uniform sampling
  long long start_steps = 10000;        // uniform random actions before the policy acts
  int train_frequency = 10;             // ceil(episode length / 10) gradient steps per episode
  int threads = 1;                      // libtorch intra-op threads
  // "fp32" (the paper's) or "bf16": the update's matrix products in bfloat16, with fp32 master
  // weights, optimiser states, losses and targets (needs a CPU with AVX512-BF16).
  std::string precision = "fp32";
};

// The values sac.precision takes.
inline bool known_sac_precision(const std::string& precision) {
  return precision == "fp32" || precision == "bf16";
}

}  // namespace metaacl
