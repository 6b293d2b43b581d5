// Which vector code the tick may use on this CPU (checked once). Each
// vector loop is the same template as its scalar loop (sim/wide.h), with the
// same operations in the same order (fused multiply-adds only where a law
// asks for them, the same in every instance), so the two give the same bits; in a build with TOFU_TEST_HOOKS, TOFU_NO_SIMD=1 in the
// environment forces the scalar loops and TOFU_NO_AVX512=1 the AVX2 ones
// (tests/check_simd.cmake).
#pragma once

#include <cstddef>
#include <cstdint>
#if TOFU_TEST_HOOKS
#include <cstdlib>
#endif

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define TOFU_HAVE_AVX2_KERNEL 1
#endif

namespace tofu {

#if defined(TOFU_HAVE_AVX2_KERNEL)
// True when the CPU has AVX2 (and, with the test hooks, TOFU_NO_SIMD is not
// set). One flag for the whole library: an inline function's static. Call it
// only from units built without -mavx2 (the callers decide, the _avx2 units
// run): a copy compiled with -mavx2 could be the one the linker keeps.
inline bool use_avx2() {
#if TOFU_TEST_HOOKS
  static const bool use = __builtin_cpu_supports("avx2") && !std::getenv("TOFU_NO_SIMD");
#else
  static const bool use = __builtin_cpu_supports("avx2");
#endif
  return use;
}

// True when the CPU has AVX-512F and AVX2 is used (and, with the test
// hooks, TOFU_NO_AVX512 is not set): the solid model's element pass. The
// same rule for its callers as use_avx2's.
inline bool use_avx512() {
#if TOFU_TEST_HOOKS
  static const bool use = use_avx2() && __builtin_cpu_supports("avx512f") && !std::getenv("TOFU_NO_AVX512");
#else
  static const bool use = use_avx2() && __builtin_cpu_supports("avx512f");
#endif
  return use;
}

// True when AVX2 is used and the CPU has FMA too: the solid model's AVX2
// element pass, whose law fuses its multiply-adds (a CPU with AVX2 but no
// FMA runs the scalar loop, std::fma, for the same bits). The same rule for
// its callers as use_avx2's.
inline bool use_avx2_fma() {
  static const bool use = use_avx2() && __builtin_cpu_supports("fma");
  return use;
}

#endif

}  // namespace tofu
