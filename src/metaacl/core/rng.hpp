// Rng: a seeded, splittable pseudo-random generator (xoshiro256** seeded by splitmix64).
// Its distributions are written here, not taken from <random>, so that the same seed gives
// the same numbers with every compiler and standard library.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

namespace metaacl {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);

  // An independent generator for a named component (e.g. "teacher"), derived from this
  // generator's seed only: splitting never advances this generator.
  Rng split(std::string_view component) const;
  Rng split(std::uint64_t stream) const;

  std::uint64_t next_u64();
  double uniform();                         // [0, 1), 53 random bits
  double uniform(double low, double high);  // [low, high)
  double normal();                          // standard normal (Marsaglia polar method)
  std::uint64_t below(std::uint64_t n);     // uniform integer in [0, n), n > 0, unbiased
  bool bernoulli(double p) { return uniform() < p; }

  std::uint64_t seed() const { return seed_; }

  // The whole generator state as 7 words (seed, xoshiro state, spare normal), for checkpoints:
  // restoring it continues the exact same stream.
  std::array<std::uint64_t, 7> save_state() const;
  void restore_state(const std::array<std::uint64_t, 7>& words);

 private:
  std::uint64_t seed_;
  std::uint64_t state_[4];
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

// Fisher-Yates shuffle with this library's generator (std::shuffle's order is not portable).
template <class T>
void shuffle(std::vector<T>& values, Rng& rng) {
  for (std::size_t i = 0; i + 1 < values.size(); ++i) {
    std::swap(values[i], values[i + rng.below(values.size() - i)]);
  }
}

// splitmix64 finaliser: a good 64-bit mix, used to derive seeds.
std::uint64_t mix64(std::uint64_t x);

}  // namespace metaacl
