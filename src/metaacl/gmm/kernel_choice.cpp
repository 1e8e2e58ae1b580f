#include "metaacl/gmm/kernel_choice.hpp"

namespace metaacl::gmm {

bool widest_is_avx512() {
  // Only where the build's target has FMA: then both kernels contract the same multiply-adds.
#if defined(__x86_64__) && defined(__AVX2__) && defined(__FMA__)
  static const bool avx512 =
      __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
  return avx512;
#else
  return false;
#endif
}

}  // namespace metaacl::gmm
