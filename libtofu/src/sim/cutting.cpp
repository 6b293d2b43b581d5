// Step 4, eq 8: a spring longer than l_p l0 is cut; a cut spring exerts no
// force afterwards (spring_forces.cpp zeroes it). The energy bookkeeping
// rides on the same pass, since both need every spring's length.
#include <cmath>

#include "sim/world.h"

namespace tofu {
namespace {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define TOFU_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define TOFU_SIMD_CLONES
#endif

TOFU_SIMD_CLONES
size_t cut_pass(const double* x, const uint32_t* ends, const double* limit2, uint8_t* alive, size_t s) {
  size_t cut = 0;
  for (size_t e = 0; e < s; ++e) {
    const size_t a = 3 * size_t(ends[2 * e]), b = 3 * size_t(ends[2 * e + 1]);
    const double dx = x[b] - x[a], dy = x[b + 1] - x[a + 1], dz = x[b + 2] - x[a + 2];
    const uint8_t keep = dx * dx + dy * dy + dz * dz <= limit2[e];
    cut += alive[e] & !keep;
    alive[e] &= keep;
  }
  return cut;
}

TOFU_SIMD_CLONES
double cut_pass_with_energy(const double* x, const uint32_t* ends, const double* limit2, const double* rest,
                            double k, uint8_t* alive, size_t s, size_t* cut_out) {
  size_t cut = 0;
  double elastic = 0;
  for (size_t e = 0; e < s; ++e) {
    const size_t a = 3 * size_t(ends[2 * e]), b = 3 * size_t(ends[2 * e + 1]);
    const double dx = x[b] - x[a], dy = x[b + 1] - x[a + 1], dz = x[b + 2] - x[a + 2];
    const double len2 = dx * dx + dy * dy + dz * dz;
    const uint8_t keep = len2 <= limit2[e];
    cut += alive[e] & !keep;
    alive[e] &= keep;
    const double stretch = std::sqrt(len2) - rest[e];
    elastic += alive[e] ? 0.5 * k * stretch * stretch : 0.0;
  }
  *cut_out = cut;
  return elastic;
}

}  // namespace

size_t cut_overstretched_springs(tofu_world& w, double* elastic_energy) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t s = mesh.spring_count();
  if (!elastic_energy)
    return cut_pass(w.positions.data(), mesh.springs.data(), w.cut_length_squared.data(), w.spring_alive.data(), s);
  size_t cut = 0;
  *elastic_energy = cut_pass_with_energy(w.positions.data(), mesh.springs.data(), w.cut_length_squared.data(),
                                         mesh.rest_lengths.data(), w.def.material.spring_k,
                                         w.spring_alive.data(), s, &cut);
  return cut;
}

}  // namespace tofu
