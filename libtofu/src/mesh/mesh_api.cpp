// The C entry points of the mesh layer: definition defaults and validation,
// the build pipeline (shape -> lattice -> snap -> relax -> finish), imports
// and accessors. A failed call allocates nothing that outlives it and leaves
// *out untouched.
#include <algorithm>
#include <array>
#include <cinttypes>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/abi.h"
#include "core/error.h"
#include "mesh/mesh.h"
#include "mesh/mesh_build.h"

namespace {

using tofu::fail;
using tofu::meshing::Vec3;

// Relaxation beyond this many iterations per phase is a mistake, not a wish.
constexpr uint32_t kMaxRelaxIterations = 100000;

tofu_status check_positive(const char* field, double value) {
  if (!(value > 0) || !std::isfinite(value))
    return fail(TOFU_E_INVALID_ARGUMENT, "def->%s must be > 0 and finite, got %g", field, value);
  return TOFU_OK;
}

// The fields every build uses: size, spacing, snapping, relaxation, placement.
tofu_status validate_network_fields(const tofu_mesh_def& def) {
  if (tofu_status s = check_positive("spacing", def.spacing)) return s;
  if (!std::isfinite(def.snap_distance) || def.snap_distance < 0 || def.snap_distance >= def.spacing)
    return fail(TOFU_E_INVALID_ARGUMENT,
                "def->snap_distance must be in [0, spacing) (0 = spacing / 2), got %g with spacing %g",
                def.snap_distance, def.spacing);
  if (!std::isfinite(def.min_tet_quality) || def.min_tet_quality < 0 || def.min_tet_quality >= 1)
    return fail(TOFU_E_INVALID_ARGUMENT, "def->min_tet_quality must be in [0, 1), got %g", def.min_tet_quality);
  if (def.relax_iterations > kMaxRelaxIterations)
    return fail(TOFU_E_INVALID_ARGUMENT, "def->relax_iterations must be at most %" PRIu32 ", got %" PRIu32,
                kMaxRelaxIterations, def.relax_iterations);
  if (!tofu::finite3(def.origin))
    return fail(TOFU_E_INVALID_ARGUMENT, "def->origin must be finite, got (%g, %g, %g)", def.origin[0],
                def.origin[1], def.origin[2]);
  return TOFU_OK;
}

tofu::meshing::LatticeParams lattice_params(const tofu_mesh_def& def) {
  tofu::meshing::LatticeParams p;
  p.spacing = def.spacing;
  p.snap_distance = def.snap_distance > 0 ? def.snap_distance : 0.5 * def.spacing;
  p.min_tet_quality = def.min_tet_quality;
  return p;
}

// A rough node count from the shape's bounding box, refused before any
// allocation when absurd (a 10 m box at 3 mm spacing).
tofu_status check_node_estimate(const Vec3& extent, double spacing) {
  const double estimate = (extent.x() / spacing + 2) * (extent.y() / spacing + 2) * (extent.z() / spacing + 2) *
                          std::sqrt(2.0);
  if (!(estimate <= tofu::meshing::kMaxLatticeNodes))
    return fail(TOFU_E_INVALID_ARGUMENT,
                "the mesh would need about %.3g nodes (shape %g x %g x %g m at def->spacing %g m), more than the "
                "limit of %.3g: use a larger spacing or a smaller shape",
                estimate, extent.x(), extent.y(), extent.z(), spacing, tofu::meshing::kMaxLatticeNodes);
  return TOFU_OK;
}

tofu_status build_from_shape(const tofu::meshing::Shape& shape, const tofu_mesh_def& def, tofu_mesh** out) {
  const tofu::meshing::Aabb box = shape.bounds();
  if (tofu_status s = check_node_estimate(box.hi - box.lo, def.spacing)) return s;
  const tofu::meshing::LatticeParams params = lattice_params(def);
  tofu::meshing::LatticeMesh lattice;
  if (tofu_status s = tofu::meshing::build_lattice(shape, params, lattice)) return s;
  tofu::meshing::relax_bubble_mesh(shape, params, def.relax_iterations, lattice);

  auto mesh = std::make_unique<tofu_mesh>();
  mesh->rest_positions.resize(3 * lattice.positions.size());
  for (size_t n = 0; n < lattice.positions.size(); ++n)
    for (int a = 0; a < 3; ++a) mesh->rest_positions[3 * n + a] = lattice.positions[n][a];
  mesh->tets.resize(4 * lattice.tets.size());
  for (size_t t = 0; t < lattice.tets.size(); ++t)
    for (int c = 0; c < 4; ++c) mesh->tets[4 * t + c] = lattice.tets[t][c];
  if (tofu_status s = tofu::finish_tet_mesh(*mesh)) return s;
  *out = mesh.release();
  return TOFU_OK;
}

// A validated triangle surface, placed as the def says, made into a shape.
tofu_status build_from_triangles(tofu::meshing::TriangleSoup soup, tofu_status status, const std::string& what,
                                 const tofu_mesh_def& def, tofu_mesh** out) {
  if (tofu_status s = tofu::meshing::validate_triangle_surface(soup, status, what)) return s;
  if (def.place_on_ground) {
    // The bottom centre of the bounding box goes to def.origin.
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (size_t i = 0; i < soup.vertex_count(); ++i) {
      const Vec3 v(soup.vertices[3 * i], soup.vertices[3 * i + 1], soup.vertices[3 * i + 2]);
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Vec3 shift = Vec3(def.origin[0], def.origin[1], def.origin[2]) -
                       Vec3(0.5 * (lo.x() + hi.x()), lo.y(), 0.5 * (lo.z() + hi.z()));
    for (size_t i = 0; i < soup.vertex_count(); ++i)
      for (int a = 0; a < 3; ++a) soup.vertices[3 * i + a] += shift[a];
  }
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (size_t i = 0; i < soup.vertex_count(); ++i) {
    const Vec3 v(soup.vertices[3 * i], soup.vertices[3 * i + 1], soup.vertices[3 * i + 2]);
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  // Refuse an absurd size before the shape builds its search grids.
  if (tofu_status s = check_node_estimate(hi - lo, def.spacing)) return s;
  const auto shape = tofu::meshing::make_triangle_shape(soup, 2.0 * def.spacing);
  return build_from_shape(*shape, def, out);
}

tofu_status build(const tofu_mesh_def& def, tofu_mesh** out) {
  if (tofu_status s = validate_network_fields(def)) return s;
  const Vec3 origin(def.origin[0], def.origin[1], def.origin[2]);
  switch (def.shape) {
    case TOFU_SHAPE_BOX: {
      static const char* kSizeName[3] = {"size[0]", "size[1]", "size[2]"};
      for (int a = 0; a < 3; ++a)
        if (tofu_status s = check_positive(kSizeName[a], def.size[a])) return s;
      const Vec3 size(def.size[0], def.size[1], def.size[2]);
      const Vec3 lo = origin - Vec3(0.5 * size.x(), 0, 0.5 * size.z());
      const auto shape = tofu::meshing::make_box(lo, lo + size);
      return build_from_shape(*shape, def, out);
    }
    case TOFU_SHAPE_SPHERE: {
      if (tofu_status s = check_positive("radius", def.radius)) return s;
      const auto shape = tofu::meshing::make_sphere(origin + Vec3(0, def.radius, 0), def.radius);
      return build_from_shape(*shape, def, out);
    }
    case TOFU_SHAPE_CYLINDER: {
      if (tofu_status s = check_positive("radius", def.radius)) return s;
      if (tofu_status s = check_positive("height", def.height)) return s;
      const auto shape = tofu::meshing::make_cylinder(origin, def.radius, def.height);
      return build_from_shape(*shape, def, out);
    }
    case TOFU_SHAPE_TRIANGLES: {
      if (def.vertex_count == 0 || def.vertices == nullptr)
        return fail(TOFU_E_INVALID_ARGUMENT, "def->vertices is %s and def->vertex_count is %zu: a triangle shape needs both",
                    def.vertices ? "set" : "NULL", def.vertex_count);
      if (def.triangle_count == 0 || def.triangles == nullptr)
        return fail(TOFU_E_INVALID_ARGUMENT,
                    "def->triangles is %s and def->triangle_count is %zu: a triangle shape needs both",
                    def.triangles ? "set" : "NULL", def.triangle_count);
      if (def.vertex_count > UINT32_MAX || def.triangle_count > UINT32_MAX / 3)
        return fail(TOFU_E_INVALID_ARGUMENT, "def->vertex_count (%zu) or def->triangle_count (%zu) is too large",
                    def.vertex_count, def.triangle_count);
      tofu::meshing::TriangleSoup soup;
      soup.vertices.assign(def.vertices, def.vertices + 3 * def.vertex_count);
      soup.triangles.assign(def.triangles, def.triangles + 3 * def.triangle_count);
      return build_from_triangles(std::move(soup), TOFU_E_INVALID_ARGUMENT, "def->triangles", def, out);
    }
  }
  return fail(TOFU_E_INVALID_ARGUMENT, "def->shape must be a tofu_shape (0..3), got %d", def.shape);
}

tofu_status check_nodes(const double* nodes, size_t node_count) {
  if (!nodes) return fail(TOFU_E_INVALID_ARGUMENT, "nodes is NULL");
  if (node_count == 0) return fail(TOFU_E_INVALID_ARGUMENT, "node_count is 0");
  if (node_count > UINT32_MAX) return fail(TOFU_E_INVALID_ARGUMENT, "node_count %zu does not fit 32-bit indices", node_count);
  for (size_t n = 0; n < node_count; ++n)
    if (!tofu::finite3(nodes + 3 * n))
      return fail(TOFU_E_INVALID_ARGUMENT, "node %zu has a non-finite coordinate (%g, %g, %g)", n, nodes[3 * n],
                  nodes[3 * n + 1], nodes[3 * n + 2]);
  return TOFU_OK;
}

}  // namespace

extern "C" {

tofu_mesh_def tofu_mesh_def_default(void) {
  tofu_mesh_def def;
  std::memset(&def, 0, sizeof def);
  def.struct_size = sizeof(tofu_mesh_def);
  def.shape = TOFU_SHAPE_BOX;
  def.size[0] = def.size[1] = def.size[2] = 0.03;
  def.radius = 0.02;
  def.height = 0.03;
  def.place_on_ground = 1;
  def.spacing = 0.0034;
  def.snap_distance = 0.0;
  def.relax_iterations = 40;
  def.min_tet_quality = 0.05;
  return def;
}

tofu_status tofu_mesh_build(const tofu_mesh_def* def, tofu_mesh** out) {
  TOFU_GUARD_BEGIN
  if (!def) return fail(TOFU_E_INVALID_ARGUMENT, "def is NULL");
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  tofu_mesh_def used{};
  if (tofu_status s = tofu::read_def(def, tofu_mesh_def_default(), "tofu_mesh_def", &used)) return s;
  return build(used, out);
  TOFU_GUARD_END
}

tofu_status tofu_mesh_build_from_file(const char* path, const tofu_mesh_def* def, tofu_mesh** out) {
  TOFU_GUARD_BEGIN
  if (!path) return fail(TOFU_E_INVALID_ARGUMENT, "path is NULL");
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  tofu_mesh_def used{};  // NULL: the defaults
  if (tofu_status s = tofu::read_def(def, tofu_mesh_def_default(), "tofu_mesh_def", &used)) return s;
  if (tofu_status s = validate_network_fields(used)) return s;
  tofu::meshing::TriangleSoup soup;
  if (tofu_status s = tofu::meshing::read_triangle_file(path, soup)) return s;
  return build_from_triangles(std::move(soup), TOFU_E_PARSE, path, used, out);
  TOFU_GUARD_END
}

tofu_status tofu_mesh_from_tets(const double* nodes, size_t node_count, const uint32_t* tets, size_t tet_count,
                                tofu_mesh** out) {
  TOFU_GUARD_BEGIN
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  if (tofu_status s = check_nodes(nodes, node_count)) return s;
  if (!tets) return fail(TOFU_E_INVALID_ARGUMENT, "tets is NULL");
  if (tet_count == 0) return fail(TOFU_E_INVALID_ARGUMENT, "tet_count is 0");
  if (tet_count > UINT32_MAX / 6) return fail(TOFU_E_INVALID_ARGUMENT, "tet_count %zu is too large", tet_count);
  std::vector<std::array<uint32_t, 5>> sorted(tet_count);  // 4 sorted nodes + tet index
  for (size_t t = 0; t < tet_count; ++t) {
    const uint32_t* q = tets + 4 * t;
    for (int c = 0; c < 4; ++c)
      if (q[c] >= node_count)
        return fail(TOFU_E_INVALID_ARGUMENT, "tet %zu uses node %" PRIu32 ", but node_count is %zu", t, q[c],
                    node_count);
    std::array<uint32_t, 5> key = {q[0], q[1], q[2], q[3], static_cast<uint32_t>(t)};
    std::sort(key.begin(), key.begin() + 4);
    for (int c = 0; c < 3; ++c)
      if (key[c] == key[c + 1])
        return fail(TOFU_E_INVALID_ARGUMENT, "tet %zu uses node %" PRIu32 " twice", t, key[c]);
    const double v = tofu::tet_volume(nodes + 3 * q[0], nodes + 3 * q[1], nodes + 3 * q[2], nodes + 3 * q[3]);
    if (v < 0)
      return fail(TOFU_E_INVALID_ARGUMENT,
                  "tet %zu (nodes %" PRIu32 " %" PRIu32 " %" PRIu32 " %" PRIu32
                  ") is negatively oriented (volume %g m^3): swap two of its nodes; tets are not flipped for you",
                  t, q[0], q[1], q[2], q[3], v);
    sorted[t] = key;
  }
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 1; i < tet_count; ++i)
    if (std::equal(sorted[i].begin(), sorted[i].begin() + 4, sorted[i - 1].begin()))
      return fail(TOFU_E_INVALID_ARGUMENT, "tets %" PRIu32 " and %" PRIu32 " have the same four nodes",
                  std::min(sorted[i - 1][4], sorted[i][4]), std::max(sorted[i - 1][4], sorted[i][4]));
  std::vector<std::array<uint32_t, 5>>().swap(sorted);

  auto mesh = std::make_unique<tofu_mesh>();
  mesh->rest_positions.assign(nodes, nodes + 3 * node_count);
  mesh->tets.assign(tets, tets + 4 * tet_count);
  if (tofu_status s = tofu::finish_tet_mesh(*mesh)) return s;
  *out = mesh.release();
  return TOFU_OK;
  TOFU_GUARD_END
}

tofu_status tofu_mesh_from_springs(const double* nodes, size_t node_count, const uint32_t* springs,
                                   size_t spring_count, tofu_mesh** out) {
  TOFU_GUARD_BEGIN
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  if (tofu_status s = check_nodes(nodes, node_count)) return s;
  if (!springs) return fail(TOFU_E_INVALID_ARGUMENT, "springs is NULL");
  if (spring_count == 0) return fail(TOFU_E_INVALID_ARGUMENT, "spring_count is 0");
  if (spring_count > UINT32_MAX / 2) return fail(TOFU_E_INVALID_ARGUMENT, "spring_count %zu is too large", spring_count);
  auto mesh = std::make_unique<tofu_mesh>();
  mesh->rest_positions.assign(nodes, nodes + 3 * node_count);
  mesh->springs.assign(springs, springs + 2 * spring_count);
  if (tofu_status s = tofu::finish_spring_mesh(*mesh)) return s;
  *out = mesh.release();
  return TOFU_OK;
  TOFU_GUARD_END
}

void tofu_mesh_destroy(tofu_mesh* mesh) { delete mesh; }

tofu_status tofu_mesh_get_info(const tofu_mesh* mesh, tofu_mesh_info* out) {
  TOFU_GUARD_BEGIN
  if (!mesh) return fail(TOFU_E_INVALID_ARGUMENT, "mesh is NULL");
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  tofu_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof(tofu_mesh_info);
  info.node_count = mesh->node_count();
  for (uint8_t f : mesh->surface_flags) info.surface_node_count += f;
  info.spring_count = mesh->spring_count();
  info.tet_count = mesh->tet_count();
  if (!mesh->rest_lengths.empty()) {
    double lo = mesh->rest_lengths[0], hi = lo, sum = 0;
    for (double l : mesh->rest_lengths) {
      lo = std::min(lo, l);
      hi = std::max(hi, l);
      sum += l;
    }
    info.edge_length_min = lo;
    info.edge_length_max = hi;
    info.edge_length_mean = sum / double(mesh->rest_lengths.size());
  }
  info.volume = mesh->volume;
  return tofu::write_out_or_whole(info, "tofu_mesh_info", out);
  TOFU_GUARD_END
}

const double* tofu_mesh_rest_positions(const tofu_mesh* mesh) { return mesh ? mesh->rest_positions.data() : nullptr; }
const uint32_t* tofu_mesh_springs(const tofu_mesh* mesh) { return mesh ? mesh->springs.data() : nullptr; }
const double* tofu_mesh_rest_lengths(const tofu_mesh* mesh) { return mesh ? mesh->rest_lengths.data() : nullptr; }
const uint32_t* tofu_mesh_tets(const tofu_mesh* mesh) {
  return mesh && !mesh->tets.empty() ? mesh->tets.data() : nullptr;
}
const uint32_t* tofu_mesh_tet_springs(const tofu_mesh* mesh) {
  return mesh && !mesh->tet_springs.empty() ? mesh->tet_springs.data() : nullptr;
}
const uint8_t* tofu_mesh_surface_flags(const tofu_mesh* mesh) { return mesh ? mesh->surface_flags.data() : nullptr; }

}  // extern "C"
