// The AVX2 building block of the spring pass (spring_pass.cpp) and the node
// loops, and whether to use it. Each keeps a scalar loop with the same
// operations in the same order (no fused multiply-add), so the two
// paths give the same bits; TOFU_NO_SIMD=1 in the environment forces scalar.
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

// Springs e .. e+3: d[j] = x_b - x_a as (dx, dy, dz, 0), each end's (x, y, z)
// read with one masked load (gathers are slow on CPUs with the GDS
// microcode fix); returns their squared lengths (dx^2 + dy^2) + dz^2, in the
// scalar loop's order.
__attribute__((target("avx2"))) inline __m256d spring_vectors(const double* x, const uint32_t* ends, size_t e,
                                                             __m256d d[4]) {
  const __m256i xyz = _mm256_setr_epi64x(-1, -1, -1, 0);
  __m256d sq[4];
  for (int j = 0; j < 4; ++j) {
    const double* a = x + 3 * size_t(ends[2 * (e + j)]);
    const double* b = x + 3 * size_t(ends[2 * (e + j) + 1]);
    d[j] = _mm256_sub_pd(_mm256_maskload_pd(b, xyz), _mm256_maskload_pd(a, xyz));
    sq[j] = _mm256_mul_pd(d[j], d[j]);
  }
  const __m256d t01 = _mm256_hadd_pd(sq[0], sq[1]), t23 = _mm256_hadd_pd(sq[2], sq[3]);
  return _mm256_add_pd(_mm256_permute2f128_pd(t01, t23, 0x20), _mm256_permute2f128_pd(t01, t23, 0x31));
}
#endif

}  // namespace tofu
