// Eq 5 in two passes, so that neither has a scatter and both vectorize:
//   1. per spring, the force on its first end, F_e = k (|d| - l0) d/|d| with
//      d = x_b - x_a (0 for a cut spring), into spring_force (x, y, z, 0);
//   2. per node, gravity plus the signed sum over the node's spring ends
//      (node_force below), in a fixed order: the result does not depend on
//      threads or on the order springs were processed.
#pragma once

#include "sim/world.h"

namespace tofu {

void compute_spring_forces(tofu_world& w);

// m_i g + sum of eq 5 at node i, from the last compute_spring_forces.
inline void node_force(const tofu_world& w, size_t i, double f[3]) {
  const double m = w.masses[i];
  double acc[4] = {m * w.def.gravity[0], m * w.def.gravity[1], m * w.def.gravity[2], 0.0};
  const uint32_t* slot = w.mesh->node_spring_slot.data();
  const double* force = w.spring_force.data();
  for (uint32_t j = w.mesh->node_spring_offset[i], end = w.mesh->node_spring_offset[i + 1]; j < end; ++j) {
    const double* fe = force + 4 * size_t(slot[j] >> 1);
    const double sign = 1.0 - 2.0 * double(slot[j] & 1);  // the second end feels -F_e
    for (int d = 0; d < 4; ++d) acc[d] += sign * fe[d];
  }
  f[0] = acc[0], f[1] = acc[1], f[2] = acc[2];
}

}  // namespace tofu
