// Step 3 by symplectic (semi-implicit) Euler, the usual explicit baseline:
//   v' = (v + h f/m) / (1 + h c/m),   x' = x + h v'.
// The springs are explicit; the damping of eq 1 is taken implicitly, so
// Table 1's heavy damping (c h / m of order 50) cannot flip the velocity,
// and a node under a constant force reaches the exact terminal speed f/c.
#include "sim/spring_pass.h"

namespace tofu {

void compute_damping_decay(tofu_world& w) {
  const size_t n = w.masses.size();
  w.damping_decay.resize(n);
  w.substep_over_mass.resize(n);
  for (size_t i = 0; i < n; ++i) {
    w.damping_decay[i] = 1.0 / (1.0 + w.damping[i] * w.substep / w.masses[i]);
    w.substep_over_mass[i] = w.substep / w.masses[i];
  }
}

void integrate_symplectic_euler(tofu_world& w) {
  const size_t n = w.masses.size();
  const double h = w.substep;
  double* x = w.positions.data();
  double* v = w.velocities.data();
  const uint8_t* hold = w.hold.data();
  for (size_t i = 0; i < n; ++i) {
    if (hold[i] == kStuck) continue;
    double f[3];
    node_force(w, i, f);
    const double to_velocity = w.substep_over_mass[i], decay = w.damping_decay[i];
    for (int d = 0; d < 3; ++d) {
      v[3 * i + d] = (v[3 * i + d] + f[d] * to_velocity) * decay;
      x[3 * i + d] += h * v[3 * i + d];
    }
  }
  add_sliding_forces_symplectic(w);
}

// The update is linear in f: a sliding node's contact force adds its share
// afterwards (the paper model and the solid model alike).
void add_sliding_forces_symplectic(tofu_world& w) {
  const double h = w.substep;
  double* x = w.positions.data();
  double* v = w.velocities.data();
  for (const Contact& c : w.contacts) {
    if (c.hold != kSliding) continue;
    const size_t i = c.node;
    for (int d = 0; d < 3; ++d) {
      const double dv = c.slide_force[d] * h / w.masses[i] * w.damping_decay[i];
      v[3 * i + d] += dv;
      x[3 * i + d] += h * dv;
    }
  }
}

}  // namespace tofu
