// The pass over the springs (eq 5, eq 8 and the springs' elastic energy)
// and the per-node sums it feeds.
//
// Eq 5 is computed once per spring, F_e = k (|d| - l0) d/|d| with
// d = x_b - x_a (0 for a cut spring), and stored as four doubles
// (w.spring_force). Each node then sums the forces of its own springs in a
// fixed order (node_force: + at its first ends, - at its second), so no two
// springs write the same memory: the sums never depend on the CPU, and
// blocks of springs or nodes can go to different threads.
//
// The pass at the end of a tick judges eq 8 on the final positions and, in
// the same sweep, computes the forces the next tick starts from; that tick
// then recomputes only the springs of the nodes the tool and the ground
// moved in between (patch_spring_forces). The result is the same, bit for
// bit, as a full pass at the start of the tick.
#pragma once

#include "sim/world.h"

namespace tofu {

struct SpringPassOptions {
  bool cut = false;     // eq 8 first: a spring longer than l_p l0 is cut
  bool energy = false;  // sum k (|d| - l0)^2 / 2 over the live springs
  bool forces = true;   // eq 5 into w.spring_force
};

struct SpringPassResult {
  size_t cut = 0;       // springs cut by this pass
  double elastic = 0;   // J, with options.energy
};

SpringPassResult spring_pass(tofu_world& w, const SpringPassOptions& options);

inline void compute_spring_forces(tofu_world& w) { spring_pass(w, SpringPassOptions{}); }

// Eq 5 again for the springs of w.moved_nodes only (nodes moved since the
// last pass); w.spring_forces_ready says the other springs are current.
void patch_spring_forces(tofu_world& w);

// TOFU_FRESH_SPRING_FORCES=1 in the environment (read once) makes every tick
// compute eq 5 afresh instead: tests/check_simd.cmake checks both agree.
bool carry_spring_forces();

// m_i g + the sum of eq 5 at node i, from w.spring_force.
inline void node_force(const tofu_world& w, size_t i, double f[3]) {
  const double m = w.masses[i];
  const double* g = w.def.gravity;
  f[0] = m * g[0], f[1] = m * g[1], f[2] = m * g[2];
  const double* sf = w.spring_force.data();
  const uint32_t* springs = w.gather_spring.data();
  const uint32_t first = w.mesh->node_spring_offset[i], split = w.gather_split[i], last = w.mesh->node_spring_offset[i + 1];
  for (uint32_t j = first; j < split; ++j) {
    const double* fe = sf + 4 * size_t(springs[j]);
    f[0] += fe[0], f[1] += fe[1], f[2] += fe[2];
  }
  for (uint32_t j = split; j < last; ++j) {
    const double* fe = sf + 4 * size_t(springs[j]);
    f[0] -= fe[0], f[1] -= fe[1], f[2] -= fe[2];
  }
}

}  // namespace tofu
