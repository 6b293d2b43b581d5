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

// The pass runs in blocks of this many springs (a multiple of 4); each
// block's energy is summed on its own and the blocks' sums in order, which
// is what makes the result the same for any number of threads.
constexpr size_t kBlockSprings = 2048;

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

// In a build with TOFU_TEST_HOOKS, TOFU_FRESH_SPRING_FORCES=1 in the
// environment (read once) makes every tick compute eq 5 afresh instead:
// tests/check_simd.cmake checks both agree.
bool carry_spring_forces();

// The sums of eq 5 at node i from w.spring_force, in four independent
// chains (so the vector loop need not wait for each add): plus springs at
// even and odd row places, minus likewise, the overflow into the even
// chains; plus = P0 + P1, minus = M0 + M1. The vector loop
// (integrate_exponential.cpp) adds in exactly this order.
inline void node_spring_sums(const tofu_world& w, size_t i, double plus[3], double minus[3]) {
  const double* sf = w.spring_force.data();
  const SpringGather& gt = w.gather;
  const uint32_t* row = gt.rows.data() + i * (gt.plus_width + gt.minus_width);
  const uint32_t* over = gt.overflow.data();
  const uint32_t o0 = gt.overflow_offset[i], split = gt.overflow_split[i], o1 = gt.overflow_offset[i + 1];
  double p[2][3] = {{0, 0, 0}, {0, 0, 0}}, q[2][3] = {{0, 0, 0}, {0, 0, 0}};
  auto add = [sf](double* to, uint32_t e) {  // e: the record's offset, 4 x the spring
    const double* fe = sf + e;
    to[0] += fe[0], to[1] += fe[1], to[2] += fe[2];
  };
  for (uint32_t j = 0; j < gt.plus_width; ++j) add(p[j & 1], row[j]);
  for (uint32_t j = o0; j < split; ++j) add(p[0], over[j]);
  for (uint32_t j = 0; j < gt.minus_width; ++j) add(q[j & 1], row[gt.plus_width + j]);
  for (uint32_t j = split; j < o1; ++j) add(q[0], over[j]);
  for (int d = 0; d < 3; ++d) plus[d] = p[0][d] + p[1][d], minus[d] = q[0][d] + q[1][d];
}

// m_i g + the sum of eq 5 at node i: (m g + plus) - minus.
inline void node_force(const tofu_world& w, size_t i, double f[3]) {
  const double m = w.masses[i];
  const double* g = w.def.gravity;
  double plus[3], minus[3];
  node_spring_sums(w, i, plus, minus);
  for (int d = 0; d < 3; ++d) f[d] = (m * g[d] + plus[d]) - minus[d];
}

// The sum of eq 5 at node i alone: plus - minus.
inline void node_spring_force(const tofu_world& w, size_t i, double f[3]) {
  double plus[3], minus[3];
  node_spring_sums(w, i, plus, minus);
  for (int d = 0; d < 3; ++d) f[d] = plus[d] - minus[d];
}

}  // namespace tofu
