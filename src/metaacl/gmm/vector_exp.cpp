#include "metaacl/gmm/vector_exp.hpp"

// Built with -fno-trapping-math (src/metaacl/CMakeLists.txt): without it GCC keeps the selects
// below as branches and does not vectorise the loop.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>

namespace metaacl::gmm {

void exp_in_place(double* values, Eigen::Index n) {
  // exp(x) = 2^m · exp(r), m = round(x / ln 2), r = x − m ln 2 (|r| ≤ ln2 / 2, Cody-Waite split),
  // exp(r) by its Taylor series to degree 12 (truncation error < 2e-16), 2^m built in the exponent
  // bits.
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2High = 6.93145751953125e-1;
  constexpr double kLn2Low = 1.42860682030941723212e-6;
  constexpr double kRoundMagic = 6755399441055744.0;  // 1.5 · 2^52: adding it rounds to an integer
  const std::int64_t magic_bits = std::bit_cast<std::int64_t>(kRoundMagic);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = values[i];
    const double clamped = std::min(std::max(x, -708.0), 709.0);  // NaN passes through
    const double shifted = clamped * kLog2e + kRoundMagic;
    const double m = shifted - kRoundMagic;
    const double r = (clamped - m * kLn2High) - m * kLn2Low;
    // Σ_{j ≤ 12} r^j / j!, evaluated by Estrin's scheme (shorter dependency chains than Horner).
    const double r2 = r * r;
    const double r4 = r2 * r2;
    const double r8 = r4 * r4;
    const double c01 = 1.0 + r;
    const double c23 = 1.0 / 2.0 + r * (1.0 / 6.0);
    const double c45 = 1.0 / 24.0 + r * (1.0 / 120.0);
    const double c67 = 1.0 / 720.0 + r * (1.0 / 5040.0);
    const double c89 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
    const double c1011 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
    const double c0_3 = c01 + r2 * c23;
    const double c4_7 = c45 + r2 * c67;
    const double c8_11 = c89 + r2 * c1011;
    const double c8_12 = c8_11 + r4 * (1.0 / 479001600.0);
    const double p = (c0_3 + r4 * c4_7) + r8 * c8_12;
    const std::int64_t exponent =
        std::bit_cast<std::int64_t>(shifted) - magic_bits;  // m as an integer
    const double scale = std::bit_cast<double>((exponent + 1023) << 52);
    const double result = x < -708.0 ? 0.0 : p * scale;
    values[i] = x > 709.0 ? std::numeric_limits<double>::infinity() : result;
  }
}

}  // namespace metaacl::gmm
