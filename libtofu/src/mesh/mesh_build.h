// Internal pieces of the mesh builder (shape -> lattice -> snap -> relax ->
// finish). Nothing here crosses the C ABI.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace tofu {
namespace meshing {

using Vec3 = Eigen::Vector3d;
using Tet = std::array<uint32_t, 4>;

struct Aabb {
  Vec3 lo, hi;
};

// The most lattice points a build may allocate; above it the call is refused
// with a message instead of trying to allocate gigabytes.
constexpr double kMaxLatticeNodes = 50e6;

// A closed solid the lattice is carved by. Coordinates are world coordinates.
class Shape {
 public:
  virtual ~Shape() = default;
  virtual Aabb bounds() const = 0;
  // Negative inside. Exact within `band()` of the surface; farther away only
  // its sign is guaranteed and its magnitude is at least band().
  virtual double signed_distance(const Vec3& p) const = 0;
  virtual bool inside(const Vec3& p) const { return signed_distance(p) < 0.0; }
  virtual double band() const { return 1e300; }
  // Moves p onto the surface when it is within `snap` of it (primitives keep
  // their edges and corners sharp); returns whether p is now on the surface.
  virtual bool snap(Vec3& p, double snap) const = 0;
  // A point on the surface moved by the tangential part of `move`, ending
  // on the surface (on an edge or corner of a primitive it stays there).
  virtual Vec3 slide(const Vec3& p, const Vec3& move) const = 0;
};

std::unique_ptr<Shape> make_box(const Vec3& lo, const Vec3& hi);
std::unique_ptr<Shape> make_sphere(const Vec3& centre, double radius);
std::unique_ptr<Shape> make_cylinder(const Vec3& bottom_centre, double radius, double height);

// A triangle surface as plain arrays (vertices x,y,z...; triangles a,b,c...).
struct TriangleSoup {
  std::vector<double> vertices;
  std::vector<uint32_t> triangles;
  size_t vertex_count() const { return vertices.size() / 3; }
  size_t triangle_count() const { return triangles.size() / 3; }
};

// Checks that the soup bounds a solid: finite coordinates, indices in range,
// no degenerate triangle, closed (every edge used by exactly two triangles in
// opposite directions), no self-intersection between triangles that share no
// vertex, positive enclosed volume. Fails with `status` and a sentence that
// begins with `what` ("cube.obj: ..." or "def->triangles: ...").
tofu_status validate_triangle_surface(const TriangleSoup& soup, tofu_status status,
                                      const std::string& what);

// `band` bounds the distance queries (use a few spacings); the soup must
// already be valid.
std::unique_ptr<Shape> make_triangle_shape(const TriangleSoup& soup, double band);

// OBJ (v / f, polygons fan-triangulated, negative and v/vt/vn indices) or STL
// (ASCII or binary), chosen by content for STL and by extension otherwise.
tofu_status read_triangle_file(const char* path, TriangleSoup& out);

// The network before relaxation: carved FCC lattice, snapped, cleaned.
struct LatticeMesh {
  std::vector<Vec3> positions;
  std::vector<Tet> tets;               // positively oriented
  std::vector<uint8_t> on_shape;       // 1 = node was snapped onto the shape's surface
  std::vector<std::array<int, 3>> ijk; // lattice index of each node (edge ideal lengths)
};

struct LatticeParams {
  double spacing = 0;
  double snap_distance = 0;  // already resolved (0 -> spacing/2 done by the caller)
  double min_tet_quality = 0;
};

tofu_status build_lattice(const Shape& shape, const LatticeParams& params, LatticeMesh& out);

// Ideal (regular lattice) tet volume for this spacing: spacing^3 / (6 sqrt 2).
double ideal_tet_volume(double spacing);

// Bubble-mesh relaxation: surface nodes on the surface, then inner nodes.
void relax_bubble_mesh(const Shape& shape, const LatticeParams& params, uint32_t iterations,
                       LatticeMesh& mesh);

// 1 for every node of a face used by exactly one tet.
std::vector<uint8_t> boundary_node_flags(const uint32_t* tets, size_t tet_count, size_t node_count);

}  // namespace meshing
}  // namespace tofu
