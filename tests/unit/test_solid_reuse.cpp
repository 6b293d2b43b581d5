// The solid model's first substep of a tick starts from the forces of the
// last closing pass, remade only where the contacts moved nodes
// (sim/solid_patch.cpp), and must give the same bits as a full element
// pass. TOFU_FRESH_SPRING_FORCES=1 (a test hook, read at every tick) makes
// every substep a full pass: the stick pressed past the yield ends in the
// same state both ways, on the cube (its tets in one chunk) and on a wide
// box (several chunks) on one and two threads.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "test_helpers.h"

namespace {

struct PressEnd {
  std::vector<double> x, v;
  std::vector<uint8_t> alive;
  double tool_force[3];
  size_t springs_cut;
};

// The round stick pressed at 10 mm/s from 0.1 mm above the top to 5 mm
// deep (the cube yields at about 3 mm), with or without the carried forces.
PressEnd press(const tofu_mesh* mesh, const tofu_world_def& def, bool fresh) {
  if (fresh)
    setenv("TOFU_FRESH_SPRING_FORCES", "1", 1);
  WorldPtr w = make_world(mesh, def);
  const tofu_tool_def stick = tofu_tool_round_stick();
  EXPECT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  tofu_mesh_get_info(mesh, &info);
  const double* rest = tofu_mesh_rest_positions(mesh);
  double top = rest[1];
  for (size_t i = 0; i < info.node_count; ++i) top = std::max(top, rest[3 * i + 1]);
  for (int t = 0; t <= 510; ++t) {
    const double p[3] = {0.0003, top + 1e-4 - 1e-5 * t, -0.0002};
    EXPECT_EQ(tofu_world_set_tool_pose(w.get(), p, nullptr), TOFU_OK);
    const tofu_status s = tofu_world_step(w.get(), 1);
    EXPECT_EQ(s, TOFU_OK) << tofu_last_error();
    if (s != TOFU_OK) break;
  }
  unsetenv("TOFU_FRESH_SPRING_FORCES");
  const size_t n3 = 3 * info.node_count;
  PressEnd end;
  end.x.assign(tofu_world_positions(w.get()), tofu_world_positions(w.get()) + n3);
  end.v.assign(tofu_world_velocities(w.get()), tofu_world_velocities(w.get()) + n3);
  end.alive.assign(tofu_world_spring_alive(w.get()), tofu_world_spring_alive(w.get()) + info.spring_count);
  const tofu_step_report r = report_of(w.get());
  std::memcpy(end.tool_force, r.tool_force, sizeof end.tool_force);
  end.springs_cut = info.spring_count - r.springs_alive;
  return end;
}

void expect_same_bits(const PressEnd& carried, const PressEnd& fresh) {
  EXPECT_GT(carried.springs_cut, 0u);  // past the yield: the stick cut in
  EXPECT_EQ(carried.springs_cut, fresh.springs_cut);
  ASSERT_EQ(carried.x.size(), fresh.x.size());
  EXPECT_EQ(std::memcmp(carried.x.data(), fresh.x.data(), carried.x.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(carried.v.data(), fresh.v.data(), carried.v.size() * sizeof(double)), 0);
  EXPECT_TRUE(carried.alive == fresh.alive);
  EXPECT_EQ(std::memcmp(carried.tool_force, fresh.tool_force, sizeof carried.tool_force), 0);
}

}  // namespace

#if TOFU_TEST_HAVE_HOOKS
#define SKIP_WITHOUT_HOOKS()
#else
#define SKIP_WITHOUT_HOOKS() GTEST_SKIP() << "libtofu built without TOFU_TEST_HOOKS (no TOFU_FRESH_SPRING_FORCES)"
#endif

TEST(SolidReuse, CubePressGivesTheBitsOfFullPasses) {
  SKIP_WITHOUT_HOOKS();
  MeshPtr mesh = build_mesh(tofu_mesh_def_default());
  const tofu_world_def def = tofu_world_def_default();
  expect_same_bits(press(mesh.get(), def, false), press(mesh.get(), def, true));
}

TEST(SolidReuse, ChunkedBoxPressGivesTheBitsOfFullPassesOnOneAndTwoThreads) {
  SKIP_WITHOUT_HOOKS();
  tofu_mesh_def mdef = tofu_mesh_def_default();
  mdef.size[0] = mdef.size[2] = 0.06;  // four times the cube's tets: two chunks of them
  MeshPtr mesh = build_mesh(mdef);
  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  tofu_mesh_get_info(mesh.get(), &info);
  ASSERT_GE(info.tet_count, 2 * 8192u);
  tofu_world_def def = tofu_world_def_default();
  for (uint32_t threads : {1u, 2u}) {
    def.threads = threads;
    expect_same_bits(press(mesh.get(), def, false), press(mesh.get(), def, true));
  }
}

// The substeps after a tick's first take the viscous strain rate from the
// change of each tet's edge Gram matrix since the last substep, not from
// the velocities (sim/solid.h: Viscous::kFromGram): the same rate to O(h).
// A free cube set ringing by a stretch, at ten times the default viscosity,
// loses its kinetic energy as fast either way (TOFU_VISCOSITY_FROM_VELOCITIES=1:
// every substep from the velocities), to 1e-4 of it.
namespace {

std::vector<double> ringing_kinetic_energy(bool from_velocities) {
  if (from_velocities) setenv("TOFU_VISCOSITY_FROM_VELOCITIES", "1", 1);
  MeshPtr mesh = build_mesh(tofu_mesh_def_default());
  tofu_world_def def = tofu_world_def_default();
  def.material.viscosity = 20;
  def.gravity[1] = 0;
  def.features &= ~uint32_t(TOFU_FEATURE_GROUND | TOFU_FEATURE_CUTTING);
  WorldPtr w = make_world(mesh.get(), def);
  const size_t n = tofu_world_node_count(w.get());
  const double* x0 = tofu_mesh_rest_positions(mesh.get());
  double centre = 0;
  for (size_t i = 0; i < n; ++i) centre += x0[3 * i] / double(n);
  std::vector<double> v(3 * n, 0.0);
  for (size_t i = 0; i < n; ++i) v[3 * i] = 2.0 * (x0[3 * i] - centre);  // a strain rate of 2 /s along x
  EXPECT_EQ(tofu_world_set_state(w.get(), nullptr, v.data()), TOFU_OK);
  const double* mass = tofu_world_masses(w.get());
  std::vector<double> kinetic;
  for (int t = 0; t <= 150; ++t) {
    const double* u = tofu_world_velocities(w.get());
    double k = 0;
    for (size_t i = 0; i < 3 * n; ++i) k += 0.5 * mass[i / 3] * u[i] * u[i];
    kinetic.push_back(k);
    EXPECT_EQ(tofu_world_step(w.get(), 1), TOFU_OK) << tofu_last_error();
  }
  unsetenv("TOFU_VISCOSITY_FROM_VELOCITIES");
  return kinetic;
}

}  // namespace

TEST(SolidReuse, TheLaterSubstepsViscosityFromTheTetsChangeOfShapeDampsAsTheVelocitiesDo) {
  SKIP_WITHOUT_HOOKS();
  const std::vector<double> from_gram = ringing_kinetic_energy(false), from_velocities = ringing_kinetic_energy(true);
  ASSERT_EQ(from_gram.size(), from_velocities.size());
  const double k0 = from_velocities.front();
  ASSERT_GT(k0, 0.0);
  EXPECT_LT(from_velocities.back(), 0.01 * k0);  // the viscosity took most of it
  double worst = 0;
  for (size_t t = 0; t < from_gram.size(); ++t) worst = std::max(worst, std::abs(from_gram[t] - from_velocities[t]));
  EXPECT_LT(worst, 1e-4 * k0);
  EXPECT_GT(worst, 0.0);  // and it is the other rate, not the same code
}
