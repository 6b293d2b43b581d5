// Meshes built from primitives: the paper's objects, their volume, tet
// quality, relaxation, surface flags and the spring/tet bookkeeping.
#include <algorithm>
#include <chrono>
#include <set>
#include <utility>

#include "test_mesh_helpers.h"

using namespace mesh_test;

namespace {

struct NamedShape {
  const char* name;
  tofu_mesh_def def;
  double exact_volume;
};

std::vector<NamedShape> paper_shapes() {
  return {
      {"3 cm cube", box_def(0.03, 0.03, 0.03), 0.03 * 0.03 * 0.03},
      {"3x3x1 cm block", box_def(0.03, 0.01, 0.03), 0.03 * 0.01 * 0.03},
      {"2 cm sphere", sphere_def(0.02), 4.0 / 3.0 * kPi * 0.02 * 0.02 * 0.02},
      {"cylinder r 2 cm h 3 cm", cylinder_def(0.02, 0.03), kPi * 0.02 * 0.02 * 0.03},
  };
}

double edge_spread(const tofu_mesh* m) {
  const tofu_mesh_info info = info_of(m);
  return info.edge_length_max / info.edge_length_min;
}

}  // namespace

TEST(MeshBuild, DefaultsAreThePapersCube) {
  const tofu_mesh_def d = tofu_mesh_def_default();
  EXPECT_EQ(d.struct_size, sizeof(tofu_mesh_def));
  EXPECT_EQ(d.shape, TOFU_SHAPE_BOX);
  for (double s : d.size) EXPECT_DOUBLE_EQ(s, 0.03);
  EXPECT_DOUBLE_EQ(d.radius, 0.02);
  EXPECT_DOUBLE_EQ(d.height, 0.03);
  for (double o : d.origin) EXPECT_EQ(o, 0.0);
  EXPECT_EQ(d.place_on_ground, 1);
  EXPECT_DOUBLE_EQ(d.spacing, 0.0034);
  EXPECT_EQ(d.snap_distance, 0.0);
  EXPECT_EQ(d.relax_iterations, 40u);
  EXPECT_DOUBLE_EQ(d.min_tet_quality, 0.05);
  EXPECT_EQ(d.vertices, nullptr);
  EXPECT_EQ(d.triangles, nullptr);
}

TEST(MeshBuild, VolumeIsWithinThreePercentOfTheShape) {
  for (const NamedShape& s : paper_shapes()) {
    Mesh m = build(s.def);
    ASSERT_TRUE(m) << s.name;
    const tofu_mesh_info info = info_of(m.get());
    EXPECT_NEAR(info.volume / s.exact_volume, 1.0, 0.03) << s.name;
    // The reported volume is the sum of the tets.
    double sum = 0;
    for (size_t t = 0; t < info.tet_count; ++t)
      sum += tet_volume(tofu_mesh_rest_positions(m.get()), tofu_mesh_tets(m.get()) + 4 * t);
    EXPECT_NEAR(sum, info.volume, 1e-12 * info.volume) << s.name;
  }
}

TEST(MeshBuild, EveryTetIsPositiveAndAboveTheQualityThreshold) {
  for (const NamedShape& s : paper_shapes()) {
    for (uint32_t iterations : {0u, 40u}) {
      tofu_mesh_def d = s.def;
      d.relax_iterations = iterations;
      Mesh m = build(d);
      ASSERT_TRUE(m) << s.name;
      const tofu_mesh_info info = info_of(m.get());
      const double threshold = d.min_tet_quality * ideal_tet_volume(d.spacing);
      double smallest = 1e300;
      for (size_t t = 0; t < info.tet_count; ++t)
        smallest = std::min(smallest, tet_volume(tofu_mesh_rest_positions(m.get()), tofu_mesh_tets(m.get()) + 4 * t));
      EXPECT_GT(smallest, threshold) << s.name << " with " << iterations << " iterations";
    }
  }
}

TEST(MeshBuild, RelaxationEvensOutTheEdgeLengths) {
  for (const NamedShape& s : paper_shapes()) {
    tofu_mesh_def raw = s.def;
    raw.relax_iterations = 0;
    Mesh before = build(raw);
    Mesh after = build(s.def);
    ASSERT_TRUE(before && after) << s.name;
    EXPECT_LT(edge_spread(after.get()), edge_spread(before.get())) << s.name;
    // Relaxation moves nodes but never changes the network.
    EXPECT_EQ(info_of(after.get()).spring_count, info_of(before.get()).spring_count) << s.name;
  }
}

