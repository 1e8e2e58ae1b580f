#include "metaacl/teachers/linear_assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>

#include "metaacl/core/error.hpp"
#include "metaacl/core/rng.hpp"

namespace metaacl {
namespace {

Eigen::MatrixXd random_costs(int n, int m, Rng& rng) {
  Eigen::MatrixXd c(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) c(i, j) = rng.uniform(-1.0, 5.0);
  }
  return c;
}

// The least cost over every injective map of the smaller side into the larger, by enumeration.
double brute_force_cost(const Eigen::MatrixXd& c) {
  const bool tall = c.rows() > c.cols();
  const Eigen::MatrixXd w = tall ? Eigen::MatrixXd(c.transpose()) : c;
  const int n = static_cast<int>(w.rows()), m = static_cast<int>(w.cols());
  std::vector<int> perm(m);
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {  // every permutation of the columns; its first n entries are the rows' columns
    double total = 0.0;
    for (int i = 0; i < n; ++i) total += w(i, perm[i]);
    best = std::min(best, total);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

void expect_valid(const LinearAssignment& a, const Eigen::MatrixXd& c) {
  const auto pairs = static_cast<std::size_t>(std::min(c.rows(), c.cols()));
  ASSERT_EQ(a.rows.size(), pairs);
  ASSERT_EQ(a.cols.size(), pairs);
  EXPECT_TRUE(std::is_sorted(a.rows.begin(), a.rows.end()));
  std::vector<int> rows = a.rows, cols = a.cols;
  std::sort(cols.begin(), cols.end());
  EXPECT_EQ(std::adjacent_find(rows.begin(), rows.end()), rows.end()) << "a row used twice";
  EXPECT_EQ(std::adjacent_find(cols.begin(), cols.end()), cols.end()) << "a column used twice";
  double total = 0.0;
  for (std::size_t k = 0; k < pairs; ++k) total += c(a.rows[k], a.cols[k]);
  EXPECT_DOUBLE_EQ(a.cost, total);
}

// Rule: the assignment is optimal: its cost is the brute-force least cost on random square,
// wide and tall cost matrices with up to 7 rows or columns, every row and column used once.
TEST(LinearAssignment, OptimalAgainstBruteForce) {
  Rng rng(11);
  int checked = 0;
  for (int n = 1; n <= 7; ++n) {
    for (int m = 1; m <= 7; ++m) {
      for (int trial = 0; trial < 6; ++trial) {
        const Eigen::MatrixXd c = random_costs(n, m, rng);
        const LinearAssignment a = linear_sum_assignment(c);
        expect_valid(a, c);
        EXPECT_NEAR(a.cost, brute_force_cost(c), 1e-12) << n << "x" << m << " trial " << trial;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 7 * 7 * 6);
}

// Rule: a tall matrix (more rows than columns) gives every column a row, listed by ascending
// row, as scipy lists them: here rows 1 and 3 are the only cheap ones.
TEST(LinearAssignment, TallMatrixListsChosenRowsAscending) {
  Eigen::MatrixXd c(4, 2);
  c << 9, 9,  //
      5, 1,   //
      9, 9,   //
      1, 5;
  const LinearAssignment a = linear_sum_assignment(c);
  EXPECT_EQ(a.rows, (std::vector<int>{1, 3}));
  EXPECT_EQ(a.cols, (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(a.cost, 2.0);
}

// Rule: the greedy choice is not what it returns: the row-wise cheapest column (row 0 → column
// 0) would force the other row onto its expensive column.
TEST(LinearAssignment, NotGreedy) {
  Eigen::MatrixXd c(2, 2);
  c << 1, 2,  //
      2, 100;
  const LinearAssignment a = linear_sum_assignment(c);
  EXPECT_EQ(a.cols, (std::vector<int>{1, 0}));
  EXPECT_DOUBLE_EQ(a.cost, 4.0);
}

// Rule: large problems (CURROT's 550 × 500) stay optimal: no 2-swap of two pairs, nor moving a
// pair to an unused row, lowers the cost.
TEST(LinearAssignment, LargeTallProblemHasNoImprovingSwap) {
  Rng rng(3);
  const Eigen::MatrixXd c = random_costs(120, 100, rng);
  const LinearAssignment a = linear_sum_assignment(c);
  expect_valid(a, c);
  std::vector<char> used(c.rows(), 0);
  for (int r : a.rows) used[r] = 1;
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    for (std::size_t l = k + 1; l < a.rows.size(); ++l) {
      const double now = c(a.rows[k], a.cols[k]) + c(a.rows[l], a.cols[l]);
      const double swapped = c(a.rows[k], a.cols[l]) + c(a.rows[l], a.cols[k]);
      EXPECT_GE(swapped, now - 1e-12);
    }
    for (int r = 0; r < c.rows(); ++r) {
      if (!used[r]) {
        EXPECT_GE(c(r, a.cols[k]), c(a.rows[k], a.cols[k]) - 1e-12);
      }
    }
  }
}

// Rule: a cost that is not finite is refused by name; an empty matrix has no pair.
TEST(LinearAssignment, RefusesNonFiniteCosts) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 2);
  c(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(linear_sum_assignment(c), InvalidArgument);
  EXPECT_TRUE(linear_sum_assignment(Eigen::MatrixXd(0, 3)).rows.empty());
}

}  // namespace
}  // namespace metaacl
