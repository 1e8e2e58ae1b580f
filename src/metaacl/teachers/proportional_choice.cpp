#include "metaacl/teachers/proportional_choice.hpp"

#include <algorithm>

#include "metaacl/core/check.hpp"

namespace metaacl {

void CumulativeWeights::assign(std::span<const double> values) {
  sums_.clear();
  for (double v : values) push_back(v);
}

void CumulativeWeights::push_back(double value) { sums_.push_back(total() + std::max(value, 0.0)); }

void CumulativeWeights::truncate(std::size_t count) {
  METAACL_CHECK(count <= sums_.size(), "cumulative weights: truncate beyond the end");
  sums_.resize(count);
}

int CumulativeWeights::choose(Rng& rng, std::span<const double> more) const {
  const std::size_t count = sums_.size() + more.size();
  METAACL_CHECK(count > 0, "proportional choice over an empty set");
  const double kept_total = total();
  double grand_total = kept_total;
  for (double v : more) grand_total += std::max(v, 0.0);
  if (!(grand_total > 0.0)) return static_cast<int>(rng.below(count));
  const double target = rng.uniform() * grand_total;
  if (target < kept_total)
    return static_cast<int>(std::upper_bound(sums_.begin(), sums_.end(), target) - sums_.begin());
  double sum = kept_total;
  int last_positive = -1;
  for (std::size_t i = 0; i < more.size(); ++i) {
    const double v = std::max(more[i], 0.0);
    if (v <= 0.0) continue;
    sum += v;
    last_positive = static_cast<int>(sums_.size() + i);
    if (target < sum) return last_positive;
  }
  // Rounding at the top end: the last value with a positive weight (a kept one when none of
  // `more` has one).
  if (last_positive >= 0) return last_positive;
  return static_cast<int>(std::lower_bound(sums_.begin(), sums_.end(), kept_total) - sums_.begin());
}

}  // namespace metaacl
