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

#include "sim/wide.h"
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

// Eq 5 into w.spring_force for springs [first, last) only, on the calling
// thread (the wavefront sweep, sim/wavefront_pass.h).
void compute_spring_forces_range(tofu_world& w, size_t first, size_t last);

// Eq 5 again for the springs of the nodes moved since the last pass
// (w.force_cache.moved(); the cache says the other springs are current).
void patch_spring_forces(tofu_world& w);

// In a build with TOFU_TEST_HOOKS, TOFU_FRESH_SPRING_FORCES=1 in the
// environment (read once) makes every tick compute eq 5 afresh instead:
// tests/check_simd.cmake checks both agree.
bool carry_spring_forces();

// What the node sums read (plain pointers, taken once per pass).
struct SpringRows {
  const double* force;  // w.spring_force: a record of 4 per spring, then the zero record
  const uint32_t* rows;  // per node: plus_width, then minus_width record offsets
  const uint32_t* overflow;
  const uint32_t* overflow_offset;
  const uint32_t* overflow_split;
  uint32_t plus_width, minus_width;
};

inline SpringRows spring_rows(const tofu_world& w) {
  const SpringGather& g = w.gather;
  return {w.spring_force.data(), g.rows.data(), g.overflow.data(), g.overflow_offset.data(),
          g.overflow_split.data(), g.plus_width, g.minus_width};
}

namespace {

// The sums of eq 5 at node i, over the row type of T (sim/wide.h: three
// doubles, or one AVX2 register per record), in four independent chains so
// that the vector adds need not wait for each other: plus springs at even
// and odd row places, minus likewise, the overflow into the even chains;
// plus = P0 + P1, minus = M0 + M1.
template <class T>
inline void node_spring_sums(const SpringRows& r, size_t i, typename Pack<T>::Row& plus,
                             typename Pack<T>::Row& minus) {
  using P = Pack<T>;
  const uint32_t* row = r.rows + i * (r.plus_width + r.minus_width);
  const uint32_t* minus_row = row + r.plus_width;
  const uint32_t o0 = r.overflow_offset[i], split = r.overflow_split[i], o1 = r.overflow_offset[i + 1];
  typename P::Row p0 = P::row(0, 0, 0), p1 = p0, q0 = p0, q1 = p0;
  auto record = [&r](uint32_t offset) { return P::load_record(r.force + offset); };
  uint32_t j = 0;
  for (; j + 2 <= r.plus_width; j += 2) p0 = p0 + record(row[j]), p1 = p1 + record(row[j + 1]);
  if (j < r.plus_width) p0 = p0 + record(row[j]);
  for (uint32_t o = o0; o < split; ++o) p0 = p0 + record(r.overflow[o]);
  for (j = 0; j + 2 <= r.minus_width; j += 2) q0 = q0 + record(minus_row[j]), q1 = q1 + record(minus_row[j + 1]);
  if (j < r.minus_width) q0 = q0 + record(minus_row[j]);
  for (uint32_t o = split; o < o1; ++o) q0 = q0 + record(r.overflow[o]);
  plus = p0 + p1, minus = q0 + q1;
}

// m g + the sum of eq 5 at node i (mass m): (m g + plus) - minus.
template <class T>
inline typename Pack<T>::Row node_force_row(const SpringRows& r, size_t i, double m, const double g[3]) {
  typename Pack<T>::Row plus, minus;
  node_spring_sums<T>(r, i, plus, minus);
  return (Pack<T>::row(m * g[0], m * g[1], m * g[2]) + plus) - minus;
}

// m_i g + the sum of eq 5 at node i.
inline void node_force(const tofu_world& w, size_t i, double f[3]) {
  Pack<double>::store_record(f, node_force_row<double>(spring_rows(w), i, w.masses[i], w.def.gravity));
}

// The sum of eq 5 at node i alone: plus - minus.
inline void node_spring_force(const tofu_world& w, size_t i, double f[3]) {
  Triple plus, minus;
  node_spring_sums<double>(spring_rows(w), i, plus, minus);
  Pack<double>::store_record(f, plus - minus);
}

}  // namespace
}  // namespace tofu
