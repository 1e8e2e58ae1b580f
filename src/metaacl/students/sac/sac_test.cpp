#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "metaacl/core/error.hpp"
#include "metaacl/students/sac/replay_buffer.hpp"
#include "metaacl/students/sac/sac_agent.hpp"

namespace metaacl {
namespace {

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("metaacl_sac_test_" + name);
}

TEST(ReplayBuffer, KeepsTheLastTransitionsAndSamplesStoredRows) {
  ReplayBuffer buffer(2, 1, 3);
  for (int i = 0; i < 5; ++i) {
    const float f = static_cast<float>(i);
    const std::vector<float> obs = {f, 10 * f}, act = {-f}, next = {f + 1, 10 * f + 1};
    buffer.add(obs, act, 100 * f, next, i == 4);
  }
  EXPECT_EQ(buffer.size(), 3);  // transitions 2, 3, 4 remain
  Rng rng(1);
  TransitionBatch batch;
  buffer.sample(200, rng, batch);
  std::set<int> seen;
  for (int i = 0; i < batch.size; ++i) {
    const float f = batch.observations[2 * i];
    seen.insert(static_cast<int>(f));
    EXPECT_EQ(batch.observations[2 * i + 1], 10 * f);
    EXPECT_EQ(batch.actions[i], -f);
    EXPECT_EQ(batch.rewards[i], 100 * f);
    EXPECT_EQ(batch.next_observations[2 * i], f + 1);
    EXPECT_EQ(batch.dones[i], f == 4 ? 1.0f : 0.0f);
  }
  EXPECT_EQ(seen, (std::set<int>{2, 3, 4}));
}

TEST(ReplayBuffer, SavesLoadsAndRejectsForeignFiles) {
  ReplayBuffer buffer(2, 1, 4);
  for (int i = 0; i < 6; ++i) {
    const std::vector<float> obs = {1.0f * i, 2.0f}, act = {0.5f}, next = {3.0f, 4.0f};
    buffer.add(obs, act, 1.0f * i, next, false);
  }
  const auto path = temp_path("replay.bin");
  buffer.save(path);
  ReplayBuffer loaded(2, 1, 4);
  loaded.load(path);
  EXPECT_EQ(loaded.size(), 4);
  Rng a(3), b(3);
  TransitionBatch x, y;
  buffer.sample(50, a, x);
  loaded.sample(50, b, y);
  EXPECT_EQ(x.observations, y.observations);
  EXPECT_EQ(x.rewards, y.rewards);
  ReplayBuffer other_shape(3, 1, 4);
  EXPECT_THROW(other_shape.load(path), InvalidArgument);
  std::ofstream(path, std::ios::trunc) << "not a buffer";
  EXPECT_THROW(loaded.load(path), InvalidArgument);
  std::filesystem::remove(path);
}

SacConfig small_config() {
  SacConfig config;
  config.hidden_sizes = {32, 32};
  config.batch_size = 64;
  return config;
}

TEST(SacAgent, ActionsAreSquashedAndDeterministicModeRepeats) {
  SacAgent agent(3, 2, small_config(), 1);
  const std::vector<float> obs = {0.3f, -1.0f, 2.0f};
  std::vector<float> first(2), second(2), noisy(2);
  agent.act(obs, true, first);
  agent.act(obs, true, second);
  EXPECT_EQ(first, second);
  bool differs = false;
  for (int i = 0; i < 20; ++i) {
    agent.act(obs, false, noisy);
    for (const float a : noisy) {
      EXPECT_GE(a, -1.0f);
      EXPECT_LE(a, 1.0f);
    }
    differs = differs || noisy != first;
  }
  EXPECT_TRUE(differs);
}

// A one-step problem: r = −(a − 0.5)², terminal. The policy gradient reaches π only through
// Q1(s, ã); if it did not (or if L_π leaked into Q1), μ would not move to 0.5.
TEST(SacAgent, LearnsTheBestActionOfAOneStepProblem) {
  SacConfig config = small_config();
  SacAgent agent(1, 1, config, 4);
  ReplayBuffer replay(1, 1, 10000);
  Rng rng(2);
  const std::vector<float> obs = {1.0f};
  std::vector<float> action(1);
  TransitionBatch batch;
  for (int step = 0; step < 1500; ++step) {
    if (step < 500) {
      action[0] = static_cast<float>(rng.uniform(-1, 1));
    } else {
      agent.act(obs, false, action);
    }
    const float reward = -(action[0] - 0.5f) * (action[0] - 0.5f);
    replay.add(obs, action, reward, obs, true);
    if (step >= 100) {
      replay.sample(config.batch_size, rng, batch);
      const SacLosses losses = agent.update(batch);
      ASSERT_TRUE(std::isfinite(losses.q1) && std::isfinite(losses.policy));
    }
  }
  agent.act(obs, true, action);
  EXPECT_NEAR(action[0], 0.5f, 0.1f);
  EXPECT_EQ(agent.updates(), 1400);
}

TEST(SacAgent, SavesAndLoadsNetworksAndOptimisers) {
  SacConfig config = small_config();
  SacAgent agent(2, 1, config, 6);
  ReplayBuffer replay(2, 1, 100);
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const std::vector<float> obs = {static_cast<float>(rng.normal()), 1.0f}, act = {0.1f};
    replay.add(obs, act, static_cast<float>(rng.normal()), obs, false);
  }
  TransitionBatch batch;
  replay.sample(64, rng, batch);
  for (int i = 0; i < 5; ++i) agent.update(batch);
  const auto path = temp_path("agent.pt");
  agent.save(path);

  SacAgent restored(2, 1, config, 99);
  restored.load(path);
  EXPECT_EQ(restored.updates(), 5);
  const std::vector<float> obs = {0.7f, -0.2f};
  std::vector<float> a(1), b(1);
  agent.act(obs, true, a);
  restored.act(obs, true, b);
  EXPECT_EQ(a, b);
  // The optimisers' moments came along: the next update is identical too.
  const SacLosses next_a = agent.update(batch), next_b = restored.update(batch);
  EXPECT_DOUBLE_EQ(next_a.value, next_b.value);
  EXPECT_DOUBLE_EQ(next_a.q1, next_b.q1);
  agent.act(obs, true, a);
  restored.act(obs, true, b);
  EXPECT_EQ(a, b);

  SacAgent other(3, 1, config, 1);
  EXPECT_THROW(other.load(path), InvalidArgument);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace metaacl
