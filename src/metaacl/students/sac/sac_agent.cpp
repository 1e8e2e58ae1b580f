#include "metaacl/students/sac/sac_agent.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <malloc.h>
#include <torch/torch.h>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <mutex>
#include <numbers>

#include "metaacl/core/error.hpp"
#include "metaacl/core/rng.hpp"
#include "metaacl/students/sac/mlp.hpp"

namespace metaacl {
namespace {

constexpr double kLogStdMin = -20.0, kLogStdMax = 2.0;
constexpr double kEpsilon = 1e-8;

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// y = W x + b on one sample, straight from the tensors' memory (no autograd, no dispatch).
Eigen::VectorXf dense(const torch::Tensor& weight, const torch::Tensor& bias,
                      const Eigen::VectorXf& x) {
  const Eigen::Map<const RowMatrix> w(weight.data_ptr<float>(), weight.size(0), weight.size(1));
  const Eigen::Map<const Eigen::VectorXf> b(bias.data_ptr<float>(), bias.size(0));
  return w * x + b;
}

// libtorch frees its activation buffers (hundreds of KB each) after every update; above glibc's
// mmap threshold each one is a fresh mmap whose pages fault in again. Keeping them in the heap
// halved the update time (56 -> 27 ms, batch 1000, one thread; bench/sac_step).
void keep_large_buffers_in_heap() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
  });
}

// OpenBLAS (behind Debian's libtorch) starts its own thread pool, one thread per core, besides
// libtorch's intra-op threads: with both, the 2-core machine ran 4 busy threads and an update
// took 97 ms instead of 22. Give BLAS the same thread count as libtorch. Looked up at run time:
// with another BLAS behind libblas.so.3 there is nothing to set.
void set_blas_threads(int threads) {
  using SetThreads = void (*)(int);
  if (auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
    set(threads);
  }
}

// log π(a|s) of a = tanh(u), u ~ N(μ, σ²), summed over action dimensions:
// Σ log N(u; μ, σ) − Σ log(clip(1 − a², 0, 1) + 1e-6), the clip passing the gradient through.
torch::Tensor squashed_log_prob(const torch::Tensor& mu, const torch::Tensor& log_std,
                                const torch::Tensor& pre_squash) {
  const torch::Tensor gaussian =
      (-0.5 * (((pre_squash - mu) / (torch::exp(log_std) + kEpsilon)).pow(2) + 2 * log_std +
               std::log(2 * std::numbers::pi)))
          .sum(1);
  const torch::Tensor one_minus = 1 - torch::tanh(pre_squash).pow(2);
  const torch::Tensor clipped = one_minus + (one_minus.clamp(0, 1) - one_minus).detach();
  return gaussian - torch::log(clipped + 1e-6).sum(1);
}

}  // namespace

bool cpu_has_bf16() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx512bf16") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
#else
  return false;
#endif
}

namespace {

torch::Tensor rows(const std::vector<float>& data, int n, int width) {
  return torch::from_blob(const_cast<float*>(data.data()), {n, width}, torch::kFloat32);
}

}  // namespace

struct SacAgent::Impl {
  int observation_size, action_size;
  SacConfig config;
  torch::ScalarType compute;  // of the update's layers: fp32, or bfloat16
  at::Generator generator;
  Rng rng;
  Mlp trunk, mu_head, log_std_head, q1, q2, v, v_target;
  std::unique_ptr<torch::optim::Adam> policy_optimizer, value_optimizer;
  long long updates = 0;

  Impl(int obs, int act, const SacConfig& c, std::uint64_t seed)
      : observation_size(obs),
        action_size(act),
        config(c),
        compute(c.precision == "bf16" ? torch::kBFloat16 : torch::kFloat32),
        generator(at::detail::createCPUGenerator(seed)),
        rng(Rng(seed).split("sac-actions")) {
    const int last = c.hidden_sizes.back();
    trunk = Mlp(obs, c.hidden_sizes, 0, true, generator);
    mu_head = Mlp(last, {}, act, false, generator);
    log_std_head = Mlp(last, {}, act, false, generator);
    q1 = Mlp(obs + act, c.hidden_sizes, 1, false, generator);
    q2 = Mlp(obs + act, c.hidden_sizes, 1, false, generator);
    v = Mlp(obs, c.hidden_sizes, 1, false, generator);
    v_target = v;
    for (std::size_t i = 0; i < v.weights.size(); ++i) {
      v_target.weights[i] = v.weights[i].detach().clone();
      v_target.biases[i] = v.biases[i].detach().clone();
    }
    policy_optimizer = std::make_unique<torch::optim::Adam>(
        policy_parameters(), torch::optim::AdamOptions(c.learning_rate));
    value_optimizer = std::make_unique<torch::optim::Adam>(
        value_parameters(), torch::optim::AdamOptions(c.learning_rate));
  }

