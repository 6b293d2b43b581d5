// Eq 5 plus gravity into w.forces, one pass over the springs in mesh
// order: F_e = k (|d| - l0) d/|d| with d = x_b - x_a (0 for a cut spring)
// is added to its first end and taken from its second. The spring math
// runs four springs at a time (AVX2), the sums one spring at a time in a
// fixed order, so the result never depends on the CPU or the run.
#pragma once

#include "sim/world.h"

namespace tofu {

void compute_spring_forces(tofu_world& w);

// m_i g + sum of eq 5 at node i, from the last compute_spring_forces.
inline void node_force(const tofu_world& w, size_t i, double f[3]) {
  const double* fi = &w.forces[3 * i];
  f[0] = fi[0], f[1] = fi[1], f[2] = fi[2];
}

}  // namespace tofu
