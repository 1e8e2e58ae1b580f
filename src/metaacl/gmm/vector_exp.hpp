// exp over an array, written so that the compiler vectorises it (AVX2: four doubles at a time).
// Eigen's vectorised exp uses a division per packet; this one is FMAs only. It is the inner
// cost of EM's E-step, where every point's responsibility for every component is an exp.
#pragma once

#include <Eigen/Core>

namespace metaacl::gmm {

// values[i] = exp(values[i]), with a relative error below 1e-15 on [-708, 709];
// 0 below -708 (where exp is subnormal or underflows), +inf above 709, NaN stays NaN.
// In place on purpose: with separate input and output pointers GCC adds an overlap check
// and runs the scalar loop whenever they are the same array.
void exp_in_place(double* values, Eigen::Index n);

inline void exp_in_place(Eigen::Ref<Eigen::ArrayXd> values) {
  exp_in_place(values.data(), values.size());
}

}  // namespace metaacl::gmm
