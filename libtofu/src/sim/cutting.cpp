// Step 4, eq 8: a spring longer than l_p l0 is cut; a cut spring exerts no
// force afterwards (spring_forces.cpp zeroes it). The energy bookkeeping
// rides on the same pass, since both need every spring's length. Like the
// force pass, the lengths are computed four at a time with AVX2 where the
// CPU has it, with the same operations in the same order as the scalar
// loop, and the energy is summed spring by spring: both give the same bits.
#include <cmath>

#include "sim/simd.h"
#include "sim/world.h"

namespace tofu {
namespace {

struct CutPass {
  const double* x;
  const uint32_t* ends;
  const double* limit2;  // (l_p l0)^2
  const double* rest;    // l0, only with energy
  double half_k;
  uint8_t* alive;
  size_t cut = 0;
  double elastic = 0;
};

// One spring's verdict from its squared length.
template <bool kEnergy>
inline void judge(CutPass& p, size_t e, double len2) {
  const uint8_t keep = len2 <= p.limit2[e];
  p.cut += p.alive[e] & !keep;
  p.alive[e] &= keep;
  if (kEnergy && p.alive[e]) {
    const double stretch = std::sqrt(len2) - p.rest[e];
    p.elastic += p.half_k * stretch * stretch;
  }
}

template <bool kEnergy>
void cut_scalar(CutPass& p, size_t first, size_t last) {
  for (size_t e = first; e < last; ++e) {
    const size_t a = 3 * size_t(p.ends[2 * e]), b = 3 * size_t(p.ends[2 * e + 1]);
    const double dx = p.x[b] - p.x[a], dy = p.x[b + 1] - p.x[a + 1], dz = p.x[b + 2] - p.x[a + 2];
    judge<kEnergy>(p, e, dx * dx + dy * dy + dz * dz);
  }
}

#if defined(TOFU_HAVE_AVX2_KERNEL)
template <bool kEnergy>
__attribute__((target("avx2"))) size_t cut_avx2(CutPass& p, size_t count) {
  size_t e = 0;
  for (; e + 4 <= count; e += 4) {
    __m256d d[4];
    const __m256d len2 = spring_vectors(p.x, p.ends, e, d);
    alignas(32) double lengths2[4], energies[4];
    _mm256_store_pd(lengths2, len2);
    if (kEnergy) {  // half_k * stretch * stretch, four at a time; summed in order below
      const __m256d stretch = _mm256_sub_pd(_mm256_sqrt_pd(len2), _mm256_loadu_pd(p.rest + e));
      _mm256_store_pd(energies, _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(p.half_k), stretch), stretch));
    }
    for (int j = 0; j < 4; ++j) {
      judge<false>(p, e + j, lengths2[j]);
      if (kEnergy && p.alive[e + j]) p.elastic += energies[j];
    }
  }
  return e;
}

#endif

template <bool kEnergy>
void run(CutPass& p, size_t count) {
  size_t done = 0;
#if defined(TOFU_HAVE_AVX2_KERNEL)
  if (use_avx2()) done = cut_avx2<kEnergy>(p, count);
#endif
  cut_scalar<kEnergy>(p, done, count);
}

}  // namespace

size_t cut_overstretched_springs(tofu_world& w, double* elastic_energy) {
  const tofu_mesh& mesh = *w.mesh;
  CutPass p{w.positions.data(), mesh.springs.data(), w.cut_length_squared.data(), mesh.rest_lengths.data(),
            0.5 * w.def.material.spring_k, w.spring_alive.data()};
  if (elastic_energy) {
    run<true>(p, mesh.spring_count());
    *elastic_energy = p.elastic;
  } else {
    run<false>(p, mesh.spring_count());
  }
  return p.cut;
}

}  // namespace tofu
