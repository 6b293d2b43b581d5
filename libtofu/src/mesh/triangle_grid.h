// A uniform grid of triangle ids (each triangle in every cell its bounding
// box touches), the acceleration structure for distance, ray and pair queries
// on triangle surfaces. Header-only: used by shape.cpp and triangle_surface.cpp.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mesh/mesh_build.h"

namespace tofu {
namespace meshing {

class TriangleGrid {
 public:
  // `cell` is the wished cell size; it is enlarged when the grid would get
  // more than `max_cells` cells.
  TriangleGrid(const std::vector<Vec3>& verts, const std::vector<std::array<uint32_t, 3>>& tris,
               double cell, double max_cells = 2e6) {
    lo_ = Vec3::Constant(1e300);
    Vec3 hi = Vec3::Constant(-1e300);
    for (const Vec3& v : verts) {
      lo_ = lo_.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Vec3 extent = (hi - lo_).cwiseMax(1e-12);
    cell = std::max(cell, 1e-12);
    for (;;) {
      for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, static_cast<int>(std::ceil(extent[a] / cell)));
      if (double(dims_[0]) * dims_[1] * dims_[2] <= max_cells) break;
      cell *= 1.5;
    }
    cell_ = cell;
    const size_t cell_count = size_t(dims_[0]) * dims_[1] * dims_[2];
    // Two passes (count, fill) into a CSR layout.
    std::vector<uint32_t> counts(cell_count + 1, 0);
    auto for_cells = [&](size_t t, auto&& visit) {
      Vec3 tlo = verts[tris[t][0]], thi = tlo;
      for (int c = 1; c < 3; ++c) {
        tlo = tlo.cwiseMin(verts[tris[t][c]]);
        thi = thi.cwiseMax(verts[tris[t][c]]);
      }
      const std::array<int, 3> a = cell_of(tlo), b = cell_of(thi);
      for (int k = a[2]; k <= b[2]; ++k)
        for (int j = a[1]; j <= b[1]; ++j)
          for (int i = a[0]; i <= b[0]; ++i) visit(index(i, j, k));
    };
    for (size_t t = 0; t < tris.size(); ++t) for_cells(t, [&](size_t c) { ++counts[c + 1]; });
    for (size_t c = 0; c < cell_count; ++c) counts[c + 1] += counts[c];
    offsets_ = counts;
    ids_.resize(offsets_.back());
    for (size_t t = 0; t < tris.size(); ++t)
      for_cells(t, [&](size_t c) { ids_[counts[c]++] = static_cast<uint32_t>(t); });
  }

  std::array<int, 3> cell_of(const Vec3& p) const {
    std::array<int, 3> c;
    for (int a = 0; a < 3; ++a) {
      const double f = std::floor((p[a] - lo_[a]) / cell_);
      c[a] = static_cast<int>(std::clamp(f, 0.0, double(dims_[a] - 1)));
    }
    return c;
  }
  size_t index(int i, int j, int k) const { return (size_t(k) * dims_[1] + j) * dims_[0] + i; }
  const int* dims() const { return dims_.data(); }
  const Vec3& lo() const { return lo_; }
  double cell() const { return cell_; }

  // Triangle ids of one cell.
  const uint32_t* begin(size_t c) const { return ids_.data() + offsets_[c]; }
  const uint32_t* end(size_t c) const { return ids_.data() + offsets_[c + 1]; }

  // Calls visit(triangle id) for every triangle in the cells the box
  // [lo, hi] touches (a triangle may be visited more than once).
  template <class Visit>
  void visit_box(const Vec3& lo, const Vec3& hi, Visit&& visit) const {
    for (int a = 0; a < 3; ++a)
      if (hi[a] < lo_[a] || lo[a] > lo_[a] + cell_ * dims_[a]) return;
    const std::array<int, 3> a = cell_of(lo), b = cell_of(hi);
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i) {
          const size_t c = index(i, j, k);
          for (const uint32_t* t = begin(c); t != end(c); ++t) visit(*t);
        }
  }

 private:
  Vec3 lo_;
  double cell_ = 1;
  std::array<int, 3> dims_{{1, 1, 1}};
  std::vector<uint32_t> offsets_;
  std::vector<uint32_t> ids_;
};

// Closest point to p on the triangle (a, b, c) (Ericson, Real-Time Collision
// Detection, 5.1.5).
inline Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace meshing
}  // namespace tofu
