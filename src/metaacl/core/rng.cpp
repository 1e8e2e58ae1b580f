#include "metaacl/core/rng.hpp"

#include <cmath>
#include <cstring>

namespace metaacl {
namespace {

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

std::uint64_t hash_name(std::string_view name) {  // FNV-1a, 64 bit
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : name) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

Rng::Rng(std::uint64_t seed) : seed_(seed) {
  // The state is four consecutive outputs of splitmix64 started at the seed.
  std::uint64_t counter = seed;
  for (auto& word : state_) {
    word = mix64(counter);
    counter += 0x9E3779B97F4A7C15ULL;
  }
}

Rng Rng::split(std::string_view component) const { return split(hash_name(component)); }

Rng Rng::split(std::uint64_t stream) const { return Rng(mix64(seed_ ^ mix64(stream + 1))); }

std::uint64_t Rng::next_u64() {
  const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
  const std::uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotl(state_[3], 45);
  return result;
}

double Rng::uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double Rng::uniform(double low, double high) { return low + (high - low) * uniform(); }

double Rng::normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_normal_ = v * factor;
  has_spare_normal_ = true;
  return u * factor;
}

std::uint64_t Rng::below(std::uint64_t n) {
  // Lemire's nearly-divisionless method with rejection: exactly uniform.
  __uint128_t product = static_cast<__uint128_t>(next_u64()) * n;
  auto low = static_cast<std::uint64_t>(product);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      product = static_cast<__uint128_t>(next_u64()) * n;
      low = static_cast<std::uint64_t>(product);
    }
  }
  return static_cast<std::uint64_t>(product >> 64);
}

std::array<std::uint64_t, 7> Rng::save_state() const {
  std::uint64_t spare = 0;
  std::memcpy(&spare, &spare_normal_, sizeof(spare));
  return {
      seed_, state_[0], state_[1], state_[2], state_[3], spare, has_spare_normal_ ? 1ULL : 0ULL};
}

void Rng::restore_state(const std::array<std::uint64_t, 7>& words) {
  seed_ = words[0];
  for (int i = 0; i < 4; ++i) state_[i] = words[1 + i];
  std::memcpy(&spare_normal_, &words[5], sizeof(spare_normal_));
  has_spare_normal_ = words[6] != 0;
}

}  // namespace metaacl
