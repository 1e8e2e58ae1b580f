// The linear sum assignment problem (what scipy.optimize.linear_sum_assignment solves, which
// CURROT calls): for an n × m cost matrix C, the min(n, m) pairs (row, column), each row and
// each column used at most once, of least total cost Σ C[row, column].
//   LinearAssignment a = linear_sum_assignment(cost);   // a.rows ascending, a.cols beside
// Exact: the shortest augmenting path method with row and column potentials (the Hungarian
// method as Jonker & Volgenant and Crouse 2016 write it), O(min(n,m)² · max(n,m)). With several
// optimal assignments it returns one of them, not necessarily scipy's.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace metaacl {

struct LinearAssignment {
  std::vector<int> rows;  // ascending; as many as min(n, m)
  std::vector<int> cols;  // cols[k] is the column of rows[k]
  double cost = 0.0;      // Σ C[rows[k], cols[k]]
};

// REQUIRES: every cost finite (InvalidArgument otherwise). An empty matrix gives no pair.
LinearAssignment linear_sum_assignment(const Eigen::MatrixXd& cost);

}  // namespace metaacl
