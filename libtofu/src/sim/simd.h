// Which vector code the tick may use on this CPU (checked once). Each
// vector loop has a scalar twin with the same operations in the same order
// (no fused multiply-add), so the two give the same bits; TOFU_NO_SIMD=1 in
// the environment forces the scalar loops, TOFU_NO_AVX512=1 the AVX2 ones.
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
// True when the CPU has AVX-512F and neither TOFU_NO_SIMD nor TOFU_NO_AVX512
// is set (the solid model's element pass; checked once).
bool use_avx512();

#endif

}  // namespace tofu
