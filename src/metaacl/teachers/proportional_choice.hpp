// Proportional choice: index i with probability v_i / Σ v (negative values count as 0);
// uniform when all are 0. ALP-GMM and AGAIN choose Gaussians this way, by their mean ALP (LP).
// The rule: with W_i = Σ_{j<=i} max(v_j, 0) and u uniform in [0, 1), the first i with
// u·W_last < W_i. CumulativeWeights keeps the W_i of a list that changes rarely (IN's niches,
// thousands of them in a pool), so that a choice costs a binary search instead of two passes.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "metaacl/core/rng.hpp"

namespace metaacl {

class CumulativeWeights {
 public:
  void assign(std::span<const double> values);
  void push_back(double value);
  // Keeps the first `count` values (count <= size()).
  void truncate(std::size_t count);
  std::size_t size() const { return sums_.size(); }
  double total() const { return sums_.empty() ? 0.0 : sums_.back(); }

  // Chooses among the kept values followed by `more` (which are not kept); the index counts
  // the kept values first. One draw of `rng`. Requires size() + more.size() > 0.
  int choose(Rng& rng, std::span<const double> more = {}) const;

 private:
  std::vector<double> sums_;  // W_i
};

inline int proportional_choice(std::span<const double> values, Rng& rng) {
  return CumulativeWeights().choose(rng, values);
}

}  // namespace metaacl
