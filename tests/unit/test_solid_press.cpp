// The paper's press on the solid model (docs/material.md): a puncture test
// with a yield point, a material that keeps its volume and never inverts an
// intact tet, a clean hole under the stick, the same outcome at any stick
// speed from 0.5 to 2 mm/s, and the same force at any mesh spacing; and the
// contacts: a plate at rest without chatter, no tangential force on a
// frictionless plate, and a fast stick that meets every node in its path.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "test_helpers.h"

namespace {

MeshPtr cube(double spacing = 0.0034) {
  tofu_mesh_def md = tofu_mesh_def_default();
  md.spacing = spacing;
  return build_mesh(md);
}

tofu_tet_stats tet_stats(const tofu_world* w) {
  tofu_tet_stats s{};
  s.struct_size = sizeof s;
  EXPECT_EQ(tofu_world_get_tet_stats(w, &s), TOFU_OK);
  return s;
}

// The 8 mm round stick pressed into the top of the cube at `speed` (m/s)
// from 0.1 mm above it to `depth`; `each` sees the world and the depth
// after every tick. Returns F_b's Y component per tick.
std::vector<double> press(tofu_world* w, double speed, double depth,
                          const std::function<void(const tofu_world*, double)>& each = nullptr) {
  tofu_tool_def stick = tofu_tool_round_stick();
  EXPECT_EQ(tofu_world_set_tool(w, &stick), TOFU_OK);
  const double top = 0.030, start = top + 1e-4;
  const size_t ticks = size_t(std::lround((depth + 1e-4) / (speed * 1e-3)));
  std::vector<double> force;
  force.reserve(ticks + 1);
  for (size_t t = 0; t <= ticks; ++t) {
    const double p[3] = {0, start - speed * 1e-3 * double(t), 0};
    EXPECT_EQ(tofu_world_set_tool_pose(w, p, nullptr), TOFU_OK);
    const tofu_status s = tofu_world_step(w, 1);
    EXPECT_EQ(s, TOFU_OK) << tofu_last_error();
    if (s != TOFU_OK) break;
    force.push_back(report_of(w).tool_force_filtered[1]);
    if (each) each(w, top - p[1]);
  }
  return force;
}

// Depth (m) of tick t of press() at `speed`.
double depth_of(size_t t, double speed) { return speed * 1e-3 * double(t) - 1e-4; }

TEST(SolidPress, KeepsItsVolumeNeverInvertsAnIntactTetAndMakesACleanHole) {
  MeshPtr m = cube();
  WorldPtr w = make_world(m.get(), tofu_world_def_default());
  double least_volume = 1;
  size_t most_inverted = 0;
  press(w.get(), 0.002, 0.020, [&](const tofu_world* world, double) {
    const tofu_tet_stats s = tet_stats(world);
    least_volume = std::min(least_volume, s.intact_volume_ratio);
    most_inverted = std::max(most_inverted, s.inverted_count);
  });
  EXPECT_GE(least_volume, 0.97);  // the paper's model loses half of it (docs/material.md)
  EXPECT_EQ(most_inverted, 0u);
  // The hole: of the material in the column under the stick's middle in the
  // top third, how much was carried down with the stick: it ends under the
  // stick, 5 mm or more below where it was (the paper's model presses it
  // into a sheet under the tip). Crumbs thrown out of the hole onto the
  // ground beside the stick do not count.
  const size_t n = tofu_world_node_count(w.get());
  const double* x0 = tofu_mesh_rest_positions(m.get());
  const double* x = tofu_world_positions(w.get());
  size_t column = 0, carried = 0;
  for (size_t i = 0; i < n; ++i) {
    if (std::hypot(x0[3 * i], x0[3 * i + 2]) > 0.0035 || x0[3 * i + 1] < 0.018) continue;
    ++column;
    carried += x[3 * i + 1] < x0[3 * i + 1] - 0.005 && std::hypot(x[3 * i], x[3 * i + 2]) < 0.005;
  }
  std::printf("upper column: %zu nodes, %zu carried down with the stick; least intact volume %.4f\n", column, carried,
              least_volume);
  ASSERT_GT(column, 5u);
  // The paper's model carries all of the column. Which of the nodes nearest
  // the tip's rim stay on it is decided by the order of the breaks, so the
  // count moves by a node with the last bits of the arithmetic (3 or 4 of 11
  // here): the bound is half the column.
  EXPECT_LE(double(carried), 0.5 * double(column));
  // And the stick went in: springs were cut under and around it.
  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  ASSERT_EQ(tofu_mesh_get_info(m.get(), &info), TOFU_OK);
  EXPECT_LT(report_of(w.get()).springs_alive, info.spring_count - 100);
}

// Puncture (Bourne, "Food Texture and Viscosity", 2002, ch. 4): the force
// grows as the stick indents the surface elastically, drops at the yield
// point, where the surface breaks, and goes on at a plateau while the stick
// cuts its way in. Before the yield, the indentation follows Sneddon's
// flat punch on an elastic half-space: F = 2 a E delta / (1 - nu^2).
TEST(SolidPress, APunctureTestHasItsElasticRiseItsYieldPointAndAPlateau) {
  MeshPtr m = cube();
  const tofu_world_def d = tofu_world_def_default();
  WorldPtr w = make_world(m.get(), d);
  const double speed = 0.002;
  const std::vector<double> f = press(w.get(), speed, 0.016);
  // The elastic rise: the slope between 1 and 2 mm.
  const size_t t1 = size_t((0.001 + 1e-4) / (speed * 1e-3)), t2 = size_t((0.002 + 1e-4) / (speed * 1e-3));
  const double slope = (f[t2] - f[t1]) / 0.001;
  const double E = d.material.youngs_modulus, nu = d.material.poisson_ratio, a = 0.004;
  const double sneddon = 2 * a * E / (1 - nu * nu);
  // The cube is 7.5 radii deep and wide, bonded to the ground by friction:
  // stiffer than a half-space by some tens of percent.
  EXPECT_GT(slope, 0.95 * sneddon);
  EXPECT_LT(slope, 1.6 * sneddon);
  // The yield: the largest force in the first 10 mm, then a drop.
  const size_t t10 = size_t((0.010 + 1e-4) / (speed * 1e-3));
  const size_t yield = size_t(std::max_element(f.begin(), f.begin() + t10) - f.begin());
  const double yield_depth = depth_of(yield, speed);
  double after = f[yield];
  for (size_t t = yield; t < std::min(f.size(), yield + size_t(0.001 / (speed * 1e-3))); ++t) after = std::min(after, f[t]);
  double plateau = 0;
  size_t count = 0;
  for (size_t t = t10; t < f.size(); ++t) plateau += f[t], ++count;
  plateau /= double(count);
  std::printf("elastic slope %.1f N/m (Sneddon %.1f), yield %.3f N at %.1f mm, %.3f N 1 mm after, plateau %.3f N\n",
              slope, sneddon, f[yield], yield_depth * 1e3, after, plateau);
  EXPECT_GT(yield_depth, 0.002);
  EXPECT_LT(yield_depth, 0.009);
  EXPECT_LT(after, 0.75 * f[yield]);  // the surface breaks
  EXPECT_GT(plateau, 0.3 * f[yield]);  // and the stick goes on cutting, against a force
  EXPECT_LT(plateau, 1.5 * f[yield]);
}

// The outcome of the press at 0.5, 1 and 2 mm/s: the springs cut by 8 mm
// deep agree within 15 % (the paper's model cuts 12 / 64 / 192 by 20 mm,
// 16x: its damping of absolute velocity is a drag on the whole object).
TEST(SolidPress, TheOutcomeDoesNotDependOnTheSticksSpeed) {
  MeshPtr m = cube();
  std::vector<size_t> cut;
  for (double speed : {0.0005, 0.001, 0.002}) {
    WorldPtr w = make_world(m.get(), tofu_world_def_default());
    press(w.get(), speed, 0.008);
    tofu_mesh_info info{};
    info.struct_size = sizeof info;
    ASSERT_EQ(tofu_mesh_get_info(m.get(), &info), TOFU_OK);
    cut.push_back(info.spring_count - report_of(w.get()).springs_alive);
  }
  std::printf("springs cut by 8 mm at 0.5 / 1 / 2 mm/s: %zu / %zu / %zu\n", cut[0], cut[1], cut[2]);
  const size_t hi = *std::max_element(cut.begin(), cut.end()), lo = *std::min_element(cut.begin(), cut.end());
  ASSERT_GT(lo, 0u);
  EXPECT_LE(double(hi - lo), 0.15 * double(hi));
}

// The same material at any spacing: the yield force of the press at 3.4,
// 2.4 and 1.7 mm; the two finest within 15 % (the paper's model: 1.6x
// between 3.4 and 2.4 mm), and the elastic force at 2 mm within 5 %.
TEST(SolidPress, TheForceConvergesAsTheSpacingShrinks) {
  const double speed = 0.004;  // fast enough for the fine mesh, still quasi-static here (docs/material.md)
  std::vector<double> yield, elastic;
  for (double spacing : {0.0034, 0.0024, 0.0017}) {
    MeshPtr m = cube(spacing);
    WorldPtr w = make_world(m.get(), tofu_world_def_default());
    const std::vector<double> f = press(w.get(), speed, 0.008);
    yield.push_back(*std::max_element(f.begin(), f.end()));
    elastic.push_back(f[size_t((0.002 + 1e-4) / (speed * 1e-3))]);
    std::printf("spacing %.1f mm: force at 2 mm %.4f N, yield %.4f N\n", spacing * 1e3, elastic.back(), yield.back());
  }
  EXPECT_NEAR(elastic[2], elastic[1], 0.05 * elastic[2]);
  EXPECT_NEAR(yield[2], yield[1], 0.15 * yield[2]);
}

// A plate resting on half of the top, frictionless: every tick the same
// contacts, a force that changes by less than 0.5 % a tick, and nothing
// along the plate (the paper's model: the count changes every tick and the
// force jumps ~100 %).
TEST(SolidContact, AFrictionlessPlateAtRestHoldsStillWithNoTangentialForce) {
  MeshPtr m = cube();
  tofu_world_def d = tofu_world_def_default();
  d.features &= ~uint32_t(TOFU_FEATURE_FRICTION);
  WorldPtr w = make_world(m.get(), d);
  tofu_tool_def plate = tofu_tool_square_stick();
  plate.width = 0.03;
  plate.depth = 0.04;
  ASSERT_EQ(tofu_world_set_tool(w.get(), &plate), TOFU_OK);
  // Lowered onto the half x > 0 of the top by 0.5 mm in 0.2 s, then held.
  const double start = 0.0301, rest = 0.0295;
  std::vector<tofu_step_report> held;
  for (int t = 0; t < 900; ++t) {
    const double p[3] = {0.015, start - std::min(1.0, t / 200.0) * (start - rest), 0};
    ASSERT_EQ(tofu_world_set_tool_pose(w.get(), p, nullptr), TOFU_OK);
    ASSERT_EQ(tofu_world_step(w.get(), 1), TOFU_OK) << tofu_last_error();
    if (t >= 700) held.push_back(report_of(w.get()));
  }
  double worst_change = 0, worst_tangential = 0;
  size_t count_changes = 0;
  for (size_t k = 1; k < held.size(); ++k) {
    count_changes += held[k].contact_count != held[k - 1].contact_count;
    worst_change = std::max(worst_change, std::abs(held[k].tool_force[1] - held[k - 1].tool_force[1]) /
                                              std::abs(held[k].tool_force[1]));
    worst_tangential = std::max({worst_tangential, std::abs(held[k].tool_force[0]), std::abs(held[k].tool_force[2])});
  }
  std::printf("plate at rest: %zu contacts, %zu changes of count, force %.4f N, worst change a tick %.2e, "
              "tangential %.1e N\n", held.back().contact_count, count_changes, held.back().tool_force[1],
              worst_change, worst_tangential);
  EXPECT_GT(held.back().contact_count, 10u);
  EXPECT_GT(held.back().tool_force[1], 0.0);
  EXPECT_EQ(count_changes, 0u);
  EXPECT_LT(worst_change, 0.005);
  EXPECT_LE(worst_tangential, 1e-12 * held.back().tool_force[1]);
}

// A stick sweeping sideways through the cube at 10 m/s (10 mm a tick, more
// than its 8 mm width) meets every node in its path (the paper's model
// misses 28 % of them).
TEST(SolidContact, AFastStickMeetsEveryNodeInItsPath) {
  MeshPtr m = cube();
  WorldPtr w = make_world(m.get(), tofu_world_def_default());
  tofu_tool_def stick = tofu_tool_round_stick();
  ASSERT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
  for (int t = 0; t <= 6; ++t) {  // x from -30 to +30 mm, the tip 4 mm above the ground
    const double p[3] = {-0.030 + 0.010 * t, 0.004, 0};
    ASSERT_EQ(tofu_world_set_tool_pose(w.get(), p, nullptr), TOFU_OK);
    ASSERT_EQ(tofu_world_step(w.get(), 1), TOFU_OK) << tofu_last_error();
  }
  const size_t n = tofu_world_node_count(w.get());
  const double* x0 = tofu_mesh_rest_positions(m.get());
  const double* x = tofu_world_positions(w.get());
  size_t in_path = 0, untouched = 0;
  for (size_t i = 0; i < n; ++i) {
    if (std::abs(x0[3 * i + 2]) > 0.002 || x0[3 * i + 1] < 0.006) continue;  // well inside the swept band
    ++in_path;
    untouched += std::abs(x[3 * i] - x0[3 * i]) < 0.001;
  }
  std::printf("fast stick: %zu nodes in its path, %zu untouched\n", in_path, untouched);
  ASSERT_GT(in_path, 20u);
  EXPECT_EQ(untouched, 0u);
}

}  // namespace
