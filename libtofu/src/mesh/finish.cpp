// Completes a mesh from its nodes and tets (or springs): springs, tet
// springs, surface flags, mass fractions, node->spring adjacency, volume.
// Adjacency is built per node with counting sorts, so the cost is linear in
// the mesh size (a million springs take a fraction of a second).
#include <algorithm>
#include <cinttypes>
#include <cmath>

#include "core/error.h"
#include "mesh/mesh_build.h"

namespace tofu {

double tet_volume(const double* a, const double* b, const double* c, const double* d) {
  const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double ad[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return (ab[0] * (ac[1] * ad[2] - ac[2] * ad[1]) - ab[1] * (ac[0] * ad[2] - ac[2] * ad[0]) +
          ab[2] * (ac[0] * ad[1] - ac[1] * ad[0])) /
         6.0;
}

namespace {

// Lists, for each node a, the neighbours b > a it is joined to, sorted and
// unique (CSR). A spring's id is its position in this list.
struct UpperAdjacency {
  std::vector<uint32_t> offset;  // node_count + 1
  std::vector<uint32_t> other;

  // `pairs` holds (a, b) with a < b, possibly repeated.
  UpperAdjacency(const std::vector<std::pair<uint32_t, uint32_t>>& pairs, size_t node_count) {
    offset.assign(node_count + 1, 0);
    for (const auto& p : pairs) ++offset[p.first + 1];
    for (size_t n = 0; n < node_count; ++n) offset[n + 1] += offset[n];
    std::vector<uint32_t> cursor(offset.begin(), offset.end() - 1);
    other.resize(pairs.size());
    for (const auto& p : pairs) other[cursor[p.first]++] = p.second;
    // Sort and deduplicate each node's list in place, then compact.
    size_t write = 0;
    uint32_t begin = 0;
    for (size_t n = 0; n < node_count; ++n) {
      const uint32_t end = offset[n + 1];
      std::sort(other.begin() + begin, other.begin() + end);
      const size_t start = write;
      for (uint32_t i = begin; i < end; ++i)
        if (i == begin || other[i] != other[i - 1]) other[write++] = other[i];
      offset[n] = static_cast<uint32_t>(start);
      begin = end;
    }
    offset[node_count] = static_cast<uint32_t>(write);
    other.resize(write);
  }

  uint32_t find(uint32_t a, uint32_t b) const {
    const auto first = other.begin() + offset[a], last = other.begin() + offset[a + 1];
    return static_cast<uint32_t>(std::lower_bound(first, last, b) - other.begin());
  }
};

// Both-ends node->spring adjacency (CSR) from the springs array.
void build_node_springs(tofu_mesh& mesh, size_t node_count) {
  const size_t spring_count = mesh.springs.size() / 2;
  mesh.node_spring_offset.assign(node_count + 1, 0);
  for (uint32_t node : mesh.springs) ++mesh.node_spring_offset[node + 1];
  for (size_t n = 0; n < node_count; ++n) mesh.node_spring_offset[n + 1] += mesh.node_spring_offset[n];
  std::vector<uint32_t> cursor(mesh.node_spring_offset.begin(), mesh.node_spring_offset.end() - 1);
  mesh.node_spring_slot.resize(2 * spring_count);
  for (size_t slot = 0; slot < 2 * spring_count; ++slot)
    mesh.node_spring_slot[cursor[mesh.springs[slot]]++] = static_cast<uint32_t>(slot);
}

tofu_status compute_rest_lengths(tofu_mesh& mesh) {
  const size_t spring_count = mesh.springs.size() / 2;
  mesh.rest_lengths.resize(spring_count);
  for (size_t s = 0; s < spring_count; ++s) {
    const uint32_t a = mesh.springs[2 * s], b = mesh.springs[2 * s + 1];
    const double* pa = &mesh.rest_positions[3 * a];
    const double* pb = &mesh.rest_positions[3 * b];
    const double length = std::sqrt((pa[0] - pb[0]) * (pa[0] - pb[0]) + (pa[1] - pb[1]) * (pa[1] - pb[1]) +
                                    (pa[2] - pb[2]) * (pa[2] - pb[2]));
    if (!(length > 0))
      return fail(TOFU_E_INVALID_ARGUMENT,
                  "spring %zu joins nodes %" PRIu32 " and %" PRIu32 " at the same position: zero rest length", s, a,
                  b);
    mesh.rest_lengths[s] = length;
  }
  return TOFU_OK;
}

tofu_status check_every_node_has_a_spring(const tofu_mesh& mesh, size_t node_count, const char* why) {
  for (size_t n = 0; n < node_count; ++n)
    if (mesh.node_spring_offset[n + 1] == mesh.node_spring_offset[n])
      return fail(TOFU_E_INVALID_ARGUMENT, "node %zu has no spring (%s)", n, why);
  return TOFU_OK;
}

}  // namespace

namespace meshing {

std::vector<uint8_t> boundary_node_flags(const uint32_t* tets, size_t tet_count, size_t node_count) {
  // Faces bucketed by their smallest node; within a bucket, (mid, max) pairs
  // that occur once are boundary faces.
  struct Face {
    uint32_t mid, max;
  };
  std::vector<uint32_t> offset(node_count + 1, 0);
  auto for_faces = [&](auto&& visit) {
    for (size_t t = 0; t < tet_count; ++t) {
      const uint32_t* q = tets + 4 * t;
      for (int skip = 0; skip < 4; ++skip) {
        uint32_t f[3], n = 0;
        for (int c = 0; c < 4; ++c)
          if (c != skip) f[n++] = q[c];
        std::sort(f, f + 3);
        visit(f);
      }
    }
  };
  for_faces([&](const uint32_t* f) { ++offset[f[0] + 1]; });
  for (size_t n = 0; n < node_count; ++n) offset[n + 1] += offset[n];
  std::vector<uint32_t> cursor(offset.begin(), offset.end() - 1);
  std::vector<Face> faces(offset.back());
  for_faces([&](const uint32_t* f) { faces[cursor[f[0]]++] = {f[1], f[2]}; });

  std::vector<uint8_t> flags(node_count, 0);
  for (size_t n = 0; n < node_count; ++n) {
    const auto first = faces.begin() + offset[n], last = faces.begin() + offset[n + 1];
    std::sort(first, last, [](const Face& a, const Face& b) { return a.mid != b.mid ? a.mid < b.mid : a.max < b.max; });
    for (auto it = first; it != last;) {
      auto run = it;
      while (run != last && run->mid == it->mid && run->max == it->max) ++run;
      if (run - it == 1) flags[n] = flags[it->mid] = flags[it->max] = 1;
      it = run;
    }
  }
  return flags;
}

}  // namespace meshing

tofu_status finish_tet_mesh(tofu_mesh& mesh) {
  const size_t node_count = mesh.rest_positions.size() / 3, tet_count = mesh.tets.size() / 4;
  if (node_count == 0 || tet_count == 0) return fail(TOFU_E_INVALID_ARGUMENT, "the mesh has no tetrahedra");
  if (node_count > UINT32_MAX || 6 * tet_count > UINT32_MAX)
    return fail(TOFU_E_INVALID_ARGUMENT, "the mesh is too large (%zu nodes, %zu tets)", node_count, tet_count);

  // Volumes: refuse inverted and flat tets (flat relative to the tet's own size).
  std::vector<double> volumes(tet_count);
  double total_volume = 0;
  for (size_t t = 0; t < tet_count; ++t) {
    const uint32_t* q = &mesh.tets[4 * t];
    const double* p[4];
    double longest = 0;
    for (int c = 0; c < 4; ++c) p[c] = &mesh.rest_positions[3 * q[c]];
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        const double d = std::sqrt((p[a][0] - p[b][0]) * (p[a][0] - p[b][0]) + (p[a][1] - p[b][1]) * (p[a][1] - p[b][1]) +
                                   (p[a][2] - p[b][2]) * (p[a][2] - p[b][2]));
        longest = std::max(longest, d);
      }
    const double v = tet_volume(p[0], p[1], p[2], p[3]);
    if (v < 0)
      return fail(TOFU_E_INVALID_ARGUMENT,
                  "tet %zu (nodes %" PRIu32 " %" PRIu32 " %" PRIu32 " %" PRIu32
                  ") is inverted (volume %g m^3): tets must be positively oriented",
                  t, q[0], q[1], q[2], q[3], v);
    if (!(v > 1e-12 * longest * longest * longest))
      return fail(TOFU_E_INVALID_ARGUMENT,
                  "tet %zu (nodes %" PRIu32 " %" PRIu32 " %" PRIu32 " %" PRIu32 ") has zero volume", t, q[0], q[1],
                  q[2], q[3]);
    volumes[t] = v;
    total_volume += v;
  }

  // One spring per distinct tet edge.
  static const int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  pairs.reserve(6 * tet_count);
  for (size_t t = 0; t < tet_count; ++t)
    for (const auto& e : kEdge) {
      const uint32_t a = mesh.tets[4 * t + e[0]], b = mesh.tets[4 * t + e[1]];
      pairs.emplace_back(std::min(a, b), std::max(a, b));
    }
  const UpperAdjacency edges(pairs, node_count);
  std::vector<std::pair<uint32_t, uint32_t>>().swap(pairs);
  const size_t spring_count = edges.other.size();
  mesh.springs.resize(2 * spring_count);
  for (size_t a = 0; a < node_count; ++a)
    for (uint32_t s = edges.offset[a]; s < edges.offset[a + 1]; ++s) {
      mesh.springs[2 * s] = static_cast<uint32_t>(a);
      mesh.springs[2 * s + 1] = edges.other[s];
    }
  mesh.tet_springs.resize(6 * tet_count);
  for (size_t t = 0; t < tet_count; ++t)
    for (int e = 0; e < 6; ++e) {
      const uint32_t a = mesh.tets[4 * t + kEdge[e][0]], b = mesh.tets[4 * t + kEdge[e][1]];
      mesh.tet_springs[6 * t + e] = edges.find(std::min(a, b), std::max(a, b));
    }
  if (tofu_status s = compute_rest_lengths(mesh)) return s;

  mesh.surface_flags = meshing::boundary_node_flags(mesh.tets.data(), tet_count, node_count);
  build_node_springs(mesh, node_count);
  if (tofu_status s = check_every_node_has_a_spring(mesh, node_count, "no tetrahedron uses it")) return s;

  // Mass by volume: a quarter of each tet to each of its nodes.
  mesh.mass_fraction.assign(node_count, 0.0);
  for (size_t t = 0; t < tet_count; ++t)
    for (int c = 0; c < 4; ++c) mesh.mass_fraction[mesh.tets[4 * t + c]] += 0.25 * volumes[t] / total_volume;
  mesh.volume = total_volume;
  return TOFU_OK;
}

tofu_status finish_spring_mesh(tofu_mesh& mesh) {
  const size_t node_count = mesh.rest_positions.size() / 3, spring_count = mesh.springs.size() / 2;
  if (node_count == 0 || spring_count == 0) return fail(TOFU_E_INVALID_ARGUMENT, "the network has no springs");
  if (node_count > UINT32_MAX || spring_count > UINT32_MAX)
    return fail(TOFU_E_INVALID_ARGUMENT, "the network is too large (%zu nodes, %zu springs)", node_count,
                spring_count);
  std::vector<std::pair<uint32_t, uint32_t>> pairs(spring_count);
  for (size_t s = 0; s < spring_count; ++s) {
    uint32_t& a = mesh.springs[2 * s];
    uint32_t& b = mesh.springs[2 * s + 1];
    if (a >= node_count || b >= node_count)
      return fail(TOFU_E_INVALID_ARGUMENT, "spring %zu uses node %" PRIu32 ", but node_count is %zu", s,
                  std::max(a, b), node_count);
    if (a == b) return fail(TOFU_E_INVALID_ARGUMENT, "spring %zu joins node %" PRIu32 " to itself", s, a);
    if (a > b) std::swap(a, b);  // stored first < second, order of springs kept
    pairs[s] = {a, b};
  }
  // A duplicate shows up as a pair that the deduplicated adjacency lost.
  const UpperAdjacency unique(pairs, node_count);
  if (unique.other.size() != spring_count) {
    std::vector<size_t> order(spring_count);
    for (size_t s = 0; s < spring_count; ++s) order[s] = s;
    std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return pairs[x] < pairs[y] || (pairs[x] == pairs[y] && x < y); });
    for (size_t i = 1; i < spring_count; ++i)
      if (pairs[order[i]] == pairs[order[i - 1]])
        return fail(TOFU_E_INVALID_ARGUMENT, "springs %zu and %zu both join nodes %" PRIu32 " and %" PRIu32,
                    order[i - 1], order[i], pairs[order[i]].first, pairs[order[i]].second);
  }
  if (tofu_status s = compute_rest_lengths(mesh)) return s;
  build_node_springs(mesh, node_count);
  if (tofu_status s = check_every_node_has_a_spring(mesh, node_count, "every node must be joined to the network")) return s;

  // Mass by length: each spring's share, half to each end.
  double total_length = 0;
  for (double l : mesh.rest_lengths) total_length += l;
  mesh.mass_fraction.assign(node_count, 0.0);
  for (size_t s = 0; s < spring_count; ++s)
    for (int end = 0; end < 2; ++end)
      mesh.mass_fraction[mesh.springs[2 * s + end]] += 0.5 * mesh.rest_lengths[s] / total_length;
  // Without tets there is no inside: every node is on the surface.
  mesh.surface_flags.assign(node_count, 1);
  mesh.tets.clear();
  mesh.tet_springs.clear();
  mesh.volume = 0;
  return TOFU_OK;
}

}  // namespace tofu
