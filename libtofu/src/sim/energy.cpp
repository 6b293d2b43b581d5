// The energies (for the report with TOFU_FEATURE_ENERGY, and for the tick
// guard's energy test): kinetic sum m v^2/2; potential = elastic sum
// k (l - l0)^2/2 over live springs + gravity -m g.x (zero at the origin).
#include <cmath>

#include "sim/node_energy.h"
#include "sim/simd.h"
#include "sim/spring_law.h"
#include "sim/world.h"

namespace tofu {

void update_energy(tofu_world& w, double elastic) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t n = w.masses.size(), s = mesh.spring_count();
  const double* x = w.positions.data();
  // Four interleaved partial sums (node i into sum i % 4), added in a fixed
  // order: the same bits every run and in every vector width, without one
  // long chain of dependent adds.
  NodeEnergies nodes{x, w.velocities.data(), w.masses.data(), {w.def.gravity[0], w.def.gravity[1], w.def.gravity[2]}};
#if defined(TOFU_HAVE_AVX2_KERNEL)
  const size_t done = use_avx2() ? node_energies_avx2(nodes, 0, n) : 0;
#else
  const size_t done = 0;
#endif
  node_energies<double>(nodes, done, n);
  const double* kinetic_lanes = nodes.kinetic;
  const double* potential_lanes = nodes.potential;
  const double kinetic = (kinetic_lanes[0] + kinetic_lanes[1]) + (kinetic_lanes[2] + kinetic_lanes[3]);
  double potential = (potential_lanes[0] + potential_lanes[1]) + (potential_lanes[2] + potential_lanes[3]);
  if (elastic < 0 && w.solid) {  // the solid's elastic energy comes from its element pass
    compute_solid_forces(w, true);
    elastic = w.solid->elastic_energy;
  }
  if (elastic < 0) {
    const double half_k = 0.5 * w.def.material.spring_k;
    elastic = 0;
    for (size_t e = 0; e < s; ++e) {
      if (!w.spring_alive[e]) continue;
      const double* a = x + 3 * size_t(mesh.springs[2 * e]);
      const double* b = x + 3 * size_t(mesh.springs[2 * e + 1]);
      elastic += spring_energy(spring_of(b[0] - a[0], b[1] - a[1], b[2] - a[2], mesh.rest_lengths[e]), half_k);
    }
  }
  Energies& now = w.guard.ledger.energy;
  now.kinetic = kinetic;
  now.potential = potential + elastic;
  now.elastic = elastic;
  if (w.def.features & TOFU_FEATURE_ENERGY) {
    w.report.kinetic_energy = now.kinetic;
    w.report.potential_energy = now.potential;
  }
}

}  // namespace tofu
