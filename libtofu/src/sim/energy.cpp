// The energies (for the report with TOFU_FEATURE_ENERGY, and for the tick
// guard's energy test): kinetic sum m v^2/2; potential = elastic sum
// k (l - l0)^2/2 over live springs + gravity -m g.x (zero at the origin).
#include <cmath>

#include "sim/node_energy.h"
#include "sim/spring_law.h"
#include "sim/world.h"

namespace tofu {

void update_energy(tofu_world& w, double elastic, const NodeEnergySums* summed) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t n = w.masses.size(), s = mesh.spring_count();
  const double* x = w.positions.data();
  const double* v = w.velocities.data();
  const double* g = w.def.gravity;
  NodeEnergySums nodes;
  if (summed && summed->summed) {
    nodes = *summed;
  } else {
    for (size_t i = 0; i < n; ++i) nodes.add(i, w.masses[i], x + 3 * i, v + 3 * i, g);
  }
  const double kinetic = nodes.kinetic_total();
  double potential = nodes.potential_total();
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
