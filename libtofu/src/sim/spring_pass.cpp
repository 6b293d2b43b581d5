#include "sim/spring_pass.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "sim/spring_kernel.h"

namespace tofu {
namespace {

// Springs [first, last), first a multiple of 4 when the energy is summed
// (its partial sums go by e % 4).
template <bool kCut, bool kEnergy, bool kForces>
void run_range(Pass& p, size_t first, size_t last) {
  constexpr unsigned what = (kCut ? kPassCut : 0) | (kEnergy ? kPassEnergy : 0) | (kForces ? kPassForces : 0);
#if defined(TOFU_HAVE_AVX2_KERNEL)
  const size_t done = use_avx2() ? springs_avx2(p, first, last, what) : first;
#else
  const size_t done = first;
#endif
  springs<double, kCut, kEnergy, kForces>(p, done, last);
}

using RangeFn = void (*)(Pass&, size_t, size_t);

RangeFn range_fn(const SpringPassOptions& o) {
  switch ((o.cut ? 4 : 0) | (o.energy ? 2 : 0) | (o.forces ? 1 : 0)) {
    case 1: return run_range<false, false, true>;
    case 2: return run_range<false, true, false>;
    case 3: return run_range<false, true, true>;
    case 4: return run_range<true, false, false>;
    case 5: return run_range<true, false, true>;
    case 6: return run_range<true, true, false>;
    case 7: return run_range<true, true, true>;
    default: return nullptr;
  }
}

// One part of the pass: a run of whole blocks, each block's energy summed
// on its own (w.block_elastic) so that the total does not depend on where
// the parts begin.
struct PassJob {
  tofu_world* w;
  RangeFn range;
  Pass base;
  size_t cut_of_part[kMaxParts];
};

void run_part(void* context, unsigned part, unsigned parts) {
  PassJob& job = *static_cast<PassJob*>(context);
  tofu_world& w = *job.w;
  const size_t s = w.mesh->spring_count(), blocks = w.block_elastic.size();
  size_t cut = 0;
  for (size_t b = blocks * part / parts, end = blocks * (part + 1) / parts; b < end; ++b) {
    Pass p = job.base;
    job.range(p, b * kBlockSprings, std::min(s, (b + 1) * kBlockSprings));
    w.block_elastic[b] = (p.elastic[0] + p.elastic[1]) + (p.elastic[2] + p.elastic[3]);
    cut += p.cut;
  }
  job.cut_of_part[part] = cut;
}

}  // namespace

SpringPassResult spring_pass(tofu_world& w, const SpringPassOptions& o) {
  const tofu_mesh& mesh = *w.mesh;
  // With eq 5, the stored forces are those of the positions after the
  // pass; without, a cut may have made them stale.
  if (o.forces)
    w.force_cache.mark_current();
  else
    w.force_cache.invalidate();
  PassJob job{&w, range_fn(o),
              Pass{w.positions.data(), mesh.springs.data(), mesh.rest_lengths.data(), w.cut_length_squared.data(),
                   w.spring_alive.data(), w.def.material.spring_k, 0.5 * w.def.material.spring_k,
                   w.spring_force.data()},
              {}};
  if (!job.range) return {};
  if (w.pool)
    w.pool->run(run_part, &job);
  else
    run_part(&job, 0, 1);
  SpringPassResult r;
  for (unsigned t = 0; t < (w.pool ? w.pool->parts() : 1u); ++t) r.cut += job.cut_of_part[t];
  for (double e : w.block_elastic) r.elastic += e;  // in block order
  return r;
}

bool carry_spring_forces() {
#if TOFU_TEST_HOOKS
  static const bool carry = !std::getenv("TOFU_FRESH_SPRING_FORCES");
  return carry;
#else
  return true;
#endif
}

void compute_spring_forces_range(tofu_world& w, size_t first, size_t last) {
  const tofu_mesh& mesh = *w.mesh;
  Pass p{w.positions.data(), mesh.springs.data(), mesh.rest_lengths.data(), nullptr,
         w.spring_alive.data(), w.def.material.spring_k, 0.5 * w.def.material.spring_k, w.spring_force.data()};
  run_range<false, false, true>(p, first, last);
}

void patch_spring_forces(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  Pass p{w.positions.data(), mesh.springs.data(), mesh.rest_lengths.data(), nullptr,
         w.spring_alive.data(), w.def.material.spring_k, 0.5 * w.def.material.spring_k, w.spring_force.data()};
  for (uint32_t i : w.force_cache.moved())
    for (uint32_t j = mesh.node_spring_offset[i]; j < mesh.node_spring_offset[i + 1]; ++j) {
      const size_t e = mesh.node_spring_slot[j] >> 1;
      springs<double, false, false, true>(p, e, e + 1);
    }
  w.force_cache.mark_current();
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
  gt.rows.assign(n * width, uint32_t(4 * s));  // the zero record
  gt.overflow_offset.assign(n + 1, 0);
  gt.overflow_split.assign(n, 0);
  gt.overflow.clear();
  for (size_t i = 0; i < n; ++i) {
    uint32_t* row = gt.rows.data() + i * width;
    uint32_t in_plus = 0, in_minus = 0;
    std::vector<uint32_t> extra_minus;
    // The mesh lists each node's springs in spring order (node_spring_slot).
    for (uint32_t j = mesh.node_spring_offset[i]; j < mesh.node_spring_offset[i + 1]; ++j) {
      const uint32_t slot = mesh.node_spring_slot[j], e = 4 * (slot >> 1);  // the record's offset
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
  w.block_elastic.assign((s + kBlockSprings - 1) / kBlockSprings, 0.0);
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
    // From this node to the other: F_e at a first end, -F_e at a second.
    const Eigen::Vector3d d = Eigen::Vector3d(x[3 * other], x[3 * other + 1], x[3 * other + 2]) - xi;
    f += spring_scale(spring_of(d[0], d[1], d[2], mesh.rest_lengths[slot >> 1]), k, 1.0) * d;
  }
  return f;
}

}  // namespace tofu