  std::vector<torch::Tensor> policy_parameters() const {
    std::vector<torch::Tensor> all = trunk.parameters();
    for (const Mlp* head : {&mu_head, &log_std_head}) {
      const auto p = head->parameters();
      all.insert(all.end(), p.begin(), p.end());
    }
    return all;
  }

  std::vector<torch::Tensor> value_parameters() const {
    std::vector<torch::Tensor> all;
    for (const Mlp* net : {&q1, &q2, &v}) {
      const auto p = net->parameters();
      all.insert(all.end(), p.begin(), p.end());
    }
    return all;
  }

  // Named tensors for save/load.
  std::vector<std::pair<std::string, torch::Tensor>> named_tensors() const {
    std::vector<std::pair<std::string, torch::Tensor>> named;
    const std::pair<const char*, const Mlp*> nets[] = {
        {"pi_trunk", &trunk}, {"pi_mu", &mu_head}, {"pi_log_std", &log_std_head}, {"q1", &q1},
        {"q2", &q2},          {"v", &v},           {"v_target", &v_target}};
    for (const auto& [name, net] : nets) {
      for (std::size_t i = 0; i < net->weights.size(); ++i) {
        named.emplace_back(fmt::format("{}.{}.weight", name, i), net->weights[i]);
        named.emplace_back(fmt::format("{}.{}.bias", name, i), net->biases[i]);
      }
    }
    return named;
  }

  torch::Tensor q_backup(const torch::Tensor& reward, const torch::Tensor& done,
                         const torch::Tensor& next_obs) const {
    torch::NoGradGuard no_grad;
    return reward +
           config.discount * (1 - done) * v_target.forward(next_obs, false, compute).squeeze(1);
  }

  // ã ~ π(·|s) with its log-probability (tanh-corrected).
  std::pair<torch::Tensor, torch::Tensor> sample_actions(const torch::Tensor& obs) {
    const torch::Tensor features = trunk.forward(obs, false, compute);
    const torch::Tensor mu = mu_head.forward(features, false, compute);
    const torch::Tensor log_std =
        kLogStdMin + 0.5 * (kLogStdMax - kLogStdMin) *
                         (torch::tanh(log_std_head.forward(features, false, compute)) + 1);
    const torch::Tensor std = torch::exp(log_std);
    const torch::Tensor noise = torch::randn(mu.sizes(), generator, torch::kFloat32);
    const torch::Tensor pre_squash = mu + noise * std;
    const torch::Tensor action = torch::tanh(pre_squash);
    const torch::Tensor log_prob = squashed_log_prob(mu, log_std, pre_squash);
    return {action, log_prob};
  }
};

SacAgent::SacAgent(int observation_size, int action_size, const SacConfig& config,
                   std::uint64_t seed) {
  if (config.hidden_sizes.empty()) throw InvalidArgument("sac: hidden_sizes must not be empty");
  if (!known_sac_precision(config.precision)) {
    throw InvalidArgument(
        fmt::format("sac.precision = {}: must be fp32 or bf16", config.precision));
  }
  if (config.precision == "bf16" && !cpu_has_bf16()) {
    throw InvalidArgument(
        "sac.precision = bf16 needs a CPU with AVX512-BF16 (bfloat16 matrix products); this one "
        "has none: use fp32");
  }
  torch::set_num_threads(std::max(1, config.threads));
  set_blas_threads(std::max(1, config.threads));
  keep_large_buffers_in_heap();
  impl_ = std::make_unique<Impl>(observation_size, action_size, config, seed);
}

SacAgent::~SacAgent() = default;
SacAgent::SacAgent(SacAgent&&) noexcept = default;
SacAgent& SacAgent::operator=(SacAgent&&) noexcept = default;

int SacAgent::observation_size() const { return impl_->observation_size; }
int SacAgent::action_size() const { return impl_->action_size; }
long long SacAgent::updates() const { return impl_->updates; }

