// Meshes built from OBJ and STL files, good and bad (tests/data).
#include <algorithm>

#include "test_mesh_helpers.h"

using namespace mesh_test;

namespace {

Mesh from_file(const char* name, const tofu_mesh_def* def = nullptr) {
  tofu_mesh* m = nullptr;
  const std::string path = data_path(name);
  const tofu_status s = tofu_mesh_build_from_file(path.c_str(), def, &m);
  EXPECT_EQ(s, TOFU_OK) << name << ": " << tofu_last_error();
  return Mesh(m);
}

void expect_bad_file(const char* name, tofu_status status, const char* needle) {
  tofu_mesh* m = nullptr;
  const std::string path = data_path(name);
  EXPECT_MESH_FAILS(tofu_mesh_build_from_file(path.c_str(), nullptr, &m), m, status, needle);
  // The sentence says which file.
  EXPECT_NE(std::string(tofu_last_error()).find(name), std::string::npos) << tofu_last_error();
}

}  // namespace

TEST(MeshFiles, EveryCubeFileGivesTheBoxsVolume) {
  Mesh box = build(tofu_mesh_def_default());
  ASSERT_TRUE(box);
  const double exact = 0.03 * 0.03 * 0.03;
  const tofu_mesh_info box_info = info_of(box.get());
  for (const char* name : {"cube.obj", "cube_negative.obj", "cube_ascii.stl", "cube_binary.stl"}) {
    Mesh m = from_file(name);
    ASSERT_TRUE(m) << name;
    const tofu_mesh_info info = info_of(m.get());
    EXPECT_NEAR(info.volume / exact, 1.0, 0.03) << name;
    EXPECT_NEAR(info.volume / box_info.volume, 1.0, 0.03) << name;
    // Same lattice, same placement: the same network as the analytic box.
    EXPECT_EQ(info.node_count, box_info.node_count) << name;
    EXPECT_EQ(info.spring_count, box_info.spring_count) << name;
  }
}

TEST(MeshFiles, DefGivesSpacingAndPlacement) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.spacing = 0.005;
  d.place_on_ground = 0;  // keep the file's coordinates: the cube spans [0, 0.03]^3
  d.shape = TOFU_SHAPE_SPHERE;  // ignored for files
  Mesh m = from_file("cube.obj", &d);
  ASSERT_TRUE(m);
  Mesh fine = from_file("cube.obj");
  ASSERT_TRUE(fine);
  const tofu_mesh_info info = info_of(m.get());
  EXPECT_LT(info.node_count, info_of(fine.get()).node_count);
  const double* x = tofu_mesh_rest_positions(m.get());
  double lo = 1e300, hi = -1e300;
  for (size_t n = 0; n < 3 * info.node_count; ++n) {
    lo = std::min(lo, x[n]);
    hi = std::max(hi, x[n]);
  }
  EXPECT_NEAR(lo, 0.0, 1e-9);
  EXPECT_NEAR(hi, 0.03, 1e-9);
}

TEST(MeshFiles, IcosphereGivesTheSpheresVolume) {
  Mesh m = from_file("icosphere.obj");
  ASSERT_TRUE(m);
  const tofu_mesh_info info = info_of(m.get());
  EXPECT_NEAR(info.volume / (4.0 / 3.0 * kPi * 0.02 * 0.02 * 0.02), 1.0, 0.03);
  const double* x = tofu_mesh_rest_positions(m.get());
  const double threshold = 0.05 * ideal_tet_volume(0.0034);
  for (size_t t = 0; t < info.tet_count; ++t) EXPECT_GT(tet_volume(x, tofu_mesh_tets(m.get()) + 4 * t), threshold);
}

