#include "metaacl/teachers/linear_assignment.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include "metaacl/core/error.hpp"

namespace metaacl {
namespace {

// Rows n <= columns m: each row gets a column. u, v: the dual potentials (u_i + v_j <= C_ij,
// equality on the assigned pairs); each row enters by one Dijkstra-like search for the
// cheapest augmenting path in the reduced costs C_ij − u_i − v_j.
std::vector<int> assign_rows(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows());
  const int m = static_cast<int>(c.cols());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // 1-based as the method is usually written: column 0 is the root of the search.
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> row_of(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    row_of[0] = i;
    int j0 = 0;
    std::vector<double> min_reduced(m + 1, kInf);
    std::vector<char> used(m + 1, 0);
    do {
      used[j0] = 1;
      const int i0 = row_of[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double reduced = c(i0 - 1, j - 1) - u[i0] - v[j];
        if (reduced < min_reduced[j]) {
          min_reduced[j] = reduced;
          way[j] = j0;
        }
        if (min_reduced[j] < delta) {
          delta = min_reduced[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          min_reduced[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[j0] != 0);
    do {  // augment along the path back to the root
      const int j1 = way[j0];
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col_of(n, -1);
  for (int j = 1; j <= m; ++j) {
    if (row_of[j] != 0) col_of[row_of[j] - 1] = j - 1;
  }
  return col_of;
}

}  // namespace

LinearAssignment linear_sum_assignment(const Eigen::MatrixXd& cost) {
  if (!cost.allFinite()) throw InvalidArgument("linear_sum_assignment: every cost must be finite");
  LinearAssignment a;
  if (cost.size() == 0) return a;
  if (cost.rows() <= cost.cols()) {
    const std::vector<int> col_of = assign_rows(cost);
    a.rows.resize(col_of.size());
    std::iota(a.rows.begin(), a.rows.end(), 0);
    a.cols = col_of;
  } else {
    // More rows than columns: assign every column a row of the transpose, then list the pairs
    // by row, as scipy does.
    const std::vector<int> row_of = assign_rows(cost.transpose());
    std::vector<int> order(row_of.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int x, int y) { return row_of[x] < row_of[y]; });
    for (int j : order) {
      a.rows.push_back(row_of[j]);
      a.cols.push_back(j);
    }
  }
  for (std::size_t k = 0; k < a.rows.size(); ++k) a.cost += cost(a.rows[k], a.cols[k]);
  return a;
}

}  // namespace metaacl
