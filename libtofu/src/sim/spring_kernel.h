// The loop of the spring pass (spring_pass.h), written once over the
// number type T of sim/wide.h: double, one spring at a time (spring_pass.cpp),
// or Wide4, four at a time (spring_pass_avx2.cpp, compiled with -mavx2).
// The law is sim/spring_law.h; both instances do the same operations in
// the same order, so they give the same bits. (1/|d| by VRSQRT14 and Newton
// steps was tried on AVX-512: no faster here, the loop is bound by its
// loads and shuffles, not by the square root and the division.)
#pragma once

#include <cstddef>
#include <cstdint>

#include "sim/simd.h"
#include "sim/spring_law.h"

namespace tofu {

// The elastic energy is summed in four interleaved partial sums (spring e
// into sum e % 4), added up in a fixed order at the end: the vector loop
// keeps them in one register, the scalar loop in four.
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

// Springs from `first` (for a pack of four, a multiple of 4, for the
// energy's partial sums), as many whole packs as fit before `last`;
// returns where they stop.
template <class T, bool kCut, bool kEnergy, bool kForces>
size_t springs(Pass& p, size_t first, size_t last) {
  using P = Pack<T>;
  constexpr size_t lanes = P::lanes, sums = kLanes / lanes;
  // Locals, not p's fields: the stores to alive (bytes, which may alias
  // anything) would make the compiler reload every field after each one.
  const double* x = p.x;
  const uint32_t* ends = p.ends;
  const double* rest = p.rest;
  const double* limit2 = p.limit2;
  uint8_t* alive = p.alive;
  double* force = p.force;
  size_t cut = 0;
  const T k(p.k), half_k(p.half_k);
  T elastic[sums];
  for (size_t j = 0; j < sums; ++j) elastic[j] = kEnergy ? P::load(p.elastic + lanes * j) : T(0.0);
  size_t e = first;
  for (; e + lanes <= last; e += lanes) {
    typename P::Row d[lanes];  // x_b - x_a
    for (size_t j = 0; j < lanes; ++j)
      d[j] = P::load_point(x + 3 * size_t(ends[2 * (e + j) + 1])) - P::load_point(x + 3 * size_t(ends[2 * (e + j)]));
    const T length2 = P::squared_norms(d);
    if (kCut) {  // eq 8; a cut is rare, and written byte by byte
      const unsigned keep = P::less_equal(length2, P::load(limit2 + e));
      if (keep != (1u << lanes) - 1) {
        for (size_t j = 0; j < lanes; ++j) {
          if (keep >> j & 1) continue;
          cut += alive[e + j];
          alive[e + j] = 0;
        }
      }
    }
    const T live = P::load_flags(alive + e);
    const Spring<T> s = spring_at(length2, P::load(rest + e));
    if (kEnergy) {
      T& sum = elastic[(e / lanes) % sums];
      sum = sum + P::unless_zero(live, spring_energy(s, half_k));
    }
    if (kForces) P::store_scaled_rows(force + 4 * e, spring_scale(s, k, live), d);
  }
  if (kEnergy)
    for (size_t j = 0; j < sums; ++j) P::store(p.elastic + lanes * j, elastic[j]);
  p.cut += cut;
  return e;
}

}  // namespace
}  // namespace tofu
