// The node pass of the exponential integrator (integrate_exponential.cpp),
// written once over the number type T of sim/wide.h: eq 5's sum at each
// node that is not stuck, then eqs 3-4 with the node's constants. The
// scalar instance runs in integrate_exponential.cpp, the AVX2 one (each
// node's sum in one register) in integrate_exponential_avx2.cpp; the same
// additions per component in the same order, so the same bits.
#pragma once

#include "sim/node_energy.h"
#include "sim/spring_pass.h"

namespace tofu {

// `keep`: the guard's rollback copy to write the free nodes' start into
// (the first substep of a tick), or null. Passed in, not read from w.guard:
// a unit built with -mavx2 sees tofu_world's members past its Eigen ones
// (the tool's pose onwards) at other offsets, so the AVX2 unit reads only
// the members before them.
// `energy`: the nodes' energies to sum at the final state (the last substep
// of a tick, on one thread, in node order), or null.
void integrate_nodes_avx2(tofu_world& w, size_t first, size_t last, const RollbackCopy& keep,
                          NodeEnergySums* energy);  // integrate_exponential_avx2.cpp

namespace {

// Positions and velocities are read and written as scalars: a vector store
// followed by a vector load of the next node's overlapping 32 bytes would
// stall on every node.
template <class T>
void integrate_nodes(tofu_world& w, size_t first, size_t last, const RollbackCopy& keep, NodeEnergySums* energy) {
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
  // The guard's rollback copy of the free nodes (the contacts wrote the
  // held ones'): sim/guard.h.
  double* keep_x = keep.x;
  double* keep_v = keep.v;
  for (size_t i = first; i < last; ++i) {
    if (hold[i] == kStuck) {  // carried by its body for the whole tick
      if (energy) energy->add(i, mass[i], x + 3 * i, v + 3 * i, g);
      continue;
    }
    alignas(32) double f[4];
    Pack<T>::store_record(f, node_force_row<T>(rows, i, mass[i], g));
    if (keep_x && hold[i] == kFree)
      for (int d = 0; d < 3; ++d) keep_x[3 * i + d] = x[3 * i + d], keep_v[3 * i + d] = v[3 * i + d];
    for (int d = 0; d < 3; ++d) {
      const double vp = v[3 * i + d];
      x[3 * i + d] += vp * to_x[i] + f[d] * f_to_x[i];
      v[3 * i + d] = vp * decay[i] + f[d] * f_to_v[i];
    }
    if (energy) energy->add(i, mass[i], x + 3 * i, v + 3 * i, g);
  }
}

}  // namespace
}  // namespace tofu
