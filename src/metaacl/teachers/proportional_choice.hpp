// Proportional choice: index i with probability v_i / Σ v (negative values count as 0);
// uniform when all are 0. ALP-GMM and AGAIN choose Gaussians this way, by their mean ALP.
#pragma once

#include <vector>

#include "metaacl/core/rng.hpp"

namespace metaacl {

int proportional_choice(const std::vector<double>& values, Rng& rng);

}  // namespace metaacl
