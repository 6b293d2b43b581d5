// The visible surface (paper section 2.5, figure 6; docs/architecture.md, the render layer).
//
// Each tet is split into four corner cells, one per node: the cell of node a
// is bounded by a's three edge points, the centres of a's three faces and
// the tet's centre. The pieces of a tet are the groups of its nodes still
// joined by uncut edges; a piece is the union of its nodes' cells, so
//   - an uncut edge's edge point is its midpoint (shared by both ends);
//   - a cut edge leaves on each side a stub of length l0/2 (at most half the
//     current length): the edge point seen from a is a + l0/2 along a->b;
//   - a face centre and the tet centre are computed per piece, as the mean
//     of the edge points that piece sees.
// Drawn are:
//   - outer faces: each tet face on the mesh boundary, whole when its three
//     edges are uncut (with the node vertices, so the intact object is a
//     closed, shared-vertex surface), else as the corner quads of its nodes;
//   - fracture faces: for every cut edge (a, b) of a tet, the wall between
//     the cells of a and b, once from each side (a's wall faces b).
// The ten patterns of figure 6 are the cases of this rule: which edges are
// cut decides the pieces and the walls. Triangles wind counter-clockwise
// seen from outside the material.
//
// Vertex layout: [0, n) the nodes, [n, n+S) the midpoint of every spring,
// [n+S, n+3S) the two stubs of every spring (first end, second end), then
// the face centres and tet centres made by this call.
#include "sim/visible_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <unordered_map>
#include <vector>

#include "core/abi.h"
#include "core/error.h"
#include "sim/world.h"

namespace tofu {
namespace {

// Local edge order of tet_springs: (0,1) (0,2) (0,3) (1,2) (1,3) (2,3).
constexpr int kEdgeOf[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};
// Faces wound outward for a positively oriented tet; face f is opposite node f.
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
// The face (opposite node) holding the local nodes a, b, c.
inline int face_of(int a, int b, int c) { return 6 - a - b - c; }

// For the ordered pair (a, b): the other two nodes (k, l) such that
// (a, b, k, l) is an even permutation of (0, 1, 2, 3). The wall quad
// (e_ab, c_abk, centre, c_abl) then faces from a towards b.
struct Others {
  int k, l;
};
Others others_of(int a, int b) {
  int rest[2], m = 0;
  for (int i = 0; i < 4; ++i)
    if (i != a && i != b) rest[m++] = i;
  const int p[4] = {a, b, rest[0], rest[1]};
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) inversions += p[i] > p[j];
  if (inversions % 2) std::swap(rest[0], rest[1]);
  return {rest[0], rest[1]};
}

struct FaceKey {
  uint32_t a, b, c;
  bool operator==(const FaceKey& o) const { return a == o.a && b == o.b && c == o.c; }
};
struct FaceHash {
  size_t operator()(const FaceKey& k) const {
    uint64_t h = k.a * 0x9E3779B97F4A7C15ull;
    h ^= (k.b + 0x7F4A7C15ull) * 0xC2B2AE3D27D4EB4Full;
    h ^= (k.c + 0x165667B1ull) * 0x94D049BB133111EBull;
    return size_t(h ^ (h >> 29));
  }
};
FaceKey sorted_face(uint32_t a, uint32_t b, uint32_t c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}

// Made once per world: which tet faces lie on the mesh boundary, and room
// for the worst case (every edge of every tet cut) in every buffer.
void prepare(const tofu_mesh& mesh, VisibleSurface& vs) {
  const size_t tets = mesh.tet_count();
  std::unordered_map<FaceKey, uint32_t, FaceHash> uses;
  uses.reserve(4 * tets);
  for (size_t t = 0; t < tets; ++t) {
    const uint32_t* v = &mesh.tets[4 * t];
    for (int f = 0; f < 4; ++f) ++uses[sorted_face(v[kFace[f][0]], v[kFace[f][1]], v[kFace[f][2]])];
  }
  vs.boundary_faces.assign(tets, 0);
  for (size_t t = 0; t < tets; ++t) {
    const uint32_t* v = &mesh.tets[4 * t];
    for (int f = 0; f < 4; ++f)
      if (uses[sorted_face(v[kFace[f][0]], v[kFace[f][1]], v[kFace[f][2]])] == 1)
        vs.boundary_faces[t] |= uint8_t(1u << f);
  }
  // Per tet at most: 4 faces x 3 corners x 2 triangles outer, 6 cut edges x
  // 2 sides x 2 triangles fracture; 4 faces x 3 pieces face centres + 4 centres.
  const size_t n = mesh.node_count(), s = mesh.spring_count();
  vs.vertices.reserve(3 * (n + 3 * s + 16 * tets));
  vs.triangles.reserve(3 * 48 * tets);
  vs.flags.reserve(48 * tets);
  vs.triangle_tets.reserve(48 * tets);
}

class Builder {
 public:
  Builder(const tofu_world& w, VisibleSurface& vs) : w_(w), mesh_(*w.mesh), vs_(vs) {}

