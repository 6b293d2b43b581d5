// Which vector code the tick may use on this CPU (checked once). Each
// vector loop is the same template as its scalar loop (sim/wide.h), with the
// same operations in the same order (no fused multiply-add), so the two give
// the same bits; TOFU_NO_SIMD=1 in the environment forces the scalar loops.
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define TOFU_HAVE_AVX2_KERNEL 1
#endif

namespace tofu {

#if defined(TOFU_HAVE_AVX2_KERNEL)
// True when the CPU has AVX2 and TOFU_NO_SIMD is not set (checked once).
bool use_avx2();

#endif

}  // namespace tofu
