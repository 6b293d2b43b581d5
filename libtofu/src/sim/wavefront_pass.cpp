#include "sim/wavefront_pass.h"

#include <algorithm>
#include <cstdlib>

#include "sim/exponential_nodes.h"
#include "sim/spring_pass.h"

namespace tofu {
namespace {

// Nodes a chunk: their records (about 7 springs a node, 32 B each) stay in
// the first-level cache between eq 5 and the node sums.
constexpr size_t kChunkNodes = 128;

bool separate_passes_asked() {
#if TOFU_TEST_HOOKS
  static const bool asked = std::getenv("TOFU_SEPARATE_SPRING_PASS") != nullptr;
  return asked;
#else
  return false;
#endif
}

struct Part {
  size_t first, last, tail;  // nodes; the springs of [tail, last) reach past last
};

Part part_of(const tofu_world& w, unsigned part, unsigned parts) {
  const size_t n = w.masses.size(), first = n * part / parts, last = n * (part + 1) / parts;
  const std::vector<uint32_t>& reach = w.exponential.reach;
  const size_t tail = size_t(std::lower_bound(reach.begin() + first, reach.begin() + last, uint32_t(last)) -
                             reach.begin());
  return {first, last, tail};
}

void tail_springs(void* context, unsigned part, unsigned parts) {
  tofu_world& w = *static_cast<tofu_world*>(context);
  const Part p = part_of(w, part, parts);
  const uint32_t* first_spring = w.exponential.first_spring.data();
  compute_spring_forces_range(w, first_spring[p.tail], first_spring[p.last]);
}

void sweep(void* context, unsigned part, unsigned parts) {
  tofu_world& w = *static_cast<tofu_world*>(context);
  const Part p = part_of(w, part, parts);
  const uint32_t* first_spring = w.exponential.first_spring.data();
  for (size_t c = p.first; c < p.last;) {
    const size_t end = std::min(p.last, c + kChunkNodes);
    if (c < p.tail) compute_spring_forces_range(w, first_spring[c], first_spring[std::min(end, p.tail)]);
    integrate_node_range(w, c, end);
    c = end;
  }
}

}  // namespace

void build_wavefront(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t n = mesh.node_count(), s = mesh.spring_count();
  ExponentialConstants& k = w.exponential;
  k.first_spring.clear();
  k.reach.clear();
  if (separate_passes_asked()) return;
  const uint32_t* ends = mesh.springs.data();
  for (size_t e = 0; e < s; ++e)
    if (ends[2 * e] >= ends[2 * e + 1] || (e > 0 && ends[2 * e] < ends[2 * e - 2])) return;
  k.first_spring.assign(n + 1, 0);
  for (size_t e = 0; e < s; ++e) ++k.first_spring[ends[2 * e] + 1];
  for (size_t a = 0; a < n; ++a) k.first_spring[a + 1] += k.first_spring[a];
  k.reach.resize(n);
  uint32_t farthest = 0;
  for (size_t a = 0; a < n; ++a) {
    farthest = std::max(farthest, uint32_t(a));
    for (uint32_t e = k.first_spring[a]; e < k.first_spring[a + 1]; ++e) farthest = std::max(farthest, ends[2 * e + 1]);
    k.reach[a] = farthest;
  }
}

bool wavefront_makes_spring_forces(const tofu_world& w) {
  return !w.exponential.first_spring.empty() && !(w.force_cache.current() && carry_spring_forces());
}

void run_wavefront(tofu_world& w) {
  if (w.pool) {
    w.pool->run(tail_springs, &w);
    w.pool->run(sweep, &w);
  } else {
    sweep(&w, 0, 1);
  }
}

}  // namespace tofu