  void run() {
    const size_t n = mesh_.node_count(), s = mesh_.spring_count();
    n_ = uint32_t(n);
    s_ = uint32_t(s);
    vs_.vertices.resize(3 * (n + 3 * s));
    vs_.triangles.clear();
    vs_.flags.clear();
    vs_.triangle_tets.clear();
    vs_.outer_count = vs_.fracture_count = 0;
    double* out = vs_.vertices.data();
    const double* x = w_.positions.data();
    std::memcpy(out, x, 3 * n * sizeof(double));
    for (size_t e = 0; e < s; ++e) {
      const double* a = x + 3 * size_t(mesh_.springs[2 * e]);
      const double* b = x + 3 * size_t(mesh_.springs[2 * e + 1]);
      double* mid = out + 3 * (n + e);
      for (int k = 0; k < 3; ++k) mid[k] = 0.5 * (a[k] + b[k]);
      if (w_.spring_alive[e]) continue;  // an uncut spring has no stubs to draw
      const double d = std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                                 (b[2] - a[2]) * (b[2] - a[2]));
      const double frac = d > 0 ? std::min(0.5, 0.5 * mesh_.rest_lengths[e] / d) : 0.0;
      double* sa = out + 3 * (n + s + 2 * e);
      double* sb = sa + 3;
      for (int k = 0; k < 3; ++k) {
        sa[k] = a[k] + frac * (b[k] - a[k]);
        sb[k] = b[k] + frac * (a[k] - b[k]);
      }
    }
    const size_t tets = mesh_.tet_count();
    for (size_t t = 0; t < tets; ++t) tet(uint32_t(t));
  }

 private:
  void tet(uint32_t t) {
    const uint32_t* v = &mesh_.tets[4 * size_t(t)];
    const uint32_t* sp = &mesh_.tet_springs[6 * size_t(t)];
    const uint8_t boundary = vs_.boundary_faces[t];
    bool alive[6];
    bool all_alive = true;
    for (int e = 0; e < 6; ++e) all_alive &= (alive[e] = w_.spring_alive[sp[e]] != 0);
    if (all_alive) {
      // Pattern 1: the intact tet, only its boundary faces, whole.
      for (int f = 0; f < 4; ++f)
        if (boundary & (1u << f)) emit(v[kFace[f][0]], v[kFace[f][1]], v[kFace[f][2]], TOFU_SURFACE_OUTER, t);
      return;
    }
    // The pieces: union of the nodes over uncut edges.
    int piece[4] = {0, 1, 2, 3};
    for (int pass = 0; pass < 3; ++pass)
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          if (alive[kEdgeOf[a][b]]) piece[a] = piece[b] = std::min(piece[a], piece[b]);
    v_ = v;
    sp_ = sp;
    alive_ = alive;
    piece_ = piece;
    for (auto& row : face_centre_) row.fill(UINT32_MAX);
    centre_.fill(UINT32_MAX);

    for (int f = 0; f < 4; ++f) {
      if (!(boundary & (1u << f))) continue;
      const int a = kFace[f][0], b = kFace[f][1], c = kFace[f][2];
      if (alive[kEdgeOf[a][b]] && alive[kEdgeOf[b][c]] && alive[kEdgeOf[a][c]]) {
        emit(v[a], v[b], v[c], TOFU_SURFACE_OUTER, t);
        continue;
      }
      // Corner quads, each wound like the face: (x_a, e_ab, c_f, e_ac).
      const int order[3][3] = {{a, b, c}, {b, c, a}, {c, a, b}};
      for (const auto& o : order) {
        const uint32_t cf = face_centre(f, piece[o[0]]);
        quad(v[o[0]], edge_point(o[0], o[1]), cf, edge_point(o[0], o[2]), TOFU_SURFACE_OUTER, t);
      }
    }
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        if (a == b || alive[kEdgeOf[a][b]]) continue;
        const Others o = others_of(a, b);
        const int p = piece[a];
        quad(edge_point(a, b), face_centre(face_of(a, b, o.k), p), centre(p),
             face_centre(face_of(a, b, o.l), p), TOFU_SURFACE_FRACTURE, t);
      }
  }

  // The edge point of the local edge (a, b) as node a's piece sees it.
  uint32_t edge_point(int a, int b) const {
    const uint32_t spring = sp_[kEdgeOf[a][b]];
    if (alive_[kEdgeOf[a][b]]) return n_ + spring;
    const bool first = mesh_.springs[2 * size_t(spring)] == v_[a];
    return n_ + s_ + 2 * spring + (first ? 0 : 1);
  }

  // Mean of the distinct edge points piece p sees on face f (or, f < 0, in
  // the whole tet).
  uint32_t average_point(int f, int p) {
    double sum[3] = {0, 0, 0};
    int count = 0;
    const double* verts = vs_.vertices.data();
    for (int a = 0; a < 4; ++a) {
      if (piece_[a] != p || a == f) continue;
      for (int b = 0; b < 4; ++b) {
        if (b == a || b == f) continue;
        // A midpoint is seen from both of its ends: count it once.
        if (alive_[kEdgeOf[a][b]] && piece_[b] == p && b < a) continue;
        const double* q = verts + 3 * size_t(edge_point(a, b));
        for (int k = 0; k < 3; ++k) sum[k] += q[k];
        ++count;
      }
    }
    const uint32_t index = uint32_t(vs_.vertices.size() / 3);
    for (int k = 0; k < 3; ++k) vs_.vertices.push_back(sum[k] / count);
    return index;
  }
  uint32_t face_centre(int f, int p) {
    uint32_t& slot = face_centre_[f][p];
    if (slot == UINT32_MAX) slot = average_point(f, p);
    return slot;
  }
  uint32_t centre(int p) {
    uint32_t& slot = centre_[p];
    if (slot == UINT32_MAX) slot = average_point(-1, p);
    return slot;
  }

  void emit(uint32_t a, uint32_t b, uint32_t c, uint8_t flag, uint32_t t) {
    vs_.triangles.push_back(a);
    vs_.triangles.push_back(b);
    vs_.triangles.push_back(c);
    vs_.flags.push_back(flag);
    vs_.triangle_tets.push_back(t);
    (flag == TOFU_SURFACE_FRACTURE ? vs_.fracture_count : vs_.outer_count) += 1;
  }
  void quad(uint32_t a, uint32_t b, uint32_t c, uint32_t d, uint8_t flag, uint32_t t) {
    emit(a, b, c, flag, t);
    emit(a, c, d, flag, t);
  }

  const tofu_world& w_;
  const tofu_mesh& mesh_;
  VisibleSurface& vs_;
  uint32_t n_ = 0, s_ = 0;
  const uint32_t* v_ = nullptr;
  const uint32_t* sp_ = nullptr;
  const bool* alive_ = nullptr;
  const int* piece_ = nullptr;
  std::array<std::array<uint32_t, 4>, 4> face_centre_{};
  std::array<uint32_t, 4> centre_{};
};

}  // namespace
}  // namespace tofu

