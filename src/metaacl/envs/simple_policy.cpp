#include "metaacl/envs/simple_policy.hpp"

#include <fmt/format.h>

#include "metaacl/core/error.hpp"

namespace metaacl {

SimplePolicy parse_simple_policy(const std::string& text) {
  if (text == "random") return SimplePolicy::kRandom;
  if (text == "zero") return SimplePolicy::kZero;
  throw InvalidArgument(fmt::format("policy '{}': expected random or zero", text));
}

std::uint64_t episode_seed(std::uint64_t seed, std::uint64_t index) {
  return Rng(seed).split(index).next_u64();
}

}  // namespace metaacl
