#include "metaacl/gmm/vector_exp.hpp"

// Built with -fno-trapping-math (src/metaacl/CMakeLists.txt): without it GCC keeps the selects
// below as branches and does not vectorise the loop.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>

namespace metaacl::gmm {

void exp_array(const double* in, double* out, Eigen::Index n) {
  // exp(x) = 2^m · exp(r), m = round(x / ln 2), r = x − m ln 2 (|r| ≤ ln2 / 2, Cody-Waite split),
  // exp(r) by its Taylor series to degree 12 (truncation error < 2e-16), 2^m built in the exponent bits.
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2High = 6.93145751953125e-1;
  constexpr double kLn2Low = 1.42860682030941723212e-6;
  constexpr double kRoundMagic = 6755399441055744.0;  // 1.5 · 2^52: adding it rounds to an integer
  const std::int64_t magic_bits = std::bit_cast<std::int64_t>(kRoundMagic);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = in[i];
    const double clamped = std::min(std::max(x, -708.0), 709.0);  // NaN passes through
    const double shifted = clamped * kLog2e + kRoundMagic;
    const double m = shifted - kRoundMagic;
    const double r = (clamped - m * kLn2High) - m * kLn2Low;
    double p = 1.0 / 479001600.0;  // 1/12!
    p = p * r + 1.0 / 39916800.0;
    p = p * r + 1.0 / 3628800.0;
    p = p * r + 1.0 / 362880.0;
    p = p * r + 1.0 / 40320.0;
    p = p * r + 1.0 / 5040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    const std::int64_t exponent = std::bit_cast<std::int64_t>(shifted) - magic_bits;  // m as an integer
    const double scale = std::bit_cast<double>((exponent + 1023) << 52);
    const double result = x < -708.0 ? 0.0 : p * scale;
    out[i] = x > 709.0 ? std::numeric_limits<double>::infinity() : result;
  }
}

}  // namespace metaacl::gmm
