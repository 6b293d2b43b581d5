// Outside networks: tofu_mesh_from_tets and tofu_mesh_from_springs.
#include <limits>

#include "test_mesh_helpers.h"

using namespace mesh_test;

namespace {

// The unit right tet and a fifth node above its slanted face.
const std::vector<double> kNodes = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};

Mesh from_tets(const std::vector<double>& nodes, const std::vector<uint32_t>& tets) {
  tofu_mesh* m = nullptr;
  const tofu_status s = tofu_mesh_from_tets(nodes.data(), nodes.size() / 3, tets.data(), tets.size() / 4, &m);
  EXPECT_EQ(s, TOFU_OK) << tofu_last_error();
  return Mesh(m);
}

void expect_tets_refused(const std::vector<double>& nodes, const std::vector<uint32_t>& tets, const char* needle) {
  tofu_mesh* m = nullptr;
  EXPECT_MESH_FAILS(tofu_mesh_from_tets(nodes.data(), nodes.size() / 3, tets.data(), tets.size() / 4, &m), m,
                    TOFU_E_INVALID_ARGUMENT, needle);
}

void expect_springs_refused(const std::vector<double>& nodes, const std::vector<uint32_t>& springs,
                            const char* needle) {
  tofu_mesh* m = nullptr;
  EXPECT_MESH_FAILS(tofu_mesh_from_springs(nodes.data(), nodes.size() / 3, springs.data(), springs.size() / 2, &m),
                    m, TOFU_E_INVALID_ARGUMENT, needle);
}

}  // namespace

TEST(MeshImport, RoundTripThroughFromTets) {
  for (const tofu_mesh_def& d : {tofu_mesh_def_default(), sphere_def(0.02)}) {
    Mesh built = build(d);
    ASSERT_TRUE(built);
    const tofu_mesh_info a = info_of(built.get());
    std::vector<double> nodes(tofu_mesh_rest_positions(built.get()),
                              tofu_mesh_rest_positions(built.get()) + 3 * a.node_count);
    std::vector<uint32_t> tets(tofu_mesh_tets(built.get()), tofu_mesh_tets(built.get()) + 4 * a.tet_count);
    Mesh imported = from_tets(nodes, tets);
    ASSERT_TRUE(imported);
    const tofu_mesh_info b = info_of(imported.get());
    EXPECT_EQ(b.node_count, a.node_count);
    EXPECT_EQ(b.spring_count, a.spring_count);
    EXPECT_EQ(b.tet_count, a.tet_count);
    EXPECT_EQ(b.surface_node_count, a.surface_node_count);
    EXPECT_DOUBLE_EQ(b.volume, a.volume);
    EXPECT_DOUBLE_EQ(b.edge_length_min, a.edge_length_min);
  }
}

