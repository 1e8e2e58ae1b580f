// A synthetic 250 × 3 ALP-GMM window, built from splitmix64 and Box-Muller so that
// bench/reference/gmm_select.py (scikit-learn's side) builds exactly the same points.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace metaacl::bench {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next_u64() {
    state_ += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next_u64() >> 11) * (1.0 / 9007199254740992.0); }
  double normal() {  // Box-Muller, one value per call, as the script does
    const double u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t state_;
};

// D × n (one column per point): 10% uniform tasks with zero ALP, the rest in three niches.
inline Eigen::MatrixXd make_reference_window(std::uint64_t seed = 12345, int n = 250) {
  SplitMix64 rng(seed);
  const double centres[3][3] = {{0.12, 0.10, 0.05}, {0.30, 0.22, 0.02}, {0.55, 0.15, 0.01}};
  const double sd_task = 0.04, sd_alp = 0.02;
  Eigen::MatrixXd points(3, n);
  const int n_uniform = n / 10;
  int column = 0;
  for (int i = 0; i < n_uniform; ++i, ++column) {
    const double x = rng.uniform();
    const double y = rng.uniform();
    points.col(column) << x, y, 0.0;
  }
  for (int i = 0; i < n - n_uniform; ++i, ++column) {
    const auto& c = centres[i % 3];
    const double x = std::clamp(c[0] + sd_task * rng.normal(), 0.0, 1.0);
    const double y = std::clamp(c[1] + sd_task * rng.normal(), 0.0, 1.0);
    const double a = std::abs(c[2] + sd_alp * rng.normal());
    points.col(column) << x, y, a;
  }
  return points;
}

}  // namespace metaacl::bench
