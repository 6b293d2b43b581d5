// Step 3: the paper's exponential integration (eqs 3-4) of m dv/dt + c v = f
// over a substep h with f held constant, which is exact for constant f:
//   a = c/m, phi = (1 - e^{-a h})/a,
//   v = v_p e^{-a h} + f phi/m,
//   x = x_p + v_p phi + f (h - phi)/c.
// Written with expm1 and a series so it stays exact as c -> 0 (alpha = 0, or
// a node that lost every spring), where (h - phi)/c -> h^2/(2m).
#include <cmath>

#include "sim/simd.h"
#include "sim/spring_pass.h"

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

namespace {

// The free nodes' update, node by node: eq 5's sum at the node
// (node_force), then eqs 3-4 with the node's constants.
void integrate_nodes_scalar(tofu_world& w, size_t first, size_t last) {
  double* x = w.positions.data();
  double* v = w.velocities.data();
  const ExponentialConstants& k = w.exponential;
  const uint8_t* hold = w.hold.data();
  for (size_t i = first; i < last; ++i) {
    if (hold[i] == kStuck) continue;  // carried by its body for the whole tick
    double f[3];
    node_force(w, i, f);
    const double decay = k.decay[i], vx = k.velocity_to_position[i];
    const double fv = k.force_to_velocity[i], fx = k.force_to_position[i];
    for (int d = 0; d < 3; ++d) {
      const double vp = v[3 * i + d];
      x[3 * i + d] += vp * vx + f[d] * fx;
      v[3 * i + d] = vp * decay + f[d] * fv;
    }
  }
}

#if defined(TOFU_HAVE_AVX2_KERNEL)
// The same with the sum of eq 5 in one register: the same additions per
// component in the same order, so the same bits. Positions and velocities
// are read and written as scalars: a masked store followed by a masked load
// of the next node's overlapping 32 bytes would stall on every node.
__attribute__((target("avx2"))) void integrate_nodes_avx2(tofu_world& w, size_t first, size_t last) {
  double* x = w.positions.data();
  double* v = w.velocities.data();
  const double* mass = w.masses.data();
  const double* decay = w.exponential.decay.data();
  const double* to_x = w.exponential.velocity_to_position.data();
  const double* f_to_v = w.exponential.force_to_velocity.data();
  const double* f_to_x = w.exponential.force_to_position.data();
  const uint8_t* hold = w.hold.data();
  const double g[3] = {w.def.gravity[0], w.def.gravity[1], w.def.gravity[2]};
  const double* sf = w.spring_force.data();
  const SpringGather& gt = w.gather;
  const uint32_t plus_width = gt.plus_width, minus_width = gt.minus_width, width = plus_width + minus_width;
  const uint32_t* over = gt.overflow.data();
  const uint32_t* over_offset = gt.overflow_offset.data();
  const uint32_t* over_split = gt.overflow_split.data();
  for (size_t i = first; i < last; ++i) {
    if (hold[i] == kStuck) continue;
    const double m = mass[i];
    const uint32_t* row = gt.rows.data() + i * width;
    const __m256d weight = _mm256_setr_pd(m * g[0], m * g[1], m * g[2], 0.0);
    __m256d p0 = _mm256_setzero_pd(), p1 = p0, q0 = p0, q1 = p0;  // node_force's four chains
#define TOFU_RECORD(offset) _mm256_load_pd(sf + (offset))
    uint32_t j = 0;
    for (; j + 2 <= plus_width; j += 2) {
      p0 = _mm256_add_pd(p0, TOFU_RECORD(row[j]));
      p1 = _mm256_add_pd(p1, TOFU_RECORD(row[j + 1]));
    }
    if (j < plus_width) p0 = _mm256_add_pd(p0, TOFU_RECORD(row[j]));
    for (uint32_t o = over_offset[i]; o < over_split[i]; ++o) p0 = _mm256_add_pd(p0, TOFU_RECORD(over[o]));
    const uint32_t* minus = row + plus_width;
    for (j = 0; j + 2 <= minus_width; j += 2) {
      q0 = _mm256_add_pd(q0, TOFU_RECORD(minus[j]));
      q1 = _mm256_add_pd(q1, TOFU_RECORD(minus[j + 1]));
    }
    if (j < minus_width) q0 = _mm256_add_pd(q0, TOFU_RECORD(minus[j]));
    for (uint32_t o = over_split[i]; o < over_offset[i + 1]; ++o) q0 = _mm256_add_pd(q0, TOFU_RECORD(over[o]));
#undef TOFU_RECORD
    const __m256d sum = _mm256_sub_pd(_mm256_add_pd(weight, _mm256_add_pd(p0, p1)), _mm256_add_pd(q0, q1));
    alignas(32) double f[4];
    _mm256_store_pd(f, sum);
    for (int d = 0; d < 3; ++d) {
      const double vp = v[3 * i + d];
      x[3 * i + d] += vp * to_x[i] + f[d] * f_to_x[i];
      v[3 * i + d] = vp * decay[i] + f[d] * f_to_v[i];
    }
  }
}
#endif

// One thread's share of the nodes (every node is independent of the others).
void integrate_part(void* context, unsigned part, unsigned parts) {
  tofu_world& w = *static_cast<tofu_world*>(context);
  const size_t n = w.masses.size(), first = n * part / parts, last = n * (part + 1) / parts;
#if defined(TOFU_HAVE_AVX2_KERNEL)
  if (use_avx2())
    integrate_nodes_avx2(w, first, last);
  else
#endif
    integrate_nodes_scalar(w, first, last);
}

}  // namespace

void integrate_exponential(tofu_world& w) {
  if (w.pool)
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
