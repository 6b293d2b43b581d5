// The close-packed (FCC) lattice carved by a shape, its tetrahedra, and the
// snap of near-surface nodes onto the shape.
//
// The FCC lattice is D3: integer points (i, j, k) with i + j + k even, scaled
// by s = spacing / sqrt 2 so nearest neighbours are `spacing` apart. Its
// tetrahedral-octahedral honeycomb gives the tets: every unit cube of the
// integer grid holds one regular tet on its four even corners, and every odd
// point p is the centre of an octahedron on p +- e_x, p +- e_y, p +- e_z,
// split into four tets around one of its diagonals. All tets have the ideal
// volume s^3 / 3 = spacing^3 / (6 sqrt 2).
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "mesh/mesh_build.h"

namespace tofu {
namespace meshing {
namespace {

double tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

// Dense index of the lattice's bounding box: node id of each integer point, or -1.
class LatticeIndex {
 public:
  LatticeIndex(const int lo[3], const int hi[3]) {
    for (int a = 0; a < 3; ++a) {
      lo_[a] = lo[a];
      dims_[a] = hi[a] - lo[a] + 1;
    }
    ids_.assign(size_t(dims_[0]) * dims_[1] * dims_[2], -1);
  }
  int32_t get(int i, int j, int k) const {
    i -= lo_[0];
    j -= lo_[1];
    k -= lo_[2];
    if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2]) return -1;
    return ids_[(size_t(k) * dims_[1] + j) * dims_[0] + i];
  }
  void set(int i, int j, int k, int32_t id) {
    ids_[(size_t(k - lo_[2]) * dims_[1] + (j - lo_[1])) * dims_[0] + (i - lo_[0])] = id;
  }

 private:
  int lo_[3];
  int dims_[3];
  std::vector<int32_t> ids_;
};

}  // namespace

double ideal_tet_volume(double spacing) { return spacing * spacing * spacing / (6.0 * std::sqrt(2.0)); }

