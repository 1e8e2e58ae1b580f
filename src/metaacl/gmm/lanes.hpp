// lanes: the vectors of doubles the GMM kernels compute with, written with GCC's vector
// extension, and the exp and log they need. A kernel is a template on the vector type V: the
// build's own target (x86-64-v3) runs it with vectors of 4 doubles (AVX2), a copy compiled for
// AVX-512 with vectors of 8 (where the CPU has it). The points come in blocks of kWidth = 8 either
// way and every sum over points keeps 8 lane-wise partial sums (lane i takes points i, i + 8, ...),
// added up in one fixed order at the end; every operation is lane by lane. So both give the
// same bits: a seed gives the same numbers whichever the CPU runs. Every function is always
// inlined, so it takes the instruction set of the kernel that calls it.
#pragma once

#include <bit>
#include <cstdint>
#include <limits>

// Vectors are passed by value between always-inlined functions only, so GCC's note that
// passing them changes the ABI without AVX-512 does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace metaacl::gmm::lanes {

inline constexpr int kWidth = 8;  // points per block, and lane-wise partial sums

using Doubles4 = double __attribute__((vector_size(4 * sizeof(double))));
using Doubles8 = double __attribute__((vector_size(8 * sizeof(double))));

// The attribute of a kernel's AVX-512 copy (called only where widest_is_avx512()).
#define METAACL_AVX512_TARGET gnu::target("avx512f,avx512dq,avx512vl,avx512bw")

template <class V>
inline constexpr int kSize = sizeof(V) / sizeof(double);

// The unsigned integer vector of V's shape (for the bit manipulations of exp and log).
template <class V>
struct Bits;
template <>
struct Bits<Doubles4> {
  using type = std::uint64_t __attribute__((vector_size(4 * sizeof(std::uint64_t))));
};
template <>
struct Bits<Doubles8> {
  using type = std::uint64_t __attribute__((vector_size(8 * sizeof(std::uint64_t))));
};

// V at any address aligned for a double. A vector of doubles may alias doubles but not other
// types (a memcpy would alias everything and make GCC reload every pointer after each store).
template <class V>
struct Unaligned;
template <>
struct Unaligned<Doubles4> {
  using type = double __attribute__((vector_size(4 * sizeof(double)), aligned(8)));
};
template <>
struct Unaligned<Doubles8> {
  using type = double __attribute__((vector_size(8 * sizeof(double)), aligned(8)));
};

// clang keeps a vector type's natural alignment whatever its typedef says (UBSan reports the
// access), so there the copies go through memcpy: clang builds only the fuzz targets here.
template <class V>
[[gnu::always_inline]] inline V load(const double* from) {
#if defined(__clang__)
  V value;
  __builtin_memcpy(&value, from, sizeof value);
  return value;
#else
  return *reinterpret_cast<const typename Unaligned<V>::type*>(from);
#endif
}

template <class V>
[[gnu::always_inline]] inline void store(double* to, V value) {
#if defined(__clang__)
  __builtin_memcpy(to, &value, sizeof value);
#else
  *reinterpret_cast<typename Unaligned<V>::type*>(to) = value;
#endif
}

template <class V>
[[gnu::always_inline]] inline V broadcast(double x) {
  return x - V{};  // x − 0 is x for every x, −0 included
}

template <class V>
[[gnu::always_inline]] inline V max(V a, V b) {
  return a > b ? a : b;
}

template <class V>
[[gnu::always_inline]] inline V min(V a, V b) {
  return a < b ? a : b;
}

// Lane i is 1 where first + i < end, else 0 (the padding lanes of the last block).
template <class V>
[[gnu::always_inline]] inline V in_range(std::int64_t first, std::int64_t end) {
  V offsets{};
  for (int i = 0; i < kSize<V>; ++i) offsets[i] = i;
  return offsets + static_cast<double>(first) < static_cast<double>(end) ? broadcast<V>(1.0)
                                                                         : broadcast<V>(0.0);
}

// Σ of 8 lane-wise partial sums as ((p0 + p1) + (p2 + p3)) + ((p4 + p5) + (p6 + p7)), in scalar
// code, so that no compiler reassociates it.
[[gnu::always_inline]] inline double sum(const double* p) {
  return ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
}

// 8 lane-wise partial sums kept as 8 / kSize<V> vectors; add(first, v) adds the values of the
// points first, first + 1, ... to their lanes.
template <class V>
struct PartialSums {
  static constexpr int kParts = kWidth / kSize<V>;
  V parts[kParts] = {};
  [[gnu::always_inline]] void add(std::int64_t first, V v) {
    parts[(first / kSize<V>) % kParts] += v;
  }
  [[gnu::always_inline]] double total() const {
    double lanes[kWidth];
    for (int p = 0; p < kParts; ++p) store(lanes + p * kSize<V>, parts[p]);
    return sum(lanes);
  }
};

