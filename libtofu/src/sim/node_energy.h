// The nodes' share of the energies (sim/energy.cpp): kinetic m v^2 / 2 and
// gravity's -m g.x, summed over the nodes in index order into four
// interleaved partial sums (node i into sum i % 4), added in a fixed order:
// the same bits every run, without one long chain of dependent adds.
// Written once for its two users: update_energy's own loop, and the
// exponential integrator's last node pass of a tick, which sums them as it
// writes the final positions and velocities (sim/exponential_nodes.h), so
// that the closing pass need not read them all again.
#pragma once

#include <cstddef>

namespace tofu {

struct NodeEnergySums {
  double kinetic[4] = {0, 0, 0, 0};
  double potential[4] = {0, 0, 0, 0};
  bool summed = false;  // over every node, at the tick's final state

  // Node i of mass m at x with velocity v, gravity g.
  void add(size_t i, double m, const double* x, const double* v, const double* g) {
    kinetic[i & 3] += 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    potential[i & 3] -= m * (g[0] * x[0] + g[1] * x[1] + g[2] * x[2]);
  }
  double kinetic_total() const { return (kinetic[0] + kinetic[1]) + (kinetic[2] + kinetic[3]); }
  double potential_total() const { return (potential[0] + potential[1]) + (potential[2] + potential[3]); }
};

}  // namespace tofu
