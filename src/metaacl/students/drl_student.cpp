#include "metaacl/students/drl_student.hpp"

#include <fmt/format.h>

#include <fstream>

#include "metaacl/core/error.hpp"
#include "metaacl/envs/simple_policy.hpp"

namespace metaacl {

DrlStudent::DrlStudent(std::unique_ptr<Environment> train_env,
                       std::unique_ptr<Environment> test_env, DrlStudentConfig config,
                       std::uint64_t seed)
    : train_env_(std::move(train_env)),
      test_env_(std::move(test_env)),
      config_(std::move(config)),
      agent_(train_env_->observation_size(), train_env_->action_size(), config_.sac,
             Rng(seed).split("sac").next_u64()),
      replay_(train_env_->observation_size(), train_env_->action_size(),
              config_.sac.replay_capacity),
      action_rng_(Rng(seed).split("student-actions")),
      train_seed_(Rng(seed).split("train-episodes").next_u64()),
      test_seed_(Rng(seed).split("test-episodes").next_u64()) {
  if (test_env_->observation_size() != train_env_->observation_size() ||
      test_env_->action_size() != train_env_->action_size()) {
    throw InvalidArgument("DrlStudent: the train and test envs differ");
  }
}

std::string DrlStudent::describe() const {
  const BodyDescriptor b = train_env_->body();
  return fmt::format("{} {} leg_s {:.2f}", train_env_->name(), b.body, b.leg_scale);
}

double DrlStudent::train_episode(const Task& task) {
  Environment& env = *train_env_;
  std::vector<float> observation = env.reset(task, episode_seed(train_seed_, episodes_++));
  std::vector<float> action(env.action_size());
  double episode_return = 0.0;
  int length = 0;
  for (bool done = false; !done;) {
    if (steps_ <= config_.sac.start_steps) {  // the reference: policy once t > start_steps
      fill_action(SimplePolicy::kRandom, action_rng_, action);
    } else {
      agent_.act(observation, /*deterministic=*/false, action);
    }
    StepResult result = env.step(action);
    replay_.add(observation, action, static_cast<float>(result.reward), result.observation,
                result.done && !result.truncated);
    observation = std::move(result.observation);
    episode_return += result.reward;
    done = result.done;
    ++steps_;
    ++length;
  }
  const int updates = (length + config_.sac.train_frequency - 1) / config_.sac.train_frequency;
  for (int i = 0; i < updates; ++i) {
    replay_.sample(config_.sac.batch_size, action_rng_, batch_);
    agent_.update(batch_);
  }
  return episode_return;
}

double DrlStudent::run_test(const Task& task, std::uint64_t seed) {
  Environment& env = *test_env_;
  std::vector<float> observation = env.reset(task, seed);
  std::vector<float> action(env.action_size());
  double episode_return = 0.0;
  for (bool done = false; !done;) {
    agent_.act(observation, /*deterministic=*/true, action);
    StepResult result = env.step(action);
    episode_return += result.reward;
    observation = std::move(result.observation);
    done = result.done;
  }
  return episode_return;
}

double DrlStudent::test_episode(const Task& task) {
  return run_test(task, episode_seed(test_seed_, test_episodes_++));
}

// Test task i always runs with the same terrain seed, so that successive evaluations differ
// only by the policy.
double DrlStudent::score() {
  if (config_.test_tasks.empty()) throw InvalidArgument("DrlStudent: no test tasks configured");
  int mastered = 0;
  for (std::size_t i = 0; i < config_.test_tasks.size(); ++i) {
    if (run_test(config_.test_tasks[i], episode_seed(test_seed_, 1'000'000 + i)) >
        config_.mastery_return) {
      ++mastered;
    }
  }
  return 100.0 * mastered / static_cast<double>(config_.test_tasks.size());
}

KcVector DrlStudent::kc() {
  KcVector kc(static_cast<Eigen::Index>(config_.pretest_tasks.size()));
  const RewardRange range = reward_range();
  for (std::size_t i = 0; i < config_.pretest_tasks.size(); ++i) {
    kc[static_cast<Eigen::Index>(i)] = range.normalise(
        run_test(config_.pretest_tasks[i], episode_seed(test_seed_, 2'000'000 + i)));
  }
  return kc;
}

void DrlStudent::save(const std::filesystem::path& dir) const {
  std::filesystem::create_directories(dir);
  agent_.save(dir / "sac.pt");
  replay_.save(dir / "replay.bin");
  std::ofstream counters(dir / "counters.txt", std::ios::trunc);
  counters << steps_ << " " << episodes_ << " " << test_episodes_;
  for (const std::uint64_t word : action_rng_.save_state()) counters << " " << word;
  counters << "\n";
  if (!counters)
    throw InvalidArgument(fmt::format("cannot write {}", (dir / "counters.txt").string()));
}

void DrlStudent::save_networks(const std::filesystem::path& path) const {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  agent_.save(path);
}

void DrlStudent::load_networks(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) {
    throw InvalidArgument(
        fmt::format("{} does not exist (the networks to fine-tune)", path.string()));
  }
  agent_.load(path);
}

void DrlStudent::load(const std::filesystem::path& dir) {
  std::ifstream counters(dir / "counters.txt");
  long long steps = 0, episodes = 0, test_episodes = 0;
  std::array<std::uint64_t, 7> rng_words{};
  counters >> steps >> episodes >> test_episodes;
  for (std::uint64_t& word : rng_words) counters >> word;
  if (!counters) {
    throw InvalidArgument(fmt::format("{}: missing or corrupted counters.txt", dir.string()));
  }
  agent_.load(dir / "sac.pt");
  replay_.load(dir / "replay.bin");
  steps_ = steps;
  episodes_ = episodes;
  test_episodes_ = test_episodes;
  action_rng_.restore_state(rng_words);
}

}  // namespace metaacl
