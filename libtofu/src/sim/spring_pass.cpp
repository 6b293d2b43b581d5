#include "sim/spring_pass.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "sim/spring_kernel.h"

namespace tofu {
namespace {

template <bool kCut, bool kEnergy, bool kForces>
void run(Pass& p, size_t count) {
  constexpr unsigned what = (kCut ? kPassCut : 0) | (kEnergy ? kPassEnergy : 0) | (kForces ? kPassForces : 0);
#if defined(TOFU_HAVE_AVX2_KERNEL)
  const size_t done = use_avx2() ? springs_avx2(p, count, what) : 0;
#else
  const size_t done = 0;
#endif
  springs_scalar<kCut, kEnergy, kForces>(p, done, count);
}

}  // namespace

SpringPassResult spring_pass(tofu_world& w, const SpringPassOptions& o) {
  const tofu_mesh& mesh = *w.mesh;
  Pass p{w.positions.data(), mesh.springs.data(), mesh.rest_lengths.data(), w.cut_length_squared.data(),
         w.spring_alive.data(), w.def.material.spring_k, 0.5 * w.def.material.spring_k, w.spring_force.data()};
  const size_t s = mesh.spring_count();
  const int mode = (o.cut ? 4 : 0) | (o.energy ? 2 : 0) | (o.forces ? 1 : 0);
  switch (mode) {
    case 1: run<false, false, true>(p, s); break;
    case 2: run<false, true, false>(p, s); break;
    case 3: run<false, true, true>(p, s); break;
    case 4: run<true, false, false>(p, s); break;
    case 5: run<true, false, true>(p, s); break;
    case 6: run<true, true, false>(p, s); break;
    case 7: run<true, true, true>(p, s); break;
    default: break;
  }
  w.spring_forces_ready = false;
  return {p.cut, (p.elastic[0] + p.elastic[1]) + (p.elastic[2] + p.elastic[3])};
}

bool carry_spring_forces() {
  static const bool carry = !std::getenv("TOFU_FRESH_SPRING_FORCES");
  return carry;
}

void patch_spring_forces(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  Pass p{w.positions.data(), mesh.springs.data(), mesh.rest_lengths.data(), nullptr,
         w.spring_alive.data(), w.def.material.spring_k, 0.5 * w.def.material.spring_k, w.spring_force.data()};
  for (uint32_t i : w.moved_nodes)
    for (uint32_t j = mesh.node_spring_offset[i]; j < mesh.node_spring_offset[i + 1]; ++j)
      one_spring<false, false, true>(p, mesh.node_spring_slot[j] >> 1);
  w.moved_nodes.clear();
}

// Row widths: the largest count at a node, but at most kMaxRowWidth, so a
// mesh with a few very busy nodes keeps small rows and lists their extra
// springs in the overflow.
constexpr uint32_t kMaxRowWidth = 8;

void build_spring_gather(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t n = mesh.node_count(), s = mesh.spring_count();
  std::vector<uint32_t> plus(n, 0), minus(n, 0);
  for (size_t e = 0; e < s; ++e) ++plus[mesh.springs[2 * e]], ++minus[mesh.springs[2 * e + 1]];
  SpringGather& gt = w.gather;
  gt.plus_width = std::min(kMaxRowWidth, n ? *std::max_element(plus.begin(), plus.end()) : 0u);
  gt.minus_width = std::min(kMaxRowWidth, n ? *std::max_element(minus.begin(), minus.end()) : 0u);
  const uint32_t width = gt.plus_width + gt.minus_width;
  gt.rows.assign(n * width, uint32_t(s));  // s: the zero record
  gt.overflow_offset.assign(n + 1, 0);
  gt.overflow_split.assign(n, 0);
  gt.overflow.clear();
  for (size_t i = 0; i < n; ++i) {
    uint32_t* row = gt.rows.data() + i * width;
    uint32_t in_plus = 0, in_minus = 0;
    std::vector<uint32_t> extra_minus;
    // The mesh lists each node's springs in spring order (node_spring_slot).
    for (uint32_t j = mesh.node_spring_offset[i]; j < mesh.node_spring_offset[i + 1]; ++j) {
      const uint32_t slot = mesh.node_spring_slot[j], e = slot >> 1;
      if ((slot & 1) == 0) {
        if (in_plus < gt.plus_width) row[in_plus++] = e;
        else gt.overflow.push_back(e);
      } else {
        if (in_minus < gt.minus_width) row[gt.plus_width + in_minus++] = e;
        else extra_minus.push_back(e);
      }
    }
    gt.overflow_split[i] = uint32_t(gt.overflow.size());
    gt.overflow.insert(gt.overflow.end(), extra_minus.begin(), extra_minus.end());
    gt.overflow_offset[i + 1] = uint32_t(gt.overflow.size());
  }
  w.spring_force.assign(4 * (s + 1), 0.0);
  w.moved_nodes.reserve(n);
}

Eigen::Vector3d spring_force_at(const tofu_world& w, uint32_t node) {
  const tofu_mesh& mesh = *w.mesh;
  const double* x = w.positions.data();
  const double k = w.def.material.spring_k;
  const Eigen::Vector3d xi(x[3 * node], x[3 * node + 1], x[3 * node + 2]);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (uint32_t j = mesh.node_spring_offset[node]; j < mesh.node_spring_offset[node + 1]; ++j) {
    const uint32_t slot = mesh.node_spring_slot[j];
    if (!w.spring_alive[slot >> 1]) continue;
    const uint32_t other = mesh.springs[slot ^ 1];
    const Eigen::Vector3d d = Eigen::Vector3d(x[3 * other], x[3 * other + 1], x[3 * other + 2]) - xi;
    const double len = d.norm();
    if (len == 0) continue;
    f += k * (len - mesh.rest_lengths[slot >> 1]) / len * d;
  }
  return f;
}

}  // namespace tofu
