// The arithmetic of the spring pass (spring_pass.h), spring by spring and
// four springs at a time, for the translation units that compile it:
// spring_pass.cpp (the scalar loop) and spring_pass_avx2.cpp (-mavx2).
// The functions here have internal linkage, so no function compiled for
// one instruction set can stand in for another's at link time.
//
// The vector loop does the same operations in the same order as the scalar
// one (no fused multiply-add: -ffp-contract=off), so both give the same
// bits. (1/|d| by VRSQRT14 and Newton steps was tried on AVX-512: no
// faster here, the loop is bound by its loads and shuffles, not by the
// square root and the division.)
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "sim/simd.h"

namespace tofu {


// A spring shorter than this has no direction: the floor keeps the scale
// finite, and d = 0 then makes it push nowhere. Branch-free.
constexpr double kMinLength = 1e-200;

// The elastic energy is summed in four interleaved partial sums (spring e
// into sum e % 4), added up in a fixed order at the end: the vector loop
// keeps them in one register, the scalar loop in an array, same bits.
constexpr size_t kLanes = 4;

// What one pass reads and writes (plain data, shared by the units).
struct Pass {
  const double* x;       // positions, 3 per node
  const uint32_t* ends;  // 2 per spring
  const double* rest;    // l0
  const double* limit2;  // (l_p l0)^2, with cutting
  uint8_t* alive;
  double k, half_k;
  double* force;         // 4 per spring
  size_t cut = 0;
  double elastic[kLanes] = {0, 0, 0, 0};
};

// The vector loops, one unit per instruction set; `what` holds the
// kPass* bits. Each returns where the scalar loop takes over.
constexpr unsigned kPassForces = 1, kPassEnergy = 2, kPassCut = 4;
size_t springs_avx2(Pass& p, size_t first, size_t last, unsigned what);  // spring_pass_avx2.cpp

namespace {

// Written as the vector max is (x > floor ? x : floor), so a NaN goes the
// same way in both loops.
inline double floor_of(double x, double floor) { return x > floor ? x : floor; }

// One spring, in exactly the order of the vector loop below.
template <bool kCut, bool kEnergy, bool kForces>
inline void one_spring(Pass& p, size_t e) {
  const size_t a = 3 * size_t(p.ends[2 * e]), b = 3 * size_t(p.ends[2 * e + 1]);
  const double dx = p.x[b] - p.x[a], dy = p.x[b + 1] - p.x[a + 1], dz = p.x[b + 2] - p.x[a + 2];
  const double len2 = (dx * dx + dy * dy) + dz * dz;
  if (kCut) {
    const uint8_t keep = len2 <= p.limit2[e];
    p.cut += p.alive[e] & !keep;
    p.alive[e] &= keep;
  }
  const double alive = double(p.alive[e]);
  const double len = std::sqrt(len2);
  const double stretch = len - p.rest[e];
  const double scale = p.k * alive * stretch / floor_of(len, kMinLength);
  if (kEnergy) p.elastic[e % kLanes] += p.alive[e] ? p.half_k * stretch * stretch : 0.0;
  if (kForces) {
    double* f = p.force + 4 * e;
    f[0] = scale * dx, f[1] = scale * dy, f[2] = scale * dz, f[3] = scale * 0.0;
  }
}

template <bool kCut, bool kEnergy, bool kForces>
void springs_scalar(Pass& p, size_t first, size_t last) {
  for (size_t e = first; e < last; ++e) one_spring<kCut, kEnergy, kForces>(p, e);
}

#if defined(__AVX2__)
// Springs e .. e+3: d[j] = x_b - x_a as (dx, dy, dz, 0), each end's (x, y, z)
// read with one masked load (gathers are slow on CPUs with the GDS
// microcode fix); returns their squared lengths (dx^2 + dy^2) + dz^2, in the
// scalar loop's order.
inline __m256d spring_vectors(const double* x, const uint32_t* ends, size_t e, __m256d d[4]) {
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


// Four springs at a time from `first` (a multiple of 4, for the energy's
// partial sums); returns where the scalar loop takes over.
template <bool kCut, bool kEnergy, bool kForces>
size_t springs_vector(Pass& p, size_t first, size_t last) {
  // Locals, not p's fields: the stores to alive (bytes, which may alias
  // anything) would make the compiler reload every field after each one.
  const double* x = p.x;
  const uint32_t* ends = p.ends;
  const double* rest = p.rest;
  const double* limit2 = p.limit2;
  uint8_t* alive_bytes = p.alive;
  double* force = p.force;
  size_t cut = 0;
  const __m256d k = _mm256_set1_pd(p.k), half_k = _mm256_set1_pd(p.half_k);
  const __m256d floor = _mm256_set1_pd(kMinLength);
  __m256d elastic = _mm256_loadu_pd(p.elastic);
  size_t e = first;
  for (; e + 4 <= last; e += 4) {
    __m256d d[4];
    const __m256d len2 = spring_vectors(x, ends, e, d);
    int packed_alive;
    __builtin_memcpy(&packed_alive, alive_bytes + e, 4);
    if (kCut) {  // eq 8; a cut is rare, and written byte by byte
      const int keep = _mm256_movemask_pd(_mm256_cmp_pd(len2, _mm256_loadu_pd(limit2 + e), _CMP_LE_OQ));
      if (keep != 0xF) {
        for (int j = 0; j < 4; ++j) {
          if (keep >> j & 1) continue;
          cut += alive_bytes[e + j];
          alive_bytes[e + j] = 0;
        }
        __builtin_memcpy(&packed_alive, alive_bytes + e, 4);
      }
    }
    const __m256d alive = _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(packed_alive)));
    const __m256d len = _mm256_sqrt_pd(len2);
    const __m256d stretch = _mm256_sub_pd(len, _mm256_loadu_pd(rest + e));
    if (kEnergy) {
      const __m256d live = _mm256_cmp_pd(alive, _mm256_setzero_pd(), _CMP_NEQ_OQ);
      const __m256d energy = _mm256_mul_pd(_mm256_mul_pd(half_k, stretch), stretch);
      elastic = _mm256_add_pd(elastic, _mm256_and_pd(live, energy));
    }
    if (kForces) {
      const __m256d pull = _mm256_mul_pd(_mm256_mul_pd(k, alive), stretch);
      const __m256d scale = _mm256_div_pd(pull, _mm256_max_pd(len, floor));
      // Each spring's scale across its register: in-lane duplicates, then
      // one cross-lane permute each.
      const __m256d low = _mm256_permute2f128_pd(scale, scale, 0x00), high = _mm256_permute2f128_pd(scale, scale, 0x11);
      double* f = force + 4 * e;
      _mm256_store_pd(f, _mm256_mul_pd(_mm256_permute_pd(low, 0x0), d[0]));
      _mm256_store_pd(f + 4, _mm256_mul_pd(_mm256_permute_pd(low, 0xF), d[1]));
      _mm256_store_pd(f + 8, _mm256_mul_pd(_mm256_permute_pd(high, 0x0), d[2]));
      _mm256_store_pd(f + 12, _mm256_mul_pd(_mm256_permute_pd(high, 0xF), d[3]));
    }
  }
  _mm256_storeu_pd(p.elastic, elastic);
  p.cut += cut;
  return e;
}
#endif  // __AVX2__

}  // namespace
}  // namespace tofu
