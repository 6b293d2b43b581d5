#include "sim/simd.h"

#include <cstdlib>

namespace tofu {

#if defined(TOFU_HAVE_AVX2_KERNEL)
bool use_avx2() {
  static const bool use = __builtin_cpu_supports("avx2") && !std::getenv("TOFU_NO_SIMD");
  return use;
}

bool use_avx512() {
  static const bool use = use_avx2() && __builtin_cpu_supports("avx512f") && !std::getenv("TOFU_NO_AVX512");
  return use;
}

#endif

}  // namespace tofu
