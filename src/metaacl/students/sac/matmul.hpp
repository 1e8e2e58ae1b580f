// Matmul: one matrix product of a fixed shape through oneDNN, Y = A·B (+ b) (ReLU) (+ Y), every
// matrix row-major, A and B in fp32 or bfloat16, the sums in fp32. Built once per shape (a
// oneDNN primitive takes ~0.1 ms to create), then run on any buffers of that shape.
//   Matmul layer({.m = 250, .k = 400, .n = 300, .transpose_b = true, .bias = true,
//                 .relu = true});
//   layer.run(x, w, b, y);  // y = ReLU(x·Wᵀ + b): x [250 × 400], W [300 × 400], y [250 × 300]
// Not thread-safe: one Matmul runs one product at a time. oneDNN splits a product over the
// OpenMP threads that libtorch sets (sac.threads).
#pragma once

#include <cstdint>
#include <memory>

namespace metaacl {

enum class ElementType { kF32, kBF16 };

// bfloat16 as stored: the upper 16 bits of an fp32.
using Bf16 = std::uint16_t;

// fp32 → bfloat16 rounding to nearest even (NaN aside), as libtorch and oneDNN round.
inline Bf16 to_bf16(float value) {
  const std::uint32_t bits = __builtin_bit_cast(std::uint32_t, value);
  return static_cast<Bf16>((bits + 0x7fffu + ((bits >> 16) & 1u)) >> 16);
}
inline float from_bf16(Bf16 value) {
  return __builtin_bit_cast(float, static_cast<std::uint32_t>(value) << 16);
}

struct MatmulShape {
  int m = 0, k = 0, n = 0;                 // A·B is (m × k) · (k × n)
  bool transpose_a = false;                // A is stored [k × m] and read transposed
  bool transpose_b = false;                // B is stored [n × k] and read transposed (a layer's W)
  ElementType inputs = ElementType::kF32;  // of A and B
  ElementType output = ElementType::kF32;  // of Y
  bool bias = false;                       // + b, fp32 [n], on every row
  bool relu = false;                       // max(·, 0) after the bias
  bool accumulate = false;                 // Y += A·B (Y must be fp32)
};

class Matmul {
 public:
  explicit Matmul(const MatmulShape& shape);
  ~Matmul();
  Matmul(const Matmul&) = delete;
  Matmul& operator=(const Matmul&) = delete;

  // REQUIRES: buffers of the shape and types given; `bias` only when shape.bias.
  void run(const void* a, const void* b, const float* bias, void* y) const;

 private:
  MatmulShape shape_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace metaacl
