// Eq 8: a spring is cut in the first tick that ends with it longer than
// l_p l0, never earlier; a cut spring exerts no force afterwards.
#include <cmath>

#include "test_helpers.h"

namespace {

TEST(Cutting, SpringCutsExactlyWhenItPassesTheLimit) {
  // Two nodes flying apart at 0.01 m/s each; a spring too weak to matter,
  // no damping: the length grows as l0 + 0.02 t.
  MeshPtr mesh = springs_mesh({0, 0, 0, 0.01, 0, 0}, {0, 1});
  tofu_world_def def = bare_world_def();
  def.material.spring_k = 1e-12;
  def.material.damping_alpha = 0;
  def.material.stretch_limit = 1.3;
  WorldPtr w = make_world(mesh.get(), def);
  const double v[6] = {-0.01, 0, 0, 0.01, 0, 0};
  ASSERT_EQ(tofu_world_set_state(w.get(), nullptr, v), TOFU_OK);
  // 0.01 + 0.02 t > 0.013 first at t > 0.15 s: tick 151 (tick 150 ends at 0.013).
  for (int t = 1; t <= 200; ++t) {
    ASSERT_EQ(tofu_world_step(w.get(), 1), TOFU_OK);
    const double len = spring_length(w.get(), mesh.get(), 0);
    const bool alive = tofu_world_spring_alive(w.get())[0] != 0;
    EXPECT_EQ(alive, len <= 1.3 * 0.01) << "tick " << t << " length " << len;
    if (t <= 149) {
      EXPECT_TRUE(alive) << t;
    }
    if (t >= 152) {
      EXPECT_FALSE(alive) << t;
    }
    const tofu_step_report r = report_of(w.get());
    EXPECT_EQ(r.springs_alive, alive ? 1u : 0u);
  }
}

TEST(Cutting, BarPulledAtBothEndsCutsOnlyOverstretchedSprings) {
  // A chain of 8 springs with uneven stretch rates.
  std::vector<double> nodes;
  std::vector<uint32_t> springs;
  for (uint32_t i = 0; i < 9; ++i) {
    nodes.insert(nodes.end(), {0.01 * i, 0, 0});
    if (i) springs.insert(springs.end(), {i - 1, i});
  }
  MeshPtr mesh = springs_mesh(nodes, springs);
  tofu_world_def def = bare_world_def();
  def.material.damping_alpha = 0.5;
  WorldPtr w = make_world(mesh.get(), def);
  std::vector<double> v(27, 0.0);
  v[0] = -0.05;   // the ends are pulled apart
  v[24] = 0.08;
  ASSERT_EQ(tofu_world_set_state(w.get(), nullptr, v.data()), TOFU_OK);

  std::vector<uint8_t> was_alive(8, 1);
  size_t cuts = 0;
  for (int t = 0; t < 3000; ++t) {
    // Hold the pull: the end nodes keep their speed.
    std::vector<double> vel(tofu_world_velocities(w.get()), tofu_world_velocities(w.get()) + 27);
    if (was_alive.front()) vel[0] = -0.05;
    if (was_alive.back()) vel[24] = 0.08;
    ASSERT_EQ(tofu_world_set_state(w.get(), nullptr, vel.data()), TOFU_OK);
    ASSERT_EQ(tofu_world_step(w.get(), 1), TOFU_OK);
    for (size_t e = 0; e < 8; ++e) {
      const bool alive = tofu_world_spring_alive(w.get())[e] != 0;
      const double len = spring_length(w.get(), mesh.get(), e);
      if (alive) {
        EXPECT_LE(len, 1.3 * 0.01) << "spring " << e << " tick " << t;
      }
      if (was_alive[e] && !alive) {
        EXPECT_GT(len, 1.3 * 0.01) << "spring " << e << " cut early at tick " << t;
        ++cuts;
      }
      EXPECT_FALSE(!was_alive[e] && alive) << "a cut spring came back";
      was_alive[e] = alive;
    }
  }
  EXPECT_GE(cuts, 1u);
}

TEST(Cutting, CutSpringExertsNoForce) {
  // Once cut, the two nodes of a lone spring coast: with alpha = 0 and no
  // gravity their velocities stay exactly constant.
  MeshPtr mesh = springs_mesh({0, 0, 0, 0.01, 0, 0}, {0, 1});
  tofu_world_def def = bare_world_def();
  def.material.damping_alpha = 0;
  WorldPtr w = make_world(mesh.get(), def);
  const double x[6] = {-0.002, 0, 0, 0.0121, 0, 0};  // 1.41 l0: cut in the first tick
  ASSERT_EQ(tofu_world_set_state(w.get(), x, nullptr), TOFU_OK);
  ASSERT_EQ(tofu_world_step(w.get(), 1), TOFU_OK);
  ASSERT_EQ(tofu_world_spring_alive(w.get())[0], 0);
  EXPECT_EQ(report_of(w.get()).springs_cut_last_tick, 1u);
  const std::vector<double> v1(tofu_world_velocities(w.get()), tofu_world_velocities(w.get()) + 6);
  ASSERT_EQ(tofu_world_step(w.get(), 50), TOFU_OK);
  for (int d = 0; d < 6; ++d) EXPECT_EQ(tofu_world_velocities(w.get())[d], v1[d]);
  EXPECT_EQ(report_of(w.get()).springs_cut_last_tick, 0u);
}

TEST(Cutting, FeatureOffKeepsEverySpring) {
  MeshPtr mesh = springs_mesh({0, 0, 0, 0.01, 0, 0}, {0, 1});
  tofu_world_def def = bare_world_def();
  def.features &= ~uint32_t(TOFU_FEATURE_CUTTING);
  WorldPtr w = make_world(mesh.get(), def);
  const double x[6] = {-0.01, 0, 0, 0.02, 0, 0};  // 3 l0
  ASSERT_EQ(tofu_world_set_state(w.get(), x, nullptr), TOFU_OK);
  ASSERT_EQ(tofu_world_step(w.get(), 10), TOFU_OK);
  EXPECT_EQ(tofu_world_spring_alive(w.get())[0], 1);
}

}  // namespace