void SacAgent::act(std::span<const float> observation, bool deterministic,
                   std::span<float> action) {
  Impl& s = *impl_;
  Eigen::VectorXf x = Eigen::Map<const Eigen::VectorXf>(observation.data(), s.observation_size);
  for (std::size_t i = 0; i < s.trunk.weights.size(); ++i) {
    x = dense(s.trunk.weights[i], s.trunk.biases[i], x).cwiseMax(0.0f);
  }
  const Eigen::VectorXf mu = dense(s.mu_head.weights[0], s.mu_head.biases[0], x);
  const Eigen::VectorXf raw_log_std = dense(s.log_std_head.weights[0], s.log_std_head.biases[0], x);
  for (int i = 0; i < s.action_size; ++i) {
    double pre_squash = mu[i];
    if (!deterministic) {
      const double log_std =
          kLogStdMin + 0.5 * (kLogStdMax - kLogStdMin) * (std::tanh(double{raw_log_std[i]}) + 1);
      pre_squash += std::exp(log_std) * s.rng.normal();
    }
    action[i] = static_cast<float>(std::tanh(pre_squash));
  }
}

SacLosses SacAgent::update(const TransitionBatch& batch) {
  Impl& s = *impl_;
  const int n = batch.size, obs_size = s.observation_size, act_size = s.action_size;
  const torch::Tensor obs = rows(batch.observations, n, obs_size);
  const torch::Tensor act = rows(batch.actions, n, act_size);
  const torch::Tensor reward = rows(batch.rewards, n, 1).squeeze(1);
  const torch::Tensor next_obs = rows(batch.next_observations, n, obs_size);
  const torch::Tensor done = rows(batch.dones, n, 1).squeeze(1);

  const auto [pi_action, log_prob] = s.sample_actions(obs);
  const torch::ScalarType compute = s.compute;
  const torch::Tensor obs_act = torch::cat({obs, act}, 1);
  const torch::Tensor q1 = s.q1.forward(obs_act, false, compute).squeeze(1);
  const torch::Tensor q2 = s.q2.forward(obs_act, false, compute).squeeze(1);
  const torch::Tensor value = s.v.forward(obs, false, compute).squeeze(1);
  const torch::Tensor obs_pi = torch::cat({obs, pi_action}, 1);
  const torch::Tensor q1_pi = s.q1.forward(obs_pi, /*frozen=*/true, compute).squeeze(1);
  const torch::Tensor q2_pi = s.q2.forward(obs_pi, /*frozen=*/true, compute).squeeze(1);
  const double alpha = s.config.entropy_coefficient;
  const torch::Tensor q_backup = s.q_backup(reward, done, next_obs);
  const torch::Tensor v_backup = (torch::min(q1_pi, q2_pi) - alpha * log_prob).detach();
  const torch::Tensor policy_loss = (alpha * log_prob - q1_pi).mean();
  const torch::Tensor q1_loss = 0.5 * (q_backup - q1).pow(2).mean();
  const torch::Tensor q2_loss = 0.5 * (q_backup - q2).pow(2).mean();
  const torch::Tensor v_loss = 0.5 * (v_backup - value).pow(2).mean();

  // L_π reaches only π (Q1 is frozen in it) and L_V only Q1, Q2, V: one backward serves both.
  s.policy_optimizer->zero_grad();
  s.value_optimizer->zero_grad();
  (policy_loss + q1_loss + q2_loss + v_loss).backward();
  s.policy_optimizer->step();
  s.value_optimizer->step();
  {
    torch::NoGradGuard no_grad;
    const double rho = s.config.polyak;
    for (std::size_t i = 0; i < s.v.weights.size(); ++i) {
      s.v_target.weights[i].mul_(rho).add_(s.v.weights[i], 1 - rho);
      s.v_target.biases[i].mul_(rho).add_(s.v.biases[i], 1 - rho);
    }
  }
  ++s.updates;
  return {policy_loss.item<double>(), q1_loss.item<double>(),   q2_loss.item<double>(),
          v_loss.item<double>(),      q1.mean().item<double>(), log_prob.mean().item<double>()};
}

namespace {
std::vector<float> to_vector(const torch::Tensor& tensor) {
  const torch::Tensor flat = tensor.detach().contiguous().view({-1});
  return std::vector<float>(flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel());
}
}  // namespace

std::vector<float> SacAgent::squashed_gaussian_log_prob(std::span<const float> mu,
                                                        std::span<const float> log_std,
                                                        std::span<const float> pre_squash) {
  auto column = [](std::span<const float> values) {
    return torch::from_blob(const_cast<float*>(values.data()),
                            {static_cast<long>(values.size()), 1}, torch::kFloat32);
  };
  torch::NoGradGuard no_grad;
  return to_vector(squashed_log_prob(column(mu), column(log_std), column(pre_squash)));
}

