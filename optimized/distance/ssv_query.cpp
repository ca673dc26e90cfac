// The choice of GJK kernel (gjk_kernel.inc) for this CPU.
#include "optimized/distance/ssv_query.hpp"

#include <algorithm>
#include <limits>

namespace sca::optimized {
GjkKernel selectGjkKernel() {
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx2")) return &gjk_avx2::gjk;
#endif
  return &gjk_scalar::gjk;
}

const char* gjkKernelName() { return selectGjkKernel() == &gjk_scalar::gjk ? "scalar" : "avx2"; }

CoreResult gjkCores(const Hull& a, const Hull& b) {
  static const GjkKernel kernel = selectGjkKernel();
  return kernel(a, b);
}

}  // namespace sca::optimized
