// tofu_world_fragment_sizes: the node count of each connected piece over the
// alive springs, largest first, against boxes cut by planes whose pieces are
// known by construction.
#include <vector>

#include "test_helpers.h"

namespace {

constexpr int kNx = 4, kNy = 5, kNz = 3;
constexpr double kSpacing = 0.005;  // m

uint32_t node_index(int i, int j, int k) { return uint32_t((j * kNz + k) * kNx + i); }

// A kNx x kNy x kNz box of nodes kSpacing apart, a spring along each axis
// between neighbours: one piece of 60 nodes.
MeshPtr box_mesh() {
  std::vector<double> nodes;
  for (int j = 0; j < kNy; ++j)
    for (int k = 0; k < kNz; ++k)
      for (int i = 0; i < kNx; ++i) {
        nodes.push_back(i * kSpacing);
        nodes.push_back(j * kSpacing);
        nodes.push_back(k * kSpacing);
      }
  std::vector<uint32_t> springs;
  for (int j = 0; j < kNy; ++j)
    for (int k = 0; k < kNz; ++k)
      for (int i = 0; i < kNx; ++i) {
        const uint32_t a = node_index(i, j, k);
        if (i + 1 < kNx) springs.insert(springs.end(), {a, node_index(i + 1, j, k)});
        if (j + 1 < kNy) springs.insert(springs.end(), {a, node_index(i, j + 1, k)});
        if (k + 1 < kNz) springs.insert(springs.end(), {a, node_index(i, j, k + 1)});
      }
  return springs_mesh(nodes, springs);
}

std::vector<size_t> sizes_of(const tofu_world* w) {
  size_t count = 0;
  EXPECT_EQ(tofu_world_fragment_sizes(w, nullptr, 0, &count), TOFU_OK) << tofu_last_error();
  std::vector<size_t> sizes(count, 0);
  size_t again = 0;
  EXPECT_EQ(tofu_world_fragment_sizes(w, sizes.data(), sizes.size(), &again), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(again, count);
  size_t fragments = 0;
  EXPECT_EQ(tofu_world_fragment_count(w, &fragments), TOFU_OK);
  EXPECT_EQ(fragments, count);
  return sizes;
}

// Moves the nodes above y_cut up by 1 cm (twice the spacing: every spring
// across the plane is stretched to three times its rest length) and steps
// once, so the paper's eq 8 cuts exactly those springs.
void lift_above(tofu_world* w, double y_cut, uint32_t also_lift_far = UINT32_MAX) {
  const size_t n = tofu_world_node_count(w);
  std::vector<double> x(tofu_world_positions(w), tofu_world_positions(w) + 3 * n);
  for (size_t i = 0; i < n; ++i)
    if (x[3 * i + 1] > y_cut) x[3 * i + 1] += 0.01;
  if (also_lift_far != UINT32_MAX) x[3 * also_lift_far + 0] += 0.05;
  ASSERT_EQ(tofu_world_set_state(w, x.data(), nullptr), TOFU_OK) << tofu_last_error();
  ASSERT_EQ(tofu_world_step(w, 1), TOFU_OK) << tofu_last_error();
}

TEST(WorldFragments, WholeBoxIsOnePiece) {
  MeshPtr mesh = box_mesh();
  WorldPtr w = make_world(mesh.get(), bare_world_def());
  EXPECT_EQ(sizes_of(w.get()), std::vector<size_t>{size_t(kNx * kNy * kNz)});
}

TEST(WorldFragments, BoxCutByAPlaneIsTwoPiecesOfKnownSizes) {
  MeshPtr mesh = box_mesh();
  WorldPtr w = make_world(mesh.get(), bare_world_def());
  // Between the second and third layers of y: 2 layers below, 3 above.
  lift_above(w.get(), 1.5 * kSpacing);
  EXPECT_EQ(sizes_of(w.get()), (std::vector<size_t>{3 * kNx * kNz, 2 * kNx * kNz}));
}

TEST(WorldFragments, NodeThatLostEverySpringIsAPieceOfOne) {
  MeshPtr mesh = box_mesh();
  WorldPtr w = make_world(mesh.get(), bare_world_def());
  // The plane as above, and a top corner pulled 5 cm away from its three
  // neighbours.
  lift_above(w.get(), 1.5 * kSpacing, node_index(0, kNy - 1, 0));
  EXPECT_EQ(sizes_of(w.get()), (std::vector<size_t>{3 * kNx * kNz - 1, 2 * kNx * kNz, 1}));
}

TEST(WorldFragments, CapacityBoundsTheWritesAndCountIsAlwaysTheTotal) {
  MeshPtr mesh = box_mesh();
  WorldPtr w = make_world(mesh.get(), bare_world_def());
  lift_above(w.get(), 1.5 * kSpacing);
  std::vector<size_t> one{7, 7};
  size_t count = 0;
  ASSERT_EQ(tofu_world_fragment_sizes(w.get(), one.data(), 1, &count), TOFU_OK);
  EXPECT_EQ(count, 2u);
  EXPECT_EQ(one[0], size_t(3 * kNx * kNz));  // the largest
  EXPECT_EQ(one[1], 7u);                     // past the capacity: untouched
}

TEST(WorldFragments, BadArgumentsAreRefusedWithASentence) {
  MeshPtr mesh = box_mesh();
  WorldPtr w = make_world(mesh.get(), bare_world_def());
  size_t count = 0, sizes[2] = {0, 0};
  EXPECT_EQ(tofu_world_fragment_sizes(nullptr, sizes, 2, &count), TOFU_E_INVALID_ARGUMENT);
  EXPECT_STREQ(tofu_last_error(), "world is NULL");
  EXPECT_EQ(tofu_world_fragment_sizes(w.get(), sizes, 2, nullptr), TOFU_E_INVALID_ARGUMENT);
  EXPECT_STREQ(tofu_last_error(), "count is NULL");
  EXPECT_EQ(tofu_world_fragment_sizes(w.get(), nullptr, 2, &count), TOFU_E_INVALID_ARGUMENT);
  EXPECT_STREQ(tofu_last_error(), "sizes is NULL with capacity 2");
}

}  // namespace
