// Which code the GMM kernels run: the widest the CPU has (AVX-512 where present, in builds for
// x86-64-v3), or the build's own target (AVX2 there). Both give the same bits (gmm/lanes.hpp);
// the choice exists for the test that checks it and for the benchmark that times both.
#pragma once

namespace metaacl::gmm {

enum class Kernel { kWidest, kBuildTarget };

// Whether Kernel::kWidest runs AVX-512 code on this CPU.
bool widest_is_avx512();

// Whether the kernels run with AVX-512 vectors for this choice.
inline bool use_avx512(Kernel kernel) { return kernel == Kernel::kWidest && widest_is_avx512(); }

}  // namespace metaacl::gmm