TEST(MeshImport, TwoTets) {
  Mesh m = from_tets(kNodes, {0, 1, 2, 3, 1, 4, 2, 3});
  ASSERT_TRUE(m);
  const tofu_mesh_info info = info_of(m.get());
  EXPECT_EQ(info.node_count, 5u);
  EXPECT_EQ(info.tet_count, 2u);
  EXPECT_EQ(info.spring_count, 9u);  // 6 + 6 - 3 shared
  EXPECT_EQ(info.surface_node_count, 5u);
  EXPECT_NEAR(info.volume, 1.0 / 6.0 + 1.0 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(info.edge_length_min, 1.0);
  EXPECT_DOUBLE_EQ(info.edge_length_max, std::sqrt(2.0));
}

TEST(MeshImport, BadTetsAreRefused) {
  expect_tets_refused(kNodes, {0, 1, 2, 3, 1, 2, 4, 3}, "tet 1");                 // negative, not flipped
  expect_tets_refused(kNodes, {0, 1, 2, 3, 1, 4, 2, 3, 3, 2, 1, 0}, "same four nodes");
  expect_tets_refused(kNodes, {0, 1, 2, 3, 0, 1, 2, 1}, "twice");
  expect_tets_refused(kNodes, {0, 1, 2, 3, 1, 4, 2, 5}, "node 5");
  expect_tets_refused(kNodes, {0, 1, 2, 3}, "node 4 has no spring");
  std::vector<double> flat = kNodes;
  flat[14] = 0;  // node 4 in the z = 0 plane of nodes 0, 1, 2
  expect_tets_refused(flat, {0, 1, 2, 3, 0, 1, 2, 4}, "zero volume");
  std::vector<double> nan = kNodes;
  nan[4] = std::numeric_limits<double>::quiet_NaN();
  expect_tets_refused(nan, {0, 1, 2, 3, 1, 4, 2, 3}, "node 1");
  tofu_mesh* m = nullptr;
  const uint32_t tet[4] = {0, 1, 2, 3};
  EXPECT_MESH_FAILS(tofu_mesh_from_tets(nullptr, 5, tet, 1, &m), m, TOFU_E_INVALID_ARGUMENT, "nodes");
  EXPECT_MESH_FAILS(tofu_mesh_from_tets(kNodes.data(), 5, nullptr, 1, &m), m, TOFU_E_INVALID_ARGUMENT, "tets");
  EXPECT_MESH_FAILS(tofu_mesh_from_tets(kNodes.data(), 5, tet, 0, &m), m, TOFU_E_INVALID_ARGUMENT, "tet_count");
  EXPECT_MESH_FAILS(tofu_mesh_from_tets(kNodes.data(), 0, tet, 1, &m), m, TOFU_E_INVALID_ARGUMENT, "node_count");
  EXPECT_EQ(tofu_mesh_from_tets(kNodes.data(), 4, tet, 1, nullptr), TOFU_E_INVALID_ARGUMENT);
}

TEST(MeshImport, SpringChain) {
  const std::vector<double> nodes = {0, 0, 0, 1, 0, 0, 3, 0, 0};
  const std::vector<uint32_t> springs = {1, 0, 1, 2};
  tofu_mesh* raw = nullptr;
  ASSERT_EQ(tofu_mesh_from_springs(nodes.data(), 3, springs.data(), 2, &raw), TOFU_OK) << tofu_last_error();
  Mesh m(raw);
  const tofu_mesh_info info = info_of(m.get());
  EXPECT_EQ(info.node_count, 3u);
  EXPECT_EQ(info.spring_count, 2u);
  EXPECT_EQ(info.tet_count, 0u);
  EXPECT_EQ(info.volume, 0.0);
  EXPECT_EQ(tofu_mesh_tets(m.get()), nullptr);
  // Spring order is kept; each is stored with its smaller node first.
  const uint32_t* s = tofu_mesh_springs(m.get());
  EXPECT_EQ(s[0], 0u);
  EXPECT_EQ(s[1], 1u);
  EXPECT_EQ(s[2], 1u);
  EXPECT_EQ(s[3], 2u);
  EXPECT_DOUBLE_EQ(tofu_mesh_rest_lengths(m.get())[0], 1.0);
  EXPECT_DOUBLE_EQ(tofu_mesh_rest_lengths(m.get())[1], 2.0);
  EXPECT_DOUBLE_EQ(info.edge_length_mean, 1.5);
}

TEST(MeshImport, BadSpringsAreRefused) {
  const std::vector<double> nodes = {0, 0, 0, 1, 0, 0, 3, 0, 0};
  expect_springs_refused(nodes, {0, 1, 1, 1}, "itself");
  expect_springs_refused(nodes, {0, 1, 1, 2, 1, 0}, "both join nodes 0 and 1");
  expect_springs_refused(nodes, {0, 1, 1, 3}, "node 3");
  expect_springs_refused(nodes, {0, 1}, "node 2 has no spring");
  expect_springs_refused({0, 0, 0, 1, 0, 0, 1, 0, 0}, {0, 1, 1, 2}, "zero rest length");
  tofu_mesh* m = nullptr;
  const uint32_t spring[2] = {0, 1};
  EXPECT_MESH_FAILS(tofu_mesh_from_springs(nodes.data(), 3, nullptr, 1, &m), m, TOFU_E_INVALID_ARGUMENT, "springs");
  EXPECT_MESH_FAILS(tofu_mesh_from_springs(nodes.data(), 3, spring, 0, &m), m, TOFU_E_INVALID_ARGUMENT,
                    "spring_count");
}
