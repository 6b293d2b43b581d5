// Eq 5: f_i = -sum_j k (x_i - x_j)/|x_i - x_j| (|x_i - x_j| - l0_ij), plus
// gravity m_i g, plus the extra force of the nodes sliding on a contact.
#include <cmath>

#include "sim/world.h"

namespace tofu {

void accumulate_forces(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t n = w.masses.size(), s = mesh.spring_count();
  const double* x = w.positions.data();
  double* f = w.forces.data();
  const double gx = w.def.gravity[0], gy = w.def.gravity[1], gz = w.def.gravity[2];
  for (size_t i = 0; i < n; ++i) {
    const double m = w.masses[i];
    f[3 * i] = m * gx;
    f[3 * i + 1] = m * gy;
    f[3 * i + 2] = m * gz;
  }
  const uint32_t* ends = mesh.springs.data();
  const double* rest = mesh.rest_lengths.data();
  const uint8_t* alive = w.spring_alive.data();
  const double k = w.def.material.spring_k;
  for (size_t e = 0; e < s; ++e) {
    if (!alive[e]) continue;  // a cut spring exerts no force
    const size_t a = 3 * size_t(ends[2 * e]), b = 3 * size_t(ends[2 * e + 1]);
    const double dx = x[b] - x[a], dy = x[b + 1] - x[a + 1], dz = x[b + 2] - x[a + 2];
    const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (len == 0) continue;  // no direction: a zero-length spring pushes nowhere
    const double scale = k * (len - rest[e]) / len;  // > 0 stretched: a is pulled to b
    f[a] += scale * dx, f[a + 1] += scale * dy, f[a + 2] += scale * dz;
    f[b] -= scale * dx, f[b + 1] -= scale * dy, f[b + 2] -= scale * dz;
  }
  for (const Contact& c : w.contacts) {
    if (c.hold != kSliding) continue;
    for (int d = 0; d < 3; ++d) f[3 * size_t(c.node) + d] += c.slide_force[d];
  }
}

Eigen::Vector3d spring_force_at(const tofu_world& w, uint32_t node) {
  const tofu_mesh& mesh = *w.mesh;
  const double* x = w.positions.data();
  const double k = w.def.material.spring_k;
  const Eigen::Vector3d xi(x[3 * node], x[3 * node + 1], x[3 * node + 2]);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (uint32_t j = mesh.node_spring_offset[node]; j < mesh.node_spring_offset[node + 1]; ++j) {
    const uint32_t e = mesh.node_spring_index[j];
    if (!w.spring_alive[e]) continue;
    const uint32_t other = mesh.springs[2 * e] == node ? mesh.springs[2 * e + 1] : mesh.springs[2 * e];
    const Eigen::Vector3d d = Eigen::Vector3d(x[3 * other], x[3 * other + 1], x[3 * other + 2]) - xi;
    const double len = d.norm();
    if (len == 0) continue;
    f += k * (len - mesh.rest_lengths[e]) / len * d;
  }
  return f;
}

}  // namespace tofu
