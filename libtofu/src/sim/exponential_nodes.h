// The node pass of the exponential integrator (integrate_exponential.cpp),
// written once over the number type T of sim/wide.h: eq 5's sum at each
// node that is not stuck, then eqs 3-4 with the node's constants. The
// scalar instance runs in integrate_exponential.cpp, the AVX2 one (each
// node's sum in one register, four nodes' eqs 3-4 in three packs) in
// integrate_exponential_avx2.cpp; the same operations per component in the
// same order, so the same bits.
#pragma once

#include "sim/spring_pass.h"

namespace tofu {

void integrate_nodes_avx2(tofu_world& w, size_t first, size_t last);  // integrate_exponential_avx2.cpp
// Nodes [first, last) by the vector loop where the CPU has it, else the
// scalar one (integrate_exponential.cpp).
void integrate_node_range(tofu_world& w, size_t first, size_t last);

namespace {

// Eqs 3-4 at node i from its force f: x += v_p phi + f (h - phi)/c,
// v = v_p e^{-ah} + f phi/m, component by component.
struct NodeUpdate {
  double* x;
  double* v;
  const double* decay;
  const double* to_x;
  const double* f_to_v;
  const double* f_to_x;

  void operator()(size_t i, const double f[3]) const {
    for (int d = 0; d < 3; ++d) {
      const double vp = v[3 * i + d];
      x[3 * i + d] += vp * to_x[i] + f[d] * f_to_x[i];
      v[3 * i + d] = vp * decay[i] + f[d] * f_to_v[i];
    }
  }
};

template <class T>
void integrate_nodes(tofu_world& w, size_t first, size_t last) {
  const NodeUpdate update{w.positions.data(),
                          w.velocities.data(),
                          w.exponential.decay.data(),
                          w.exponential.velocity_to_position.data(),
                          w.exponential.force_to_velocity.data(),
                          w.exponential.force_to_position.data()};
  const double* mass = w.masses.data();
  const uint8_t* hold = w.hold.data();
  const double g[3] = {w.def.gravity[0], w.def.gravity[1], w.def.gravity[2]};
  const SpringRows rows = spring_rows(w);
  // Positions and velocities as scalars: a vector store followed by a
  // vector load of the next node's overlapping 32 bytes would stall.
  auto one = [&](size_t i) {
    if (hold[i] == kStuck) return;  // carried by its body for the whole tick
    alignas(32) double f[4];
    Pack<T>::store_record(f, node_force_row<T>(rows, i, mass[i], g));
    update(i, f);
  };
  size_t i = first;
  // With packs of four, four nodes at a time instead: their twelve
  // positions and velocities as three packs each, one load and one store of
  // each 32 bytes, the same operations lane by lane as update(), so the
  // same bits (measured: docs/performance.md). A group with a stuck
  // node goes node by node.
  if constexpr (Pack<T>::lanes == 4) {
    using P = Pack<T>;
    for (; i + 4 <= last; i += 4) {
      if (hold[i] == kStuck || hold[i + 1] == kStuck || hold[i + 2] == kStuck || hold[i + 3] == kStuck) {
        for (size_t j = 0; j < 4; ++j) one(i + j);
        continue;
      }
      typename P::Row r[4];
      for (size_t j = 0; j < 4; ++j) r[j] = node_force_row<T>(rows, i + j, mass[i + j], g);
      T f[3], to_x[3], f_to_x[3], decay[3], f_to_v[3];
      P::rows_to_points(r, f);
      P::spread_over_points(P::load(update.to_x + i), to_x);
      P::spread_over_points(P::load(update.f_to_x + i), f_to_x);
      P::spread_over_points(P::load(update.decay + i), decay);
      P::spread_over_points(P::load(update.f_to_v + i), f_to_v);
      double* x = update.x + 3 * i;
      double* v = update.v + 3 * i;
      for (size_t k = 0; k < 3; ++k) {
        const T vp = P::load(v + 4 * k);
        P::store(x + 4 * k, P::load(x + 4 * k) + (vp * to_x[k] + f[k] * f_to_x[k]));
        P::store(v + 4 * k, vp * decay[k] + f[k] * f_to_v[k]);
      }
    }
  }
  for (; i < last; ++i) one(i);
}

}  // namespace
}  // namespace tofu
