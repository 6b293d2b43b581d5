// tofu_world_stable_time_step: the largest tau at which the explicit
// integrators stay stable. The fastest mode of the network, omega^2 =
// largest eigenvalue of M^-1/2 K M^-1/2 (K the stiffness of the live
// springs at the current positions), is found by power iteration; its
// damping rate a = c/m is the mass-weighted mean of c_i/m_i over that mode.
// One substep of the integrator applied to x'' + a x' + omega^2 x = 0 is a
// 2x2 linear map (its row's stability map, sim/integrators.cpp); the step
// is stable while its spectral radius is <= 1, and
// the largest such h, times the substeps, is the answer.
#include <cmath>
#include <complex>
#include <limits>

#include "core/error.h"
#include "sim/integrators.h"
#include "sim/spring_law.h"
#include "sim/world.h"

namespace tofu {

double largest_eigenvalue(size_t dimension, const std::function<void(const std::vector<double>&, std::vector<double>&)>& apply,
                          int max_iterations, double tolerance, std::vector<double>& q) {
  q.resize(dimension);
  uint64_t seed = 0x9E3779B97F4A7C15ull;  // a small LCG
  for (double& v : q) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    v = double(seed >> 11) / double(1ull << 53) - 0.5;
  }
  std::vector<double> next(dimension);
  double lambda = 0;
  for (int it = 0; it < max_iterations; ++it) {
    double norm = 0;
    for (double v : q) norm += v * v;
    norm = std::sqrt(norm);
    if (!(norm > 0)) break;
    for (double& v : q) v /= norm;
    apply(q, next);
    double rayleigh = 0;
    for (size_t i = 0; i < dimension; ++i) rayleigh += q[i] * next[i];
    const bool converged = it > 20 && std::abs(rayleigh - lambda) <= tolerance * std::abs(rayleigh);
    lambda = rayleigh;
    q.swap(next);
    if (converged) break;
  }
  return lambda;
}

namespace {

struct Mode {
  double omega2 = 0;  // 1/s^2
  double rate = 0;    // a = c/m of the mode, 1/s
};

// y = M^-1/2 K M^-1/2 x over the live springs (K clamped like the implicit
// integrator's, which at rest is the plain k u u^T).
void apply_scaled_stiffness(const tofu_world& w, const std::vector<double>& inv_sqrt_m,
                            const std::vector<double>& in, std::vector<double>& out) {
  const tofu_mesh& mesh = *w.mesh;
  const double* x = w.positions.data();
  const double k = w.def.material.spring_k;
  std::fill(out.begin(), out.end(), 0.0);
  for (size_t e = 0; e < mesh.spring_count(); ++e) {
    if (!w.spring_alive[e]) continue;
    const size_t a = mesh.springs[2 * e], b = mesh.springs[2 * e + 1];
    const Eigen::Vector3d d(x[3 * b] - x[3 * a], x[3 * b + 1] - x[3 * a + 1], x[3 * b + 2] - x[3 * a + 2]);
    SpringStiffness stiffness;
    if (!spring_stiffness(d, mesh.rest_lengths[e], stiffness)) continue;
    const Eigen::Vector3d ua = Eigen::Vector3d(&in[3 * a]) * inv_sqrt_m[a];
    const Eigen::Vector3d ub = Eigen::Vector3d(&in[3 * b]) * inv_sqrt_m[b];
    const Eigen::Vector3d f = stiffness_times(k, stiffness, ua - ub);
    for (int r = 0; r < 3; ++r) {
      out[3 * a + r] += f[r] * inv_sqrt_m[a];
      out[3 * b + r] -= f[r] * inv_sqrt_m[b];
    }
  }
}

Mode fastest_mode(const tofu_world& w) {
  const size_t n = w.masses.size();
  std::vector<double> inv_sqrt_m(n), q;
  for (size_t i = 0; i < n; ++i) inv_sqrt_m[i] = 1.0 / std::sqrt(w.masses[i]);
  const double lambda = largest_eigenvalue(
      3 * n, [&](const std::vector<double>& u, std::vector<double>& out) { apply_scaled_stiffness(w, inv_sqrt_m, u, out); },
      500, 1e-7, q);
  // q ~ M^1/2 u: the mode's weight at node i is |q_i|^2 = m_i |u_i|^2.
  double weight = 0, weighted_rate = 0;
  for (size_t i = 0; i < n; ++i) {
    const double wi = q[3 * i] * q[3 * i] + q[3 * i + 1] * q[3 * i + 1] + q[3 * i + 2] * q[3 * i + 2];
    weight += wi;
    weighted_rate += wi * w.damping[i] / w.masses[i];
  }
  return {lambda, weight > 0 ? weighted_rate / weight : 0.0};
}

// Spectral radius of the integrator's one-substep map for the mode.
double amplification(StabilityMap map, const Mode& m, double h) {
  double a[4];
  map(m.omega2, m.rate, h, a);
  const double trace = a[0] + a[3], det = a[0] * a[3] - a[1] * a[2];
  const std::complex<double> root = std::sqrt(std::complex<double>(trace * trace / 4 - det));
  return std::max(std::abs(trace / 2 + root), std::abs(trace / 2 - root));
}

}  // namespace

// The largest stable substep h (not tau) of the world's integrator; +inf
// for the unconditionally stable ones and for a network with no live spring.
double stable_substep(const tofu_world& w) {
  const double unbounded = std::numeric_limits<double>::infinity();
  const StabilityMap integrator = integrator_of(w).stability;
  if (!integrator) return unbounded;
  const Mode mode = fastest_mode(w);
  if (!(mode.omega2 > 0)) return unbounded;
  // Walk h up until the map first amplifies, then bisect that crossing.
  const double tiny = 1e-3 / std::sqrt(mode.omega2);
  double lo = tiny, hi = tiny;
  while (amplification(integrator, mode, hi) <= 1 + 1e-12) {
    lo = hi;
    hi *= 1.05;
    if (hi > 1e6) return unbounded;
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (amplification(integrator, mode, mid) <= 1 + 1e-12 ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace tofu

extern "C" tofu_status tofu_world_stable_time_step(const tofu_world* w, double* out) {
  using namespace tofu;
  if (!w) return fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  TOFU_GUARD_BEGIN
  *out = (w->solid ? solid_stable_substep(*w) : stable_substep(*w)) * w->def.substeps;
  return TOFU_OK;
  TOFU_GUARD_END
}
