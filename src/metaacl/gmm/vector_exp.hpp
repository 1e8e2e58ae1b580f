// exp over an array, written so that the compiler vectorises it (AVX2: four doubles at a time).
// Eigen's vectorised exp uses a division per packet; this one is FMAs only. It is the inner
// cost of EM's E-step, where every point's responsibility for every component is an exp.
#pragma once

#include <Eigen/Core>

namespace metaacl::gmm {

// out[i] = exp(in[i]), with a relative error below 1e-15 for in[i] in [-708, 709];
// 0 below -708 (where exp is subnormal or underflows), +inf above 709, NaN stays NaN.
void exp_array(const double* in, double* out, Eigen::Index n);

inline void exp_in_place(Eigen::Ref<Eigen::ArrayXd> values) { exp_array(values.data(), values.data(), values.size()); }

}  // namespace metaacl::gmm