TEST(MeshBuild, BoxFacesAreFlaggedAndTheInsideIsNot) {
  const tofu_mesh_def d = box_def(0.03, 0.01, 0.03);
  Mesh m = build(d);
  ASSERT_TRUE(m);
  const tofu_mesh_info info = info_of(m.get());
  const double* x = tofu_mesh_rest_positions(m.get());
  const uint8_t* flags = tofu_mesh_surface_flags(m.get());
  const double lo[3] = {-0.015, 0.0, -0.015}, hi[3] = {0.015, 0.01, 0.015};
  const double tol = 1e-12;
  size_t on_faces = 0;
  for (size_t n = 0; n < info.node_count; ++n) {
    bool on_face = false;
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(x[3 * n + a], lo[a] - tol);
      EXPECT_LE(x[3 * n + a], hi[a] + tol);
      on_face |= std::abs(x[3 * n + a] - lo[a]) < tol || std::abs(x[3 * n + a] - hi[a]) < tol;
    }
    EXPECT_EQ(flags[n], on_face ? 1 : 0) << "node " << n << " at (" << x[3 * n] << ", " << x[3 * n + 1] << ", "
                                         << x[3 * n + 2] << ")";
    on_faces += on_face;
  }
  EXPECT_EQ(info.surface_node_count, on_faces);
  // The corners are kept sharp: every corner of the box is a node.
  for (int corner = 0; corner < 8; ++corner) {
    bool found = false;
    for (size_t n = 0; n < info.node_count && !found; ++n) {
      bool same = true;
      for (int a = 0; a < 3; ++a) same &= std::abs(x[3 * n + a] - ((corner >> a) & 1 ? hi[a] : lo[a])) < tol;
      found = same;
    }
    EXPECT_TRUE(found) << "corner " << corner;
  }
}

TEST(MeshBuild, SphereNodesLieInsideAndSurfaceNodesOnTheSphere) {
  const tofu_mesh_def d = sphere_def(0.02);
  Mesh m = build(d);
  ASSERT_TRUE(m);
  const tofu_mesh_info info = info_of(m.get());
  const double* x = tofu_mesh_rest_positions(m.get());
  const uint8_t* flags = tofu_mesh_surface_flags(m.get());
  for (size_t n = 0; n < info.node_count; ++n) {
    const double r = std::sqrt(x[3 * n] * x[3 * n] + (x[3 * n + 1] - 0.02) * (x[3 * n + 1] - 0.02) +
                               x[3 * n + 2] * x[3 * n + 2]);
    if (flags[n]) {
      EXPECT_NEAR(r, 0.02, 1e-12) << "surface node " << n;
    } else {
      EXPECT_LT(r, 0.02) << "inner node " << n;
    }
  }
  EXPECT_GT(info.surface_node_count, 0u);
  EXPECT_LT(info.surface_node_count, info.node_count);
}

TEST(MeshBuild, OriginPlacesTheBottomCentre) {
  tofu_mesh_def d = cylinder_def(0.01, 0.02);
  d.origin[0] = 0.1;
  d.origin[1] = 0.2;
  d.origin[2] = -0.3;
  Mesh m = build(d);
  ASSERT_TRUE(m);
  const tofu_mesh_info info = info_of(m.get());
  const double* x = tofu_mesh_rest_positions(m.get());
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t n = 0; n < info.node_count; ++n)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], x[3 * n + a]);
      hi[a] = std::max(hi[a], x[3 * n + a]);
    }
  EXPECT_NEAR(lo[1], 0.2, 1e-12);
  EXPECT_NEAR(hi[1], 0.22, 1e-12);
  EXPECT_NEAR(0.5 * (lo[0] + hi[0]), 0.1, 1e-3);
  EXPECT_NEAR(0.5 * (lo[2] + hi[2]), -0.3, 1e-3);
  EXPECT_LE(hi[0], 0.11 + 1e-12);
}

TEST(MeshBuild, SpringsAreTheDistinctTetEdges) {
  Mesh m = build(sphere_def(0.015));
  ASSERT_TRUE(m);
  const tofu_mesh_info info = info_of(m.get());
  const double* x = tofu_mesh_rest_positions(m.get());
  const uint32_t* springs = tofu_mesh_springs(m.get());
  const double* rest = tofu_mesh_rest_lengths(m.get());
  const uint32_t* tets = tofu_mesh_tets(m.get());
  const uint32_t* tet_springs = tofu_mesh_tet_springs(m.get());
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (size_t t = 0; t < info.tet_count; ++t) {
    static const int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    for (int e = 0; e < 6; ++e) {
      const uint32_t a = tets[4 * t + kEdge[e][0]], b = tets[4 * t + kEdge[e][1]];
      edges.insert({std::min(a, b), std::max(a, b)});
      const uint32_t s = tet_springs[6 * t + e];
      ASSERT_LT(s, info.spring_count);
      EXPECT_EQ(springs[2 * s], std::min(a, b));
      EXPECT_EQ(springs[2 * s + 1], std::max(a, b));
    }
  }
  EXPECT_EQ(edges.size(), info.spring_count);
  std::set<std::pair<uint32_t, uint32_t>> unique_springs;
  std::vector<int> degree(info.node_count, 0);
  double sum = 0;
  for (size_t s = 0; s < info.spring_count; ++s) {
    EXPECT_LT(springs[2 * s], springs[2 * s + 1]);
    unique_springs.insert({springs[2 * s], springs[2 * s + 1]});
    EXPECT_NEAR(rest[s], distance(x, springs[2 * s], springs[2 * s + 1]), 1e-15);
    ++degree[springs[2 * s]];
    ++degree[springs[2 * s + 1]];
    sum += rest[s];
  }
  EXPECT_EQ(unique_springs.size(), info.spring_count);
  for (size_t n = 0; n < info.node_count; ++n) EXPECT_GT(degree[n], 0) << "node " << n;
  EXPECT_NEAR(info.edge_length_mean, sum / double(info.spring_count), 1e-15);
  size_t flagged = 0;
  for (size_t n = 0; n < info.node_count; ++n) flagged += tofu_mesh_surface_flags(m.get())[n];
  EXPECT_EQ(flagged, info.surface_node_count);
}

