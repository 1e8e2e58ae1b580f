#include "metaacl/teachers/proportional_choice.hpp"

#include <algorithm>

#include "metaacl/core/check.hpp"

namespace metaacl {

int proportional_choice(const std::vector<double>& values, Rng& rng) {
  METAACL_CHECK(!values.empty(), "proportional choice over an empty set");
  double total = 0.0;
  for (double v : values) total += std::max(v, 0.0);
  if (!(total > 0.0)) return static_cast<int>(rng.below(values.size()));
  double target = rng.uniform() * total;
  int last_positive = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = std::max(values[i], 0.0);
    if (v <= 0.0) continue;
    last_positive = static_cast<int>(i);
    if (target < v) return last_positive;
    target -= v;
  }
  return last_positive;  // rounding at the top end
}

}  // namespace metaacl
