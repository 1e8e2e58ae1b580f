#include "metaacl/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace metaacl {
namespace {

std::vector<std::uint64_t> draws(Rng rng, int n) {
  std::vector<std::uint64_t> out;
  for (int i = 0; i < n; ++i) out.push_back(rng.next_u64());
  return out;
}

TEST(Rng, TheSameSeedGivesTheSameStreamAndAnotherSeedAnother) {
  EXPECT_EQ(draws(Rng(42), 100), draws(Rng(42), 100));
  EXPECT_NE(draws(Rng(42), 100), draws(Rng(43), 100));
}

TEST(Rng, SplitIsAPureFunctionOfTheSeedAndName) {
  Rng parent(7);
  const auto before = draws(parent.split("teacher"), 20);
  parent.next_u64();  // advancing the parent does not move its children
  EXPECT_EQ(draws(parent.split("teacher"), 20), before);
  EXPECT_NE(draws(parent.split("student"), 20), before);
  EXPECT_NE(draws(parent.split(std::uint64_t{1}), 20), draws(parent.split(std::uint64_t{2}), 20));
  EXPECT_NE(parent.split("teacher").seed(), parent.seed());
  // Children of different parents differ under the same name.
  EXPECT_NE(Rng(7).split("a").seed(), Rng(8).split("a").seed());
}

TEST(Rng, SavedStateContinuesTheExactStreamIncludingTheSpareNormal) {
  Rng rng(99);
  rng.normal();  // the polar method leaves a spare normal behind
  const auto state = rng.save_state();
  std::vector<double> expected;
  for (int i = 0; i < 50; ++i) expected.push_back(i % 2 ? rng.normal() : rng.uniform());
  Rng restored(0);
  restored.restore_state(state);
  EXPECT_EQ(restored.seed(), 99u);
  for (int i = 0; i < 50; ++i)
    EXPECT_EQ(i % 2 ? restored.normal() : restored.uniform(), expected[i]) << i;
}

TEST(Rng, DistributionsHaveTheirMomentsAndRanges) {
  Rng rng(3);
  const int n = 200000;
  double sum = 0, sum_sq = 0, normal_sum = 0, normal_sq = 0;
  std::vector<int> counts(7, 0);
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform(2.0, 5.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 5.0);
    sum += u;
    sum_sq += u * u;
    const double z = rng.normal();
    normal_sum += z;
    normal_sq += z * z;
    ++counts[rng.below(7)];
  }
  EXPECT_NEAR(sum / n, 3.5, 0.01);
  EXPECT_NEAR(sum_sq / n - (sum / n) * (sum / n), 0.75, 0.01);  // (5 - 2)² / 12
  EXPECT_NEAR(normal_sum / n, 0.0, 0.01);
  EXPECT_NEAR(normal_sq / n, 1.0, 0.01);
  for (int c : counts) EXPECT_NEAR(c, n / 7.0, 5 * std::sqrt(n / 7.0));
}

TEST(Rng, ShuffleIsAPermutationFixedByTheSeed) {
  std::vector<int> a(50), b(50);
  for (int i = 0; i < 50; ++i) a[i] = b[i] = i;
  Rng ra(5), rb(5);
  shuffle(a, ra);
  shuffle(b, rb);
  EXPECT_EQ(a, b);
  EXPECT_EQ(std::set<int>(a.begin(), a.end()).size(), 50u);
  std::vector<int> sorted(50);
  for (int i = 0; i < 50; ++i) sorted[i] = i;
  EXPECT_NE(a, sorted);
}

}  // namespace
}  // namespace metaacl
