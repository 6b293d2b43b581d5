// Every bad mesh definition is refused with its status, a sentence naming
// the field, and no mesh.
#include <limits>

#include "test_mesh_helpers.h"

using namespace mesh_test;

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

void expect_refused(const tofu_mesh_def& d, const char* needle) {
  tofu_mesh* m = nullptr;
  EXPECT_MESH_FAILS(tofu_mesh_build(&d, &m), m, TOFU_E_INVALID_ARGUMENT, needle);
}
}  // namespace

TEST(MeshBadInput, NullDefOrOut) {
  tofu_mesh* m = nullptr;
  EXPECT_MESH_FAILS(tofu_mesh_build(nullptr, &m), m, TOFU_E_INVALID_ARGUMENT, "def");
  const tofu_mesh_def d = tofu_mesh_def_default();
  EXPECT_EQ(tofu_mesh_build(&d, nullptr), TOFU_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tofu_last_error()).find("out"), std::string::npos);
}

TEST(MeshBadInput, StructSizeTooSmall) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.struct_size = 2;  // under 4: not even struct_size (a smaller def is read by prefix: AbiGrowth.*)
  expect_refused(d, "struct_size");
  d.struct_size = 0;
  expect_refused(d, "struct_size");
}

TEST(MeshBadInput, Spacing) {
  for (double bad : {0.0, -1.0, kNaN, kInf}) {
    tofu_mesh_def d = tofu_mesh_def_default();
    d.spacing = bad;
    expect_refused(d, "spacing");
  }
}

TEST(MeshBadInput, BoxSizes) {
  for (int axis = 0; axis < 3; ++axis)
    for (double bad : {0.0, -0.03, kNaN, kInf}) {
      tofu_mesh_def d = tofu_mesh_def_default();
      d.size[axis] = bad;
      expect_refused(d, ("size[" + std::to_string(axis) + "]").c_str());
    }
}

TEST(MeshBadInput, RadiusAndHeight) {
  for (double bad : {0.0, -0.02, kNaN, kInf}) {
    tofu_mesh_def d = sphere_def(bad);
    expect_refused(d, "radius");
    d = cylinder_def(bad, 0.03);
    expect_refused(d, "radius");
    d = cylinder_def(0.02, bad);
    expect_refused(d, "height");
  }
}

TEST(MeshBadInput, SnapDistance) {
  for (double bad : {-0.001, 0.0034, 0.01, kNaN, kInf}) {
    tofu_mesh_def d = tofu_mesh_def_default();
    d.snap_distance = bad;
    expect_refused(d, "snap_distance");
  }
}

TEST(MeshBadInput, MinTetQuality) {
  for (double bad : {-0.1, 1.0, 2.0, kNaN}) {
    tofu_mesh_def d = tofu_mesh_def_default();
    d.min_tet_quality = bad;
    expect_refused(d, "min_tet_quality");
  }
}

TEST(MeshBadInput, ShapeOriginAndIterations) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.shape = static_cast<tofu_shape>(7);
  expect_refused(d, "shape");
  d = tofu_mesh_def_default();
  d.origin[1] = kNaN;
  expect_refused(d, "origin");
  d = tofu_mesh_def_default();
  d.relax_iterations = 4000000000u;
  expect_refused(d, "relax_iterations");
}

TEST(MeshBadInput, ShapeTooSmallForTheSpacing) {
  expect_refused(box_def(0.001, 0.001, 0.001), "too small");
  expect_refused(sphere_def(0.0005), "too small");
}

TEST(MeshBadInput, AbsurdNodeCountIsRefusedBeforeAllocating) {
  expect_refused(box_def(10, 10, 10), "nodes");
  tofu_mesh_def d = sphere_def(1.0);
  d.spacing = 1e-5;
  expect_refused(d, "spacing");
}

TEST(MeshBadInput, TriangleArrays) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.shape = TOFU_SHAPE_TRIANGLES;
  expect_refused(d, "vertices");
  // A tetrahedron surface with one triangle missing: not closed.
  const double v[12] = {0, 0, 0, 0.03, 0, 0, 0, 0.03, 0, 0, 0, 0.03};
  const uint32_t closed[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  d.vertices = v;
  d.vertex_count = 4;
  d.triangles = closed;
  d.triangle_count = 3;
  expect_refused(d, "at least 4 triangles");
  const uint32_t out_of_range[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 9};
  d.triangles = out_of_range;
  d.triangle_count = 4;
  expect_refused(d, "vertex 9");
  const uint32_t flipped[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
  d.triangles = flipped;
  expect_refused(d, "inside out");
  const uint32_t inconsistent[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 3, 2};
  d.triangles = inconsistent;
  expect_refused(d, "consistently oriented");
  const double bad_v[12] = {0, 0, 0, 0.03, 0, 0, 0, kNaN, 0, 0, 0, 0.03};
  d.triangles = closed;
  d.vertices = bad_v;
  expect_refused(d, "non-finite");
  // The valid tetrahedron builds.
  d.vertices = v;
  tofu_mesh* m = nullptr;
  EXPECT_EQ(tofu_mesh_build(&d, &m), TOFU_OK) << tofu_last_error();
  tofu_mesh_destroy(m);
}

TEST(MeshBadInput, AccessorsAcceptNull) {
  tofu_mesh_destroy(nullptr);
  EXPECT_EQ(tofu_mesh_rest_positions(nullptr), nullptr);
  EXPECT_EQ(tofu_mesh_springs(nullptr), nullptr);
  EXPECT_EQ(tofu_mesh_rest_lengths(nullptr), nullptr);
  EXPECT_EQ(tofu_mesh_tets(nullptr), nullptr);
  EXPECT_EQ(tofu_mesh_tet_springs(nullptr), nullptr);
  EXPECT_EQ(tofu_mesh_surface_flags(nullptr), nullptr);
  tofu_mesh_info info;
  EXPECT_EQ(tofu_mesh_get_info(nullptr, &info), TOFU_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tofu_last_error()).find("mesh"), std::string::npos);
  Mesh m = build(box_def(0.01, 0.01, 0.01));
  ASSERT_TRUE(m);
  EXPECT_EQ(tofu_mesh_get_info(m.get(), nullptr), TOFU_E_INVALID_ARGUMENT);
}
