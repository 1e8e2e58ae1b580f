// Simple open-loop policies for inspecting environments: uniform random actions in [-1, 1]
// or all zeros (the motors go limp).
#pragma once

#include <string>
#include <vector>

#include "metaacl/core/rng.hpp"

namespace metaacl {

enum class SimplePolicy { kRandom, kZero };

SimplePolicy parse_simple_policy(const std::string& text);  // "random" | "zero"

inline void fill_action(SimplePolicy policy, Rng& rng, std::vector<float>& action) {
  for (float& a : action) {
    a = policy == SimplePolicy::kRandom ? static_cast<float>(rng.uniform(-1.0, 1.0)) : 0.0f;
  }
}

// The seed of episode `index` of a series started from `seed`.
std::uint64_t episode_seed(std::uint64_t seed, std::uint64_t index);

}  // namespace metaacl
