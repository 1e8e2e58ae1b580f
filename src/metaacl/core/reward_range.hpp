// RewardRange: an environment's episodic-return range, mapped linearly onto [0, 1] (and
// clipped) before teachers see a reward: [-150, 350] for the Box2D worlds, [0, 1] for the toy env.
#pragma once

#include <algorithm>

namespace metaacl {

struct RewardRange {
  double low = 0.0;
  double high = 1.0;
  double normalise(double reward) const {
    return std::clamp((reward - low) / (high - low), 0.0, 1.0);
  }
};

}  // namespace metaacl
