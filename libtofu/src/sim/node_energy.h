// The nodes' kinetic and gravitational energies (energy.cpp: update_energy),
// written once over the number type T of sim/wide.h: double, one node at a
// time (energy.cpp), or Wide4, four at a time (energy_avx2.cpp, compiled
// with -mavx2). Node i goes into partial sum i % 4 in both, by the same
// operations in the same order, so both give the same bits.
#pragma once

#include <cstddef>

#include "sim/wide.h"

namespace tofu {

struct NodeEnergies {
  const double* x;     // 3 per node
  const double* v;     // 3 per node
  const double* mass;  // 1 per node
  double g[3];
  double kinetic[4] = {0, 0, 0, 0};    // node i into sum i % 4
  double potential[4] = {0, 0, 0, 0};  // -m g.x
};

// Nodes [first, last): first a multiple of 4 for packs of four; as many
// whole packs as fit. Returns where they stop.
size_t node_energies_avx2(NodeEnergies& p, size_t first, size_t last);  // energy_avx2.cpp

namespace {

template <class T>
size_t node_energies(NodeEnergies& p, size_t first, size_t last) {
  using P = Pack<T>;
  const T half(0.5), g0(p.g[0]), g1(p.g[1]), g2(p.g[2]);
  size_t i = first;
  if constexpr (P::lanes == 1) {
    for (; i < last; ++i) {
      const double m = p.mass[i];
      const double* vi = p.v + 3 * i;
      const double* xi = p.x + 3 * i;
      p.kinetic[i & 3] += half * m * ((vi[0] * vi[0] + vi[1] * vi[1]) + vi[2] * vi[2]);
      p.potential[i & 3] -= m * ((g0 * xi[0] + g1 * xi[1]) + g2 * xi[2]);
    }
  } else {
    T kinetic = P::load(p.kinetic), potential = P::load(p.potential);
    for (; i + 4 <= last; i += 4) {
      const double* vs[4] = {p.v + 3 * i, p.v + 3 * i + 3, p.v + 3 * i + 6, p.v + 3 * i + 9};
      const double* xs[4] = {p.x + 3 * i, p.x + 3 * i + 3, p.x + 3 * i + 6, p.x + 3 * i + 9};
      T v[3], x[3];
      load_points(vs, v);
      load_points(xs, x);
      const T m = P::load(p.mass + i);
      kinetic = kinetic + half * m * ((v[0] * v[0] + v[1] * v[1]) + v[2] * v[2]);
      potential = potential - m * ((g0 * x[0] + g1 * x[1]) + g2 * x[2]);
    }
    P::store(p.kinetic, kinetic);
    P::store(p.potential, potential);
  }
  return i;
}

}  // namespace
}  // namespace tofu