TEST(MeshFiles, MissingFileIsAnIoError) {
  tofu_mesh* m = nullptr;
  EXPECT_MESH_FAILS(tofu_mesh_build_from_file("/no/such/dir/shape.obj", nullptr, &m), m, TOFU_E_IO,
                    "/no/such/dir/shape.obj");
  EXPECT_NE(std::string(tofu_last_error()).find("No such file"), std::string::npos) << tofu_last_error();
  EXPECT_MESH_FAILS(tofu_mesh_build_from_file(nullptr, nullptr, &m), m, TOFU_E_INVALID_ARGUMENT, "path");
  EXPECT_MESH_FAILS(tofu_mesh_build_from_file(data_path("cube.txt").c_str(), nullptr, &m), m,
                    TOFU_E_INVALID_ARGUMENT, ".obj or .stl");
  const std::string cube = data_path("cube.obj");
  EXPECT_EQ(tofu_mesh_build_from_file(cube.c_str(), nullptr, nullptr), TOFU_E_INVALID_ARGUMENT);
}

TEST(MeshFiles, BadDefIsRefusedBeforeReading) {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.spacing = -1;
  tofu_mesh* m = nullptr;
  EXPECT_MESH_FAILS(tofu_mesh_build_from_file(data_path("cube.obj").c_str(), &d, &m), m, TOFU_E_INVALID_ARGUMENT,
                    "spacing");
  d = tofu_mesh_def_default();
  d.struct_size = 3;  // under 4 (a smaller def is read by prefix: AbiGrowth.*)
  EXPECT_MESH_FAILS(tofu_mesh_build_from_file(data_path("cube.obj").c_str(), &d, &m), m, TOFU_E_INVALID_ARGUMENT,
                    "struct_size");
}

TEST(MeshFiles, MalformedFilesAreParseErrors) {
  expect_bad_file("malformed.obj", TOFU_E_PARSE, "'one' is not a vertex reference");
  expect_bad_file("bad_index.obj", TOFU_E_PARSE, "out of range");
  expect_bad_file("nan_vertex.obj", TOFU_E_PARSE, "not finite");
  expect_bad_file("malformed_ascii.stl", TOFU_E_PARSE, "vertx");
  expect_bad_file("truncated.stl", TOFU_E_PARSE, "truncated");
}

TEST(MeshFiles, SurfacesThatBoundNoSolidAreParseErrors) {
  expect_bad_file("open_cube.obj", TOFU_E_PARSE, "is used by 1 triangle (triangle 0): the surface is not closed");
  expect_bad_file("flipped_face.obj", TOFU_E_PARSE, "not consistently oriented");
  expect_bad_file("inside_out.obj", TOFU_E_PARSE, "inside out");
  expect_bad_file("self_intersecting.obj", TOFU_E_PARSE, "intersects itself");
}

TEST(MeshFiles, ConcaveShapeKeepsItsNotch) {
  // An L of 3 cm arms, 1 cm thick, 3 cm deep; once placed on the ground the
  // missing quadrant is x > -0.5 cm and y > 1 cm.
  Mesh m = from_file("l_prism.obj");
  ASSERT_TRUE(m);
  const tofu_mesh_info info = info_of(m.get());
  EXPECT_NEAR(info.volume / 1.5e-5, 1.0, 0.03);
  const double* x = tofu_mesh_rest_positions(m.get());
  const uint32_t* tets = tofu_mesh_tets(m.get());
  const double tol = 1e-9;
  auto in_notch = [&](double px, double py) { return px > -0.005 + tol && py > 0.01 + tol; };
  for (size_t n = 0; n < info.node_count; ++n) EXPECT_FALSE(in_notch(x[3 * n], x[3 * n + 1])) << "node " << n;
  for (size_t t = 0; t < info.tet_count; ++t) {
    double cx = 0, cy = 0;
    for (int c = 0; c < 4; ++c) {
      cx += 0.25 * x[3 * size_t(tets[4 * t + c])];
      cy += 0.25 * x[3 * size_t(tets[4 * t + c]) + 1];
    }
    EXPECT_FALSE(in_notch(cx, cy)) << "tet " << t;
  }
}
