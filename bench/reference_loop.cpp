#include "reference_loop.h"

#include <algorithm>
#include <cmath>

namespace tofu_bench {

ReferenceLoop::ReferenceLoop(const tofu_mesh* mesh, const tofu_world* world) {
  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  tofu_mesh_get_info(mesh, &info);
  tofu_world_def def{};
  def.struct_size = sizeof def;
  tofu_world_get_def(world, &def);
  substeps_ = def.substeps;
  h_ = def.time_step / def.substeps;
  k_ = def.material.spring_k;
  lp_ = def.material.stretch_limit;
  for (int d = 0; d < 3; ++d) g_[d] = def.gravity[d];

  const double* x = tofu_mesh_rest_positions(mesh);
  const double* m = tofu_world_masses(world);
  const double* c = tofu_world_damping(world);
  nodes_.resize(info.node_count);
  for (size_t i = 0; i < info.node_count; ++i) {
    Node& n = nodes_[i];
    for (int d = 0; d < 3; ++d) n.x[d] = x[3 * i + d], n.v[d] = 0, n.f[d] = 0;
    n.m = m[i];
    n.c = c[i];
  }
  const uint32_t* ends = tofu_mesh_springs(mesh);
  const double* l0 = tofu_mesh_rest_lengths(mesh);
  springs_.resize(info.spring_count);
  for (size_t e = 0; e < info.spring_count; ++e) springs_[e] = Spring{ends[2 * e], ends[2 * e + 1], l0[e], true};
}

void ReferenceLoop::step() {
  const double h = h_;
  for (uint32_t s = 0; s < substeps_; ++s) {
    // Gravity, then eq 5 spring by spring.
    for (Node& n : nodes_)
      for (int d = 0; d < 3; ++d) n.f[d] = n.m * g_[d];
    for (const Spring& sp : springs_) {
      if (!sp.alive) continue;
      Node& a = nodes_[sp.a];
      Node& b = nodes_[sp.b];
      const double dx = b.x[0] - a.x[0], dy = b.x[1] - a.x[1], dz = b.x[2] - a.x[2];
      const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (l == 0) continue;
      const double s_ = k_ * (l - sp.l0) / l;
      a.f[0] += s_ * dx, a.f[1] += s_ * dy, a.f[2] += s_ * dz;
      b.f[0] -= s_ * dx, b.f[1] -= s_ * dy, b.f[2] -= s_ * dz;
    }
    // Eqs 3-4: v = v e^{-ah} + f phi/m, x = x + v phi + f (h - phi)/c,
    // a = c/m, phi = -expm1(-ah)/a (-> h as c -> 0, and (h-phi)/c -> h^2/2m).
    for (Node& n : nodes_) {
      const double a = n.c / n.m;
      const double decay = std::exp(-a * h);
      const double phi = a > 0 ? -std::expm1(-a * h) / a : h;
      const double drift = n.c > 0 ? (h - phi) / n.c : h * h / (2 * n.m);
      for (int d = 0; d < 3; ++d) {
        const double vp = n.v[d];
        n.x[d] += vp * phi + n.f[d] * drift;
        n.v[d] = vp * decay + n.f[d] * phi / n.m;
      }
    }
  }
  // Eq 8: a spring longer than l_p l0 is cut.
  for (Spring& sp : springs_) {
    if (!sp.alive) continue;
    const Node& a = nodes_[sp.a];
    const Node& b = nodes_[sp.b];
    const double dx = b.x[0] - a.x[0], dy = b.x[1] - a.x[1], dz = b.x[2] - a.x[2];
    if (std::sqrt(dx * dx + dy * dy + dz * dz) > lp_ * sp.l0) sp.alive = false;
  }
}

size_t ReferenceLoop::alive_count() const {
  return size_t(std::count_if(springs_.begin(), springs_.end(), [](const Spring& s) { return s.alive; }));
}

double ReferenceLoop::max_position_difference(const double* p) const {
  double worst = 0;
  for (size_t i = 0; i < nodes_.size(); ++i)
    for (int d = 0; d < 3; ++d) worst = std::max(worst, std::fabs(nodes_[i].x[d] - p[3 * i + d]));
  return worst;
}

}  // namespace tofu_bench