// exp(x) for x ≤ 709 (the kernels exponentiate lp − max lp ≤ 0; larger x is not handled),
// relative error below 1e-15; 0 below −708 (subnormal or underflow), NaN stays NaN.
// exp(x) = 2^m · exp(r) with m = round(x / ln 2) and r = x − m ln 2 (|r| ≤ ln 2 / 2, a two-part
// ln 2), exp(r) by its Taylor series to degree 12 (truncation below 2e-16) and 2^m written into
// the exponent bits. FMAs only, no division.
template <class V>
[[gnu::always_inline]] inline V exp(V x) {
  using U = typename Bits<V>::type;
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2High = 6.93145751953125e-1;
  constexpr double kLn2Low = 1.42860682030941723212e-6;
  constexpr double kRoundMagic = 6755399441055744.0;  // 1.5 · 2^52: adding it rounds to an integer
  const V low = broadcast<V>(-708.0);
  const V clamped = x < low ? low : x;  // NaN passes through
  const V shifted = clamped * kLog2e + kRoundMagic;
  const V m = shifted - kRoundMagic;
  const V r = (clamped - m * kLn2High) - m * kLn2Low;
  // Σ_{j ≤ 12} r^j / j!, by Estrin's scheme (shorter dependency chains than Horner's).
  const V r2 = r * r;
  const V r4 = r2 * r2;
  const V r8 = r4 * r4;
  const V c01 = 1.0 + r;
  const V c23 = 1.0 / 2.0 + r * (1.0 / 6.0);
  const V c45 = 1.0 / 24.0 + r * (1.0 / 120.0);
  const V c67 = 1.0 / 720.0 + r * (1.0 / 5040.0);
  const V c89 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
  const V c1011 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
  const V c0_3 = c01 + r2 * c23;
  const V c4_7 = c45 + r2 * c67;
  const V c8_11 = c89 + r2 * c1011;
  const V c8_12 = c8_11 + r4 * (1.0 / 479001600.0);
  const V p = (c0_3 + r4 * c4_7) + r8 * c8_12;
  const U exponent = std::bit_cast<U>(shifted) - std::bit_cast<std::uint64_t>(kRoundMagic);  // m
  const V scale = std::bit_cast<V>((exponent + 1023) << 52);
  return x < low ? broadcast<V>(0.0) : p * scale;
}

// Splits positive normal x into x = f · 2^e with f ∈ [1, 2); returns f and adds e to `exponent`.
template <class V>
[[gnu::always_inline]] inline V split_exponent(V x, V& exponent) {
  using U = typename Bits<V>::type;
  constexpr std::uint64_t kMantissa = 0x000FFFFFFFFFFFFF;
  constexpr std::uint64_t kOne = 0x3FF0000000000000;       // the bits of 1.0
  constexpr std::uint64_t kTwoPow52 = 0x4330000000000000;  // the bits of 2^52
  const U bits = std::bit_cast<U>(x);
  // The biased exponent b as a double: the bits of 2^52 + b, minus 2^52 + 1023.
  exponent += std::bit_cast<V>((bits >> 52) | kTwoPow52) - (4503599627370496.0 + 1023.0);
  return std::bit_cast<V>((bits & kMantissa) | kOne);
}

// log(f · 2^e) for f ∈ [1, 2) (split_exponent's result) and whole e: log f = 2 atanh(t) after
// f ∈ [√½, √2), t = (f − 1)/(f + 1), |t| ≤ 0.1716, by its odd series to t^21 (truncation below
// 1e-17), plus e ln 2 with a two-part ln 2.
template <class V>
[[gnu::always_inline]] inline V log_of_split(V f, V e) {
  constexpr double kLn2High = 6.93145751953125e-1;
  constexpr double kLn2Low = 1.42860682030941723212e-6;
  const auto above = f > 1.4142135623730951;
  f = above ? f * 0.5 : f;
  e = above ? e + 1.0 : e;
  const V t = (f - 1.0) / (f + 1.0);
  const V t2 = t * t;
  V series = broadcast<V>(1.0 / 21.0);
  for (int j = 9; j >= 0; --j) series = series * t2 + 1.0 / (2 * j + 1);
  return e * kLn2High + (e * kLn2Low + 2.0 * t * series);
}

// log(x) for positive normal x, relative error below 5e-16; NaN stays NaN (0, subnormals,
// negatives and inf are not handled: the kernels take the log of sums of exponentials ≥ 1).
template <class V>
[[gnu::always_inline]] inline V log(V x) {
  V e = broadcast<V>(0.0);
  const V f = split_exponent(x, e);
  return x == x ? log_of_split(f, e) : x;
}

}  // namespace metaacl::gmm::lanes

#pragma GCC diagnostic pop
