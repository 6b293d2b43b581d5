// Step 3: the paper's exponential integration (eqs 3-4) of m dv/dt + c v = f
// over a substep h with f held constant, which is exact for constant f:
//   a = c/m, phi = (1 - e^{-a h})/a,
//   v = v_p e^{-a h} + f phi/m,
//   x = x_p + v_p phi + f (h - phi)/c.
// Written with expm1 and a series so it stays exact as c -> 0 (alpha = 0, or
// a node that lost every spring), where (h - phi)/c -> h^2/(2m).
#include <cmath>

#include "sim/exponential_nodes.h"
#include "sim/simd.h"
#include "sim/wavefront_pass.h"

namespace tofu {
namespace {

// g(y) = (y - 1 + e^{-y}) / y^2, so that (h - phi)/c = h^2 g(a h)/m.
double drift_factor(double y) {
  if (y < 0.1) {  // series: sum_k (-y)^k/(k+2)!, to below 1e-16 relative
    double term = 0.5, sum = 0.5;
    for (int k = 1; k <= 10; ++k) {
      term *= -y / double(k + 2);
      sum += term;
    }
    return sum;
  }
  return (y + std::expm1(-y)) / (y * y);
}

}  // namespace

void compute_exponential_constants(tofu_world& w) {
  const size_t n = w.masses.size();
  const double h = w.substep;
  ExponentialConstants& k = w.exponential;
  k.decay.resize(n);
  k.velocity_to_position.resize(n);
  k.force_to_velocity.resize(n);
  k.force_to_position.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double m = w.masses[i];
    const double y = w.damping[i] / m * h;
    const double phi = y > 0 ? -std::expm1(-y) / y * h : h;
    k.decay[i] = std::exp(-y);
    k.velocity_to_position[i] = phi;
    k.force_to_velocity[i] = phi / m;
    k.force_to_position[i] = h * h * drift_factor(y) / m;
  }
}

void integrate_node_range(tofu_world& w, size_t first, size_t last) {
#if defined(TOFU_HAVE_AVX2_KERNEL)
  if (use_avx2())
    integrate_nodes_avx2(w, first, last);
  else
#endif
    integrate_nodes<double>(w, first, last);
}

namespace {

// One part of the nodes (every node is independent of the others).
void integrate_part(void* context, unsigned part, unsigned parts) {
  tofu_world& w = *static_cast<tofu_world*>(context);
  const size_t n = w.masses.size();
  integrate_node_range(w, n * part / parts, n * (part + 1) / parts);
}

}  // namespace

void integrate_exponential(tofu_world& w) {
  if (wavefront_makes_spring_forces(w))  // eq 5 made as the node pass goes
    run_wavefront(w);
  else if (w.pool)
    w.pool->run(integrate_part, &w);
  else
    integrate_part(&w, 0, 1);
  double* x = w.positions.data();
  double* v = w.velocities.data();
  const ExponentialConstants& k = w.exponential;
  // A sliding node also feels its contact's force; the update is linear in
  // f, so adding that force's share afterwards is the same update.
  for (const Contact& c : w.contacts) {
    if (c.hold != kSliding) continue;
    const size_t i = c.node;
    for (int d = 0; d < 3; ++d) {
      x[3 * i + d] += c.slide_force[d] * k.force_to_position[i];
      v[3 * i + d] += c.slide_force[d] * k.force_to_velocity[i];
    }
  }
}

}  // namespace tofu
