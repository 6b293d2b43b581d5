// The node pass of the exponential integrator (integrate_exponential.cpp),
// written once over the number type T of sim/wide.h: eq 5's sum at each
// node that is not stuck, then eqs 3-4 with the node's constants. The
// scalar instance runs in integrate_exponential.cpp, the AVX2 one (each
// node's sum in one register) in integrate_exponential_avx2.cpp; the same
// additions per component in the same order, so the same bits.
#pragma once

#include "sim/spring_pass.h"

namespace tofu {

void integrate_nodes_avx2(tofu_world& w, size_t first, size_t last);  // integrate_exponential_avx2.cpp

namespace {

// Positions and velocities are read and written as scalars: a vector store
// followed by a vector load of the next node's overlapping 32 bytes would
// stall on every node.
template <class T>
void integrate_nodes(tofu_world& w, size_t first, size_t last) {
  double* x = w.positions.data();
  double* v = w.velocities.data();
  const double* mass = w.masses.data();
  const double* decay = w.exponential.decay.data();
  const double* to_x = w.exponential.velocity_to_position.data();
  const double* f_to_v = w.exponential.force_to_velocity.data();
  const double* f_to_x = w.exponential.force_to_position.data();
  const uint8_t* hold = w.hold.data();
  const double g[3] = {w.def.gravity[0], w.def.gravity[1], w.def.gravity[2]};
  const SpringRows rows = spring_rows(w);
  for (size_t i = first; i < last; ++i) {
    if (hold[i] == kStuck) continue;  // carried by its body for the whole tick
    alignas(32) double f[4];
    Pack<T>::store_record(f, node_force_row<T>(rows, i, mass[i], g));
    for (int d = 0; d < 3; ++d) {
      const double vp = v[3 * i + d];
      x[3 * i + d] += vp * to_x[i] + f[d] * f_to_x[i];
      v[3 * i + d] = vp * decay[i] + f[d] * f_to_v[i];
    }
  }
}

}  // namespace
}  // namespace tofu
