// Validation of a triangle surface before it is used as a solid: it must be
// closed, consistently and outward oriented, and free of self-intersections.
#include <algorithm>
#include <cinttypes>
#include <cmath>

#include "core/error.h"
#include "mesh/mesh_build.h"
#include "mesh/triangle_grid.h"

namespace tofu {
namespace meshing {
namespace {

// Does the segment (p, q) pass through triangle (a, b, c), its endpoints
// strictly on either side of the plane? An endpoint on the plane does not
// count (that is touching, not crossing).
bool segment_crosses_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c,
                              double length_scale) {
  const Vec3 n = (b - a).cross(c - a);
  const double tol = 1e-12 * n.norm() * length_scale;
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if (!((dp > tol && dq < -tol) || (dp < -tol && dq > tol))) return false;
  // The crossing point may lie on the triangle's boundary: a segment
  // through a face diagonal of a cube still pierces the cube's surface.
  const Vec3 x = p + (q - p) * (dp / (dp - dq));
  const double edge_tol = -1e-12 * n.squaredNorm();
  return n.dot((b - a).cross(x - a)) >= edge_tol && n.dot((c - b).cross(x - b)) >= edge_tol &&
         n.dot((a - c).cross(x - c)) >= edge_tol;
}

bool triangles_intersect(const Vec3* t, const Vec3* u, double length_scale) {
  for (int e = 0; e < 3; ++e) {
    if (segment_crosses_triangle(t[e], t[(e + 1) % 3], u[0], u[1], u[2], length_scale)) return true;
    if (segment_crosses_triangle(u[e], u[(e + 1) % 3], t[0], t[1], t[2], length_scale)) return true;
  }
  return false;
}

struct HalfEdge {
  uint32_t lo, hi;    // undirected key
  uint32_t triangle;
  bool forward;       // the triangle runs lo -> hi
};

}  // namespace

tofu_status validate_triangle_surface(const TriangleSoup& soup, tofu_status status,
                                      const std::string& what) {
  const char* name = what.c_str();
  const size_t vertex_count = soup.vertex_count(), triangle_count = soup.triangle_count();
  if (triangle_count < 4)
    return fail(status, "%s: a closed surface needs at least 4 triangles, got %zu", name, triangle_count);
  if (vertex_count > UINT32_MAX || triangle_count > UINT32_MAX / 3)
    return fail(status, "%s: too many vertices or triangles (%zu, %zu)", name, vertex_count, triangle_count);

  std::vector<Vec3> verts(vertex_count);
  for (size_t i = 0; i < vertex_count; ++i) {
    const double* v = &soup.vertices[3 * i];
    if (!finite3(v))
      return fail(status, "%s: vertex %zu has a non-finite coordinate (%g, %g, %g)", name, i, v[0], v[1], v[2]);
    verts[i] = Vec3(v[0], v[1], v[2]);
  }
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& v : verts) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double scale = (hi - lo).norm();

  std::vector<std::array<uint32_t, 3>> tris(triangle_count);
  for (size_t t = 0; t < triangle_count; ++t) {
    const uint32_t* idx = &soup.triangles[3 * t];
    for (int c = 0; c < 3; ++c)
      if (idx[c] >= vertex_count)
        return fail(status, "%s: triangle %zu uses vertex %" PRIu32 ", but there are only %zu vertices",
                    name, t, idx[c], vertex_count);
    if (idx[0] == idx[1] || idx[1] == idx[2] || idx[0] == idx[2])
      return fail(status, "%s: triangle %zu repeats a vertex (%" PRIu32 ", %" PRIu32 ", %" PRIu32 ")", name,
                  t, idx[0], idx[1], idx[2]);
    const double twice_area = (verts[idx[1]] - verts[idx[0]]).cross(verts[idx[2]] - verts[idx[0]]).norm();
    if (!(twice_area > 1e-14 * scale * scale))
      return fail(status, "%s: triangle %zu (vertices %" PRIu32 ", %" PRIu32 ", %" PRIu32 ") has zero area",
                  name, t, idx[0], idx[1], idx[2]);
    tris[t] = {idx[0], idx[1], idx[2]};
  }

