#include "metaacl/gmm/lanes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "metaacl/gmm/kernel_choice.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // see lanes.hpp

namespace metaacl::gmm::lanes {
namespace {

enum class Function { kExp, kLog };

// The function applied to every value, kSize<V> at a time (padded with 1).
template <class V>
[[gnu::always_inline]] inline std::vector<double> apply_with(Function function,
                                                             std::vector<double> values) {
  values.resize((values.size() + kWidth - 1) / kWidth * kWidth, 1.0);
  for (std::size_t i = 0; i < values.size(); i += kSize<V>) {
    const V x = load<V>(values.data() + i);
    store(values.data() + i, function == Function::kExp ? exp(x) : log(x));
  }
  return values;
}

std::vector<double> apply(Function function, std::vector<double> values) {
  return apply_with<Doubles4>(function, std::move(values));
}

#if defined(__x86_64__)
[[METAACL_AVX512_TARGET]] std::vector<double> apply_avx512(Function function,
                                                           std::vector<double> values) {
  return apply_with<Doubles8>(function, std::move(values));
}

TEST(LanesTest, Avx512GivesTheSameBits) {
  if (!widest_is_avx512()) GTEST_SKIP() << "this CPU has no AVX-512";
  std::vector<double> in;
  for (double x = -750.0; x < 709.0; x += 0.0371) in.push_back(x);
  EXPECT_EQ(apply(Function::kExp, in), apply_avx512(Function::kExp, in));
  for (double& x : in) x = std::abs(x) + 1e-3;
  EXPECT_EQ(apply(Function::kLog, in), apply_avx512(Function::kLog, in));
}
#endif

double worst_relative_error(const std::vector<double>& in, const std::vector<double>& out,
                            double (*reference)(double)) {
  double worst = 0.0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const double expected = reference(in[i]);
    worst = std::max(worst, std::abs(out[i] - expected) / std::max(std::abs(expected), 1e-300));
  }
  return worst;
}

TEST(LanesTest, ExpMatchesStdExpToRounding) {
  std::vector<double> in;
  for (double x = -707.9; x < 709.0; x += 0.0137) in.push_back(x);
  for (double x = -1.0; x <= 1.0; x += 1e-4) in.push_back(x);
  const auto out = apply(Function::kExp, in);
  EXPECT_LT(worst_relative_error(in, out, std::exp), 1e-15);
}

TEST(LanesTest, ExpEdgeValues) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto out = apply(Function::kExp, {0.0, -800.0, -inf, NAN, -708.5});
  EXPECT_EQ(out[0], 1.0);
  EXPECT_EQ(out[1], 0.0);
  EXPECT_EQ(out[2], 0.0);
  EXPECT_TRUE(std::isnan(out[3]));
  EXPECT_EQ(out[4], 0.0);
}

TEST(LanesTest, LogMatchesStdLogToRounding) {
  std::vector<double> in;
  for (double x = 1.0; x < 11.0; x += 1.3e-4) in.push_back(x);  // the kernels' range: [1, k]
  for (double x = 1e-300; x < 1e300; x *= 1.37) in.push_back(x);
  for (double x = 0.5; x < 2.0; x += 1e-5) in.push_back(x);  // around the √2 switch and 1
  const auto out = apply(Function::kLog, in);
  // Relative where log x is away from 0, absolute (in units of x's rounding) near x = 1.
  double worst = 0.0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const double expected = std::log(in[i]);
    worst = std::max(worst, std::abs(out[i] - expected) / std::max(std::abs(expected), 1e-16));
  }
  EXPECT_LT(worst, 5e-16);
  EXPECT_EQ(out[0], 0.0);  // log 1
}

TEST(LanesTest, LogOfNanIsNan) {
  const auto out = apply(Function::kLog, {NAN, 2.0});
  EXPECT_TRUE(std::isnan(out[0]));
  EXPECT_NEAR(out[1], std::log(2.0), 1e-16);
}

TEST(LanesTest, SumAndRangeMask) {
  std::vector<double> values = {1e16, 1.0, -1e16, 1.0, 2.0, 3.0, 4.0, 5.0};
  // ((1e16 + 1) + (−1e16 + 1)) + ((2 + 3) + (4 + 5)): the fixed order, not a sorted one.
  EXPECT_EQ(sum(values.data()), 14.0);
  const Doubles4 mask = in_range<Doubles4>(6, 8);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(mask[i], i < 2 ? 1.0 : 0.0);
}

}  // namespace
}  // namespace metaacl::gmm::lanes