TEST(MeshBuild, SnapDistanceAndQualityAreHonoured) {
  tofu_mesh_def d = box_def(0.03, 0.03, 0.03);
  d.snap_distance = 0.5 * d.spacing;
  Mesh explicit_snap = build(d);
  Mesh default_snap = build(box_def(0.03, 0.03, 0.03));
  ASSERT_TRUE(explicit_snap && default_snap);
  EXPECT_EQ(info_of(explicit_snap.get()).spring_count, info_of(default_snap.get()).spring_count);
  d = sphere_def(0.02);
  d.min_tet_quality = 0.3;
  Mesh strict = build(d);
  ASSERT_TRUE(strict);
  const tofu_mesh_info info = info_of(strict.get());
  for (size_t t = 0; t < info.tet_count; ++t)
    EXPECT_GT(tet_volume(tofu_mesh_rest_positions(strict.get()), tofu_mesh_tets(strict.get()) + 4 * t),
              0.3 * ideal_tet_volume(d.spacing));
}

TEST(MeshBuild, TriangleArraysGiveTheBoxsVolume) {
  const double L = 0.03;
  std::vector<double> v;
  for (int i = 0; i < 8; ++i) {
    v.push_back(L * ((i >> 2) & 1));
    v.push_back(L * ((i >> 1) & 1));
    v.push_back(L * (i & 1));
  }
  const std::vector<uint32_t> quads = {0, 1, 3, 2, 4, 6, 7, 5, 0, 4, 5, 1, 2, 3, 7, 6, 0, 2, 6, 4, 1, 5, 7, 3};
  std::vector<uint32_t> tris;
  for (size_t q = 0; q < 6; ++q) {
    const uint32_t* f = &quads[4 * q];
    tris.insert(tris.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
  }
  tofu_mesh_def d = tofu_mesh_def_default();
  d.shape = TOFU_SHAPE_TRIANGLES;
  d.vertices = v.data();
  d.vertex_count = 8;
  d.triangles = tris.data();
  d.triangle_count = 12;
  Mesh m = build(d);
  ASSERT_TRUE(m);
  EXPECT_NEAR(info_of(m.get()).volume / (L * L * L), 1.0, 0.03);
  // place_on_ground: the bottom centre moved to the origin.
  const double* x = tofu_mesh_rest_positions(m.get());
  double min_x = 1e300, min_y = 1e300;
  for (size_t n = 0; n < info_of(m.get()).node_count; ++n) {
    min_x = std::min(min_x, x[3 * n]);
    min_y = std::min(min_y, x[3 * n + 1]);
  }
  EXPECT_NEAR(min_x, -0.015, 1e-9);
  EXPECT_NEAR(min_y, 0.0, 1e-9);
}

// How fast meshes build is measured by bench/, not here (a timed test
// fails on a loaded machine or under a sanitizer): these check that they do.
TEST(MeshBuild, ThePapersCubeBuilds) {
  Mesh m = build(tofu_mesh_def_default());
  ASSERT_TRUE(m);
  EXPECT_GT(info_of(m.get()).spring_count, 6000u);
}

TEST(MeshBuild, AQuarterMillionSpringBoxBuilds) {
  Mesh m = build(box_def(0.1, 0.1, 0.1));
  ASSERT_TRUE(m);
  EXPECT_GT(info_of(m.get()).spring_count, 200000u);
}

TEST(MeshBuild, SameDefGivesTheSameMesh) {
  Mesh a = build(sphere_def(0.02));
  Mesh b = build(sphere_def(0.02));
  ASSERT_TRUE(a && b);
  const tofu_mesh_info ia = info_of(a.get()), ib = info_of(b.get());
  ASSERT_EQ(ia.node_count, ib.node_count);
  ASSERT_EQ(ia.spring_count, ib.spring_count);
  EXPECT_TRUE(std::equal(tofu_mesh_rest_positions(a.get()), tofu_mesh_rest_positions(a.get()) + 3 * ia.node_count,
                         tofu_mesh_rest_positions(b.get())));
}