SacAgent::PolicySample SacAgent::sample_policy(std::span<const float> observation, int count) {
  torch::NoGradGuard no_grad;
  const torch::Tensor one = torch::from_blob(const_cast<float*>(observation.data()),
                                             {1, impl_->observation_size}, torch::kFloat32);
  const auto [actions, log_probs] =
      impl_->sample_actions(one.expand({count, impl_->observation_size}));
  return {to_vector(actions), to_vector(log_probs)};
}

std::vector<float> SacAgent::target_values(std::span<const float> observations, int count) {
  torch::NoGradGuard no_grad;
  const torch::Tensor obs = torch::from_blob(const_cast<float*>(observations.data()),
                                             {count, impl_->observation_size}, torch::kFloat32);
  return to_vector(impl_->v_target.forward(obs).squeeze(1));
}

std::vector<float> SacAgent::q_backups(const TransitionBatch& batch) {
  const int n = batch.size;
  return to_vector(impl_->q_backup(rows(batch.rewards, n, 1).squeeze(1),
                                   rows(batch.dones, n, 1).squeeze(1),
                                   rows(batch.next_observations, n, impl_->observation_size)));
}

std::vector<std::pair<std::string, std::vector<float>>> SacAgent::TEST_tensors() const {
  std::vector<std::pair<std::string, std::vector<float>>> tensors;
  for (const auto& [name, tensor] : impl_->named_tensors())
    tensors.emplace_back(name, to_vector(tensor));
  return tensors;
}

std::vector<std::uint8_t> SacAgent::TEST_noise_state() const {
  const torch::Tensor state = impl_->generator.get_state().contiguous();
  return std::vector<std::uint8_t>(state.data_ptr<std::uint8_t>(),
                                   state.data_ptr<std::uint8_t>() + state.numel());
}

void SacAgent::save(const std::filesystem::path& path) const {
  torch::serialize::OutputArchive archive;
  for (const auto& [name, tensor] : impl_->named_tensors()) archive.write(name, tensor.detach());
  archive.write("updates", torch::tensor(static_cast<std::int64_t>(impl_->updates)));
  archive.write("generator", impl_->generator.get_state());
  const auto words = impl_->rng.save_state();
  archive.write(
      "action_rng",
      torch::from_blob(const_cast<std::uint64_t*>(words.data()), {7}, torch::kInt64).clone());
  torch::serialize::OutputArchive policy_state, value_state;
  impl_->policy_optimizer->save(policy_state);
  impl_->value_optimizer->save(value_state);
  archive.write("policy_optimizer", policy_state);
  archive.write("value_optimizer", value_state);
  archive.save_to(path.string());
}

void SacAgent::load(const std::filesystem::path& path) {
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path.string());
    torch::NoGradGuard no_grad;
    for (auto& [name, tensor] : impl_->named_tensors()) {
      torch::Tensor stored;
      archive.read(name, stored);
      if (stored.sizes() != tensor.sizes()) {
        throw InvalidArgument(fmt::format("{}: {} has shape {}, this agent's is {}", path.string(),
                                          name, fmt::join(stored.sizes(), "×"),
                                          fmt::join(tensor.sizes(), "×")));
      }
      tensor.copy_(stored);
    }
    torch::Tensor updates;
    archive.read("updates", updates);
    impl_->updates = updates.item<std::int64_t>();
    torch::Tensor generator_state, rng_words;
    archive.read("generator", generator_state);
    impl_->generator.set_state(generator_state);
    archive.read("action_rng", rng_words);
    std::array<std::uint64_t, 7> words{};
    std::memcpy(words.data(), rng_words.contiguous().data_ptr<std::int64_t>(), sizeof(words));
    impl_->rng.restore_state(words);
    torch::serialize::InputArchive policy_state, value_state;
    archive.read("policy_optimizer", policy_state);
    archive.read("value_optimizer", value_state);
    impl_->policy_optimizer->load(policy_state);
    impl_->value_optimizer->load(value_state);
  } catch (const c10::Error& error) {
    throw InvalidArgument(fmt::format("{} is not a SAC agent file of this shape: {}", path.string(),
                                      error.what_without_backtrace()));
  }
}

}  // namespace metaacl
