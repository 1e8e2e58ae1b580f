#include "metaacl/teachers/alp.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "metaacl/core/error.hpp"
#include "metaacl/core/rng.hpp"
#include "metaacl/teachers/growing_kd_tree.hpp"

namespace metaacl {
namespace {

Task task2(double x, double y) {
  Task t(2);
  t << x, y;
  return t;
}

TEST(AlpTest, HandMadeSequence) {
  AlpComputer alp(2);
  // The first 6 tasks get ALP 0 whatever their neighbours (reference: "more than 5 entries").
  EXPECT_EQ(alp.add(task2(0, 0), 0.0), 0.0);
  EXPECT_EQ(alp.add(task2(1, 0), 0.2), 0.0);
  EXPECT_EQ(alp.add(task2(0, 1), 0.4), 0.0);
  EXPECT_EQ(alp.add(task2(1, 1), 0.6), 0.0);
  EXPECT_EQ(alp.add(task2(0.5, 0.5), 0.1), 0.0);
  EXPECT_EQ(alp.add(task2(0, 0), 0.3), 0.0);  // #5, a repeat of #0
  // #6: nearest is (0,0), whose latest occurrence (#5) had reward 0.3.
  EXPECT_DOUBLE_EQ(alp.add(task2(0.1, 0), 0.9), 0.6);
  // #7: (0,1), (1,1) and (0.5,0.5) are all at distance 0.5: the most recent (#4, r = 0.1) counts.
  EXPECT_DOUBLE_EQ(alp.add(task2(0.5, 1.0), 0.7), 0.6);
  // #8, #9: exact repeats compare with the latest copy.
  EXPECT_DOUBLE_EQ(alp.add(task2(0, 0), 0.35), 0.05);
  EXPECT_DOUBLE_EQ(alp.add(task2(0, 0), 0.45), 0.1);
  // #10: (1,0), (1,1) and (0.5,0.5) tie at 0.5; #4 is the most recent of them.
  EXPECT_EQ(alp.nearest(task2(1, 0.5)), 4);
  EXPECT_DOUBLE_EQ(alp.add(task2(1, 0.5), 0.0), 0.1);
  EXPECT_EQ(alp.size(), 11u);
  EXPECT_EQ(alp.nearest(task2(0.01, 0.0)), 9);  // (0,0) was last seen at #9
}

TEST(AlpTest, MinHistoryIsConfigurable) {
  AlpComputer alp(1, 1);
  Task t(1);
  t << 0.5;
  EXPECT_EQ(alp.add(t, 0.2), 0.0);  // nothing to compare with
  EXPECT_DOUBLE_EQ(alp.add(t, 0.7), 0.5);
}

TEST(AlpTest, RejectsBadInput) {
  AlpComputer alp(2);
  EXPECT_THROW(alp.add(task2(0, 0), std::nan("")), InvalidArgument);
  Task wrong(3);
  wrong << 0, 0, 0;
  EXPECT_THROW(alp.add(wrong, 0.0), InvalidArgument);
}

TEST(GrowingKdTreeTest, MatchesBruteForceOnClusteredPoints) {
  GrowingKdTree tree(3, 8);
  Rng rng(3);
  std::vector<std::size_t> priority;
  std::vector<double> coordinates;
  for (int i = 0; i < 3000; ++i) {
    // Points drift across the space, like a curriculum; every third lands on a grid (ties).
    double p[3];
    for (double& value : p) {
      value = 0.0003 * i + 0.05 * rng.normal();
      if (i % 3 == 0) value = std::round(value * 10.0) / 10.0;
    }
    tree.insert(p);
    priority.push_back(i);
    coordinates.insert(coordinates.end(), p, p + 3);
  }
  for (int q = 0; q < 500; ++q) {
    double query[3];
    for (double& value : query) value = rng.uniform(-0.2, 1.2);
    if (q % 2 == 0) query[0] = std::round(query[0] * 10.0) / 10.0;
    std::size_t best = 0;
    double best_dist = 1e300;
    for (std::size_t i = 0; i < priority.size(); ++i) {
      double dist = 0.0;
      for (int d = 0; d < 3; ++d)
        dist += (query[d] - coordinates[i * 3 + d]) * (query[d] - coordinates[i * 3 + d]);
      if (dist < best_dist || (dist == best_dist && priority[i] > priority[best])) {
        best = i;
        best_dist = dist;
      }
    }
    const auto found = tree.nearest(query, priority);
    EXPECT_EQ(found.id, best) << "query " << q;
    EXPECT_DOUBLE_EQ(found.squared_distance, best_dist);
  }
  EXPECT_LT(tree.TEST_depth(), 40);
}

TEST(GrowingKdTreeTest, StaysShallowUnderMonotoneDrift) {
  // Points arriving in order along a line would grow an unbalanced tree into a chain.
  GrowingKdTree tree(2, 16);
  const int n = 50000;
  for (int i = 0; i < n; ++i) {
    const double p[2] = {i / static_cast<double>(n), 0.5};
    tree.insert(p);
  }
  EXPECT_LE(tree.TEST_depth(), 40);  // ~log2(50000 / 16) = 12 when perfectly balanced
  std::vector<std::size_t> priority(n);
  const double query[2] = {0.73001, 0.4};
  EXPECT_EQ(tree.nearest(query, priority).id, 36500u);
}

}  // namespace
}  // namespace metaacl