extern "C" tofu_status tofu_world_surface(tofu_world* w, tofu_surface* out) {
  using tofu::fail;
  if (!w) return fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  if (!(w->def.features & TOFU_FEATURE_RENDER_GEOMETRY))
    return fail(TOFU_E_STATE, "the world was created without TOFU_FEATURE_RENDER_GEOMETRY: "
                "add it to tofu_world_def.features to get the visible surface");
  TOFU_GUARD_BEGIN
  if (!w->visible_surface) {
    auto vs = std::make_shared<tofu::VisibleSurface>();
    tofu::prepare(*w->mesh, *vs);
    w->visible_surface = std::move(vs);
  }
  tofu::VisibleSurface& vs = *w->visible_surface;
  tofu::Builder(*w, vs).run();
  tofu_surface s{};
  s.struct_size = sizeof(tofu_surface);
  s.vertices = vs.vertices.data();
  s.vertex_count = vs.vertices.size() / 3;
  s.triangles = vs.triangles.data();
  s.triangle_flags = vs.flags.data();
  s.triangle_tets = vs.triangle_tets.data();
  s.triangle_count = vs.flags.size();
  s.outer_triangle_count = vs.outer_count;
  s.fracture_triangle_count = vs.fracture_count;
  return tofu::write_out_or_whole(s, "tofu_surface", out);
  TOFU_GUARD_END
}

namespace {

// Node counts of the fragments (connected groups of nodes over alive
// springs), largest first: the one count behind both entry points below.
std::vector<size_t> fragment_sizes(const tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t n = mesh.node_count();
  std::vector<uint32_t> parent(n);
  for (size_t i = 0; i < n; ++i) parent[i] = uint32_t(i);
  auto find = [&](uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (size_t e = 0; e < mesh.spring_count(); ++e) {
    if (!w.spring_alive[e]) continue;
    const uint32_t a = find(mesh.springs[2 * e]), b = find(mesh.springs[2 * e + 1]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<size_t> nodes_at_root(n, 0);
  for (size_t i = 0; i < n; ++i) ++nodes_at_root[find(uint32_t(i))];
  std::vector<size_t> sizes;
  for (size_t c : nodes_at_root)
    if (c > 0) sizes.push_back(c);
  std::sort(sizes.begin(), sizes.end(), std::greater<size_t>());
  return sizes;
}

}  // namespace

extern "C" tofu_status tofu_world_fragment_count(const tofu_world* w, size_t* out) {
  using tofu::fail;
  if (!w) return fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  TOFU_GUARD_BEGIN
  *out = fragment_sizes(*w).size();
  return TOFU_OK;
  TOFU_GUARD_END
}

extern "C" tofu_status tofu_world_fragment_sizes(const tofu_world* w, size_t* sizes, size_t capacity,
                                                 size_t* count) {
  using tofu::fail;
  if (!w) return fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  if (!count) return fail(TOFU_E_INVALID_ARGUMENT, "count is NULL");
  if (!sizes && capacity > 0) return fail(TOFU_E_INVALID_ARGUMENT, "sizes is NULL with capacity %zu", capacity);
  TOFU_GUARD_BEGIN
  const std::vector<size_t> all = fragment_sizes(*w);
  std::copy_n(all.begin(), std::min(capacity, all.size()), sizes);
  *count = all.size();
  return TOFU_OK;
  TOFU_GUARD_END
}