tofu_status build_lattice(const Shape& shape, const LatticeParams& params, LatticeMesh& out) {
  const double spacing = params.spacing, snap = params.snap_distance;
  const double s = spacing / std::sqrt(2.0);
  const Aabb box = shape.bounds();
  const Vec3 extent = box.hi - box.lo;
  // The lattice is centred on the shape so symmetric shapes get symmetric networks.
  const Vec3 centre = 0.5 * (box.lo + box.hi);

  // Every point within snap of the box, plus one layer for octahedron apexes.
  int lo[3], hi[3];
  double point_count = 1;
  for (int a = 0; a < 3; ++a) {
    const double from = std::floor((box.lo[a] - snap - centre[a]) / s) - 1;
    const double to = std::ceil((box.hi[a] + snap - centre[a]) / s) + 1;
    point_count *= to - from + 1;
    if (point_count > 2.0 * kMaxLatticeNodes) break;
    lo[a] = static_cast<int>(from);
    hi[a] = static_cast<int>(to);
  }
  // Half the integer points are lattice points.
  if (point_count / 2 > kMaxLatticeNodes)
    return fail(TOFU_E_INVALID_ARGUMENT,
                "the mesh would need about %.3g lattice nodes (shape %g x %g x %g m at spacing %g m), "
                "more than the limit of %.3g: use a larger spacing or a smaller shape",
                point_count / 2, extent.x(), extent.y(), extent.z(), spacing, kMaxLatticeNodes);

  auto position = [&](int i, int j, int k) { return Vec3(centre + s * Vec3(i, j, k)); };

  // 1. Carve: keep points inside the shape or outside but within snap of it.
  LatticeIndex index(lo, hi);
  std::vector<Vec3> positions;
  std::vector<std::array<int, 3>> ijk;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0] + ((lo[0] + j + k) & 1); i <= hi[0]; i += 2) {
        const Vec3 p = position(i, j, k);
        if (shape.signed_distance(p) < snap) {
          index.set(i, j, k, static_cast<int32_t>(positions.size()));
          positions.push_back(p);
          ijk.push_back({i, j, k});
        }
      }

  // 2. Snap nodes near the surface onto it (the lattice positions are kept
  // to orient the tets).
  std::vector<Vec3> snapped = positions;
  std::vector<uint8_t> on_shape(positions.size(), 0);
  for (size_t n = 0; n < positions.size(); ++n) on_shape[n] = shape.snap(snapped[n], snap) ? 1 : 0;

  // 3. Tets whose four nodes are kept, whose centroid is inside, and that
  // the snap left neither inverted nor flatter than the quality threshold.
  // Returns the tet's snapped volume, 0 when it is not kept.
  const double min_volume = std::max(params.min_tet_quality, 1e-9) * ideal_tet_volume(spacing);
  std::vector<Tet> kept;
  auto try_tet = [&](const int (*corner)[3], bool commit) -> double {
    int32_t ids[4];
    for (int c = 0; c < 4; ++c) {
      ids[c] = index.get(corner[c][0], corner[c][1], corner[c][2]);
      if (ids[c] < 0) return 0.0;
    }
    Tet t = {uint32_t(ids[0]), uint32_t(ids[1]), uint32_t(ids[2]), uint32_t(ids[3])};
    if (tet_volume(positions[t[0]], positions[t[1]], positions[t[2]], positions[t[3]]) < 0) std::swap(t[2], t[3]);
    const double volume = tet_volume(snapped[t[0]], snapped[t[1]], snapped[t[2]], snapped[t[3]]);
    if (!(volume > min_volume)) return 0.0;
    // The centroid test uses the snapped nodes: before the snap, tets
    // between the last inner layer and a kept outer one can have their
    // centroid just outside and their loss would leave pits in the surface.
    // After it, only tets bridging a concavity of the shape fail it.
    const Vec3 centroid = 0.25 * (snapped[t[0]] + snapped[t[1]] + snapped[t[2]] + snapped[t[3]]);
    if (!shape.inside(centroid)) return 0.0;
    if (commit) kept.push_back(t);
    return volume;
  };
  for (int k = lo[2]; k < hi[2]; ++k)
    for (int j = lo[1]; j < hi[1]; ++j)
      for (int i = lo[0]; i < hi[0]; ++i) {
        // The regular tet on the unit cube's four even corners.
        static const int kEvenCube[4][3] = {{0, 0, 0}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
        static const int kOddCube[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
        const int(*offsets)[3] = ((i + j + k) & 1) == 0 ? kEvenCube : kOddCube;
        int corner[4][3];
        for (int c = 0; c < 4; ++c)
          for (int a = 0; a < 3; ++a) corner[c][a] = (a == 0 ? i : a == 1 ? j : k) + offsets[c][a];
        try_tet(corner, true);
      }
  // The four tets of the octahedron around odd point p split along `axis`.
  auto octahedron_tet = [](const int p[3], int axis, int m, int corner[4][3]) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int ring[4][2] = {{u, 1}, {v, 1}, {u, -1}, {v, -1}};
    for (int c = 0; c < 4; ++c)
      for (int a = 0; a < 3; ++a) corner[c][a] = p[a];
    corner[0][axis] -= 1;
    corner[1][axis] += 1;
    corner[2][ring[m][0]] += ring[m][1];
    corner[3][ring[(m + 1) % 4][0]] += ring[(m + 1) % 4][1];
  };
  const double ideal = ideal_tet_volume(spacing);
  for (int k = lo[2] + 1; k < hi[2]; ++k)
    for (int j = lo[1] + 1; j < hi[1]; ++j)
      for (int i = lo[0] + 1 + ((lo[0] + 1 + j + k + 1) & 1); i < hi[0]; i += 2) {
        // Inside the shape the x diagonal is used. Where the surface cuts
        // the octahedron or the snap deforms it, the diagonal that keeps the
        // most volume: any diagonal gives a conforming split, since the
        // octahedron's faces do not change.
        const int p[3] = {i, j, k};
        int best_axis = 0;
        double best_volume = 0;
        for (int axis = 0; axis < 3; ++axis) {
          double volume = 0;
          for (int m = 0; m < 4; ++m) {
            int corner[4][3];
            octahedron_tet(p, axis, m, corner);
            volume += try_tet(corner, false);
          }
          if (volume > best_volume + 1e-9 * ideal) {
            best_volume = volume;
            best_axis = axis;
          }
          if (axis == 0 && volume > 4 * ideal * (1 - 1e-9)) break;  // the regular octahedron
        }
        if (best_volume <= 0) continue;
        for (int m = 0; m < 4; ++m) {
          int corner[4][3];
          octahedron_tet(p, best_axis, m, corner);
          try_tet(corner, true);
        }
      }
  positions.swap(snapped);
  if (kept.empty())
    return fail(TOFU_E_INVALID_ARGUMENT,
                "the shape (%g x %g x %g m) is too small for the spacing %g m: not one tetrahedron fits",
                extent.x(), extent.y(), extent.z(), spacing);

  // Renumber in lattice order, which keeps neighbours close in memory.
  std::vector<int32_t> new_id(positions.size(), -1);
  for (const Tet& t : kept)
    for (uint32_t node : t) new_id[node] = 0;
  out = LatticeMesh();
  for (size_t n = 0; n < positions.size(); ++n) {
    if (new_id[n] < 0) continue;
    new_id[n] = static_cast<int32_t>(out.positions.size());
    out.positions.push_back(positions[n]);
    out.on_shape.push_back(on_shape[n]);
    out.ijk.push_back(ijk[n]);
  }
  for (Tet& t : kept)
    for (uint32_t& node : t) node = static_cast<uint32_t>(new_id[node]);
  out.tets = std::move(kept);
  return TOFU_OK;
}

}  // namespace meshing
}  // namespace tofu
