// Step 3 by extended position-based dynamics (Macklin, Mueller and
// Chentanez 2016), one substep: predict with gravity, then project every
// live spring as the distance constraint C = |x_b - x_a| - l0 with
// compliance 1/k, so the stiffness is k whatever the iteration count; the
// velocity is the positions' change. The damping of eq 1 is implicit: the
// node's effective mass is m + c h, so the prediction is damped by
// d = 1/(1 + c h/m) and the projection uses the inverse mass d/m. That
// keeps the static equilibrium (the sag under gravity) independent of the
// damping. Stuck nodes have zero inverse mass.
#include <cmath>

#include "sim/spring_law.h"
#include "sim/world.h"

namespace tofu {

void create_xpbd_state(tofu_world& w) {
  w.xpbd = std::make_unique<XpbdState>();
  w.xpbd->previous.assign(w.positions.size(), 0.0);
  w.xpbd->lambda.assign(w.mesh->spring_count(), 0.0);
}

void integrate_xpbd(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t n = w.masses.size(), s = mesh.spring_count();
  const double h = w.substep;
  double* x = w.positions.data();
  double* v = w.velocities.data();
  double* prev = w.xpbd->previous.data();
  double* lambda = w.xpbd->lambda.data();
  const uint8_t* hold = w.hold.data();
  const double* g = w.def.gravity;

  for (size_t i = 0; i < 3 * n; ++i) prev[i] = x[i];
  for (size_t i = 0; i < n; ++i) {
    if (hold[i] == kStuck) continue;
    for (int d = 0; d < 3; ++d) {
      v[3 * i + d] = (v[3 * i + d] + h * g[d]) * w.damping_decay[i];
      x[3 * i + d] += h * v[3 * i + d];
    }
  }
  for (const Contact& c : w.contacts) {
    if (c.hold != kSliding) continue;
    const size_t i = c.node;
    for (int d = 0; d < 3; ++d) {
      const double dv = c.slide_force[d] * h / w.masses[i] * w.damping_decay[i];
      v[3 * i + d] += dv;
      x[3 * i + d] += h * dv;
    }
  }

  const double compliance = 1.0 / (w.def.material.spring_k * h * h);  // alpha~ = alpha / h^2
  const uint32_t sweeps = w.def.solver_iterations ? w.def.solver_iterations : 1;
  for (size_t e = 0; e < s; ++e) lambda[e] = 0.0;
  for (uint32_t sweep = 0; sweep < sweeps; ++sweep) {
    for (size_t e = 0; e < s; ++e) {
      if (!w.spring_alive[e]) continue;
      const size_t a = mesh.springs[2 * e], b = mesh.springs[2 * e + 1];
      const double wa = hold[a] == kStuck ? 0.0 : w.damping_decay[a] / w.masses[a];
      const double wb = hold[b] == kStuck ? 0.0 : w.damping_decay[b] / w.masses[b];
      double* xa = x + 3 * a;
      double* xb = x + 3 * b;
      const double dx = xb[0] - xa[0], dy = xb[1] - xa[1], dz = xb[2] - xa[2];
      const Spring<double> spring = spring_of(dx, dy, dz, mesh.rest_lengths[e]);  // C = |d| - l0: the stretch
      const double len = spring.length;
      if (len == 0) continue;
      const double dl = (-spring.stretch - compliance * lambda[e]) / (wa + wb + compliance);
      lambda[e] += dl;
      const double nx = dx / len * dl, ny = dy / len * dl, nz = dz / len * dl;
      xa[0] -= wa * nx, xa[1] -= wa * ny, xa[2] -= wa * nz;
      xb[0] += wb * nx, xb[1] += wb * ny, xb[2] += wb * nz;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (hold[i] == kStuck) continue;
    for (int d = 0; d < 3; ++d) v[3 * i + d] = (x[3 * i + d] - prev[3 * i + d]) / h;
  }
}

}  // namespace tofu