  // Closed and consistently oriented: each undirected edge exactly twice, once each way.
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * triangle_count);
  for (size_t t = 0; t < triangle_count; ++t)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = tris[t][e], b = tris[t][(e + 1) % 3];
      half_edges.push_back({std::min(a, b), std::max(a, b), static_cast<uint32_t>(t), a < b});
    }
  std::sort(half_edges.begin(), half_edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.triangle < y.triangle;
  });
  for (size_t i = 0; i < half_edges.size();) {
    size_t j = i;
    while (j < half_edges.size() && half_edges[j].lo == half_edges[i].lo && half_edges[j].hi == half_edges[i].hi)
      ++j;
    const HalfEdge& e = half_edges[i];
    const size_t uses = j - i;
    if (uses == 1)
      return fail(status,
                  "%s: edge (%" PRIu32 ",%" PRIu32 ") is used by 1 triangle (triangle %" PRIu32
                  "): the surface is not closed",
                  name, e.lo, e.hi, e.triangle);
    if (uses > 2)
      return fail(status, "%s: edge (%" PRIu32 ",%" PRIu32 ") is used by %zu triangles: the surface is not manifold",
                  name, e.lo, e.hi, uses);
    if (half_edges[i].forward == half_edges[i + 1].forward)
      return fail(status,
                  "%s: triangles %" PRIu32 " and %" PRIu32 " run along edge (%" PRIu32 ",%" PRIu32
                  ") in the same direction: the surface is not consistently oriented",
                  name, e.triangle, half_edges[i + 1].triangle, e.lo, e.hi);
    i = j;
  }

  // Self-intersection between triangles sharing no vertex. Candidate pairs
  // come from a grid; a pair is tested only in the cell holding the low
  // corner of the overlap of their boxes, so each pair once.
  double mean_edge = 0;
  for (const auto& t : tris) mean_edge += (verts[t[1]] - verts[t[0]]).norm();
  mean_edge /= double(triangle_count);
  const TriangleGrid grid(verts, tris, 2.0 * mean_edge, 4.0 * double(triangle_count) + 64.0);
  std::vector<Vec3> box_lo(triangle_count), box_hi(triangle_count);
  for (size_t t = 0; t < triangle_count; ++t) {
    box_lo[t] = verts[tris[t][0]].cwiseMin(verts[tris[t][1]]).cwiseMin(verts[tris[t][2]]);
    box_hi[t] = verts[tris[t][0]].cwiseMax(verts[tris[t][1]]).cwiseMax(verts[tris[t][2]]);
  }
  const int* dims = grid.dims();
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const size_t cell = grid.index(i, j, k);
        for (const uint32_t* a = grid.begin(cell); a != grid.end(cell); ++a)
          for (const uint32_t* b = a + 1; b != grid.end(cell); ++b) {
            const auto &ta = tris[*a], &tb = tris[*b];
            bool shares_vertex = false;
            for (int x = 0; x < 3; ++x)
              for (int y = 0; y < 3; ++y) shares_vertex |= ta[x] == tb[y];
            if (shares_vertex) continue;
            const Vec3 overlap_lo = box_lo[*a].cwiseMax(box_lo[*b]);
            const Vec3 overlap_hi = box_hi[*a].cwiseMin(box_hi[*b]);
            if ((overlap_lo.array() > overlap_hi.array()).any()) continue;
            if (grid.cell_of(overlap_lo) != std::array<int, 3>{{i, j, k}}) continue;
            const Vec3 pa[3] = {verts[ta[0]], verts[ta[1]], verts[ta[2]]};
            const Vec3 pb[3] = {verts[tb[0]], verts[tb[1]], verts[tb[2]]};
            if (triangles_intersect(pa, pb, scale))
              return fail(status, "%s: triangles %" PRIu32 " and %" PRIu32 " intersect: the surface intersects itself",
                          name, std::min(*a, *b), std::max(*a, *b));
          }
      }

  // Outward orientation: the divergence-theorem volume must be positive.
  double volume = 0;
  for (const auto& t : tris) volume += verts[t[0]].dot(verts[t[1]].cross(verts[t[2]])) / 6.0;
  if (!(volume > 0))
    return fail(status,
                "%s: the enclosed volume is %g m^3, not positive: the triangles must run counter-clockwise "
                "seen from outside (the surface is inside out)",
                name, volume);
  return TOFU_OK;
}

}  // namespace meshing
}  // namespace tofu
