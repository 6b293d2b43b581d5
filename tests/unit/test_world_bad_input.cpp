// Bad input to the world: the named status, a sentence naming the field,
// and no change to any object.
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

#include "test_helpers.h"

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

MeshPtr small_mesh() {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.size[0] = d.size[1] = d.size[2] = 0.012;
  d.spacing = 0.004;
  return build_mesh(d);
}

struct BadField {
  const char* field;
  std::function<void(tofu_world_def&)> spoil;
};

TEST(WorldBadInput, EveryDefFieldOutOfRangeIsRefusedByName) {
  MeshPtr mesh = small_mesh();
  const std::vector<BadField> cases = {
      {"total_mass", [](tofu_world_def& d) { d.material.total_mass = 0; }},
      {"total_mass", [](tofu_world_def& d) { d.material.total_mass = kNaN; }},
      {"spring_k", [](tofu_world_def& d) { d.material.spring_k = -30; }},
      {"spring_k", [](tofu_world_def& d) { d.material.spring_k = kInf; }},
      {"damping_alpha", [](tofu_world_def& d) { d.material.damping_alpha = -1; }},
      {"damping_alpha", [](tofu_world_def& d) { d.material.damping_alpha = kNaN; }},
      {"stretch_limit", [](tofu_world_def& d) { d.material.stretch_limit = 1.0; }},
      {"stretch_limit", [](tofu_world_def& d) { d.material.stretch_limit = kNaN; }},
      {"friction_static", [](tofu_world_def& d) { d.material.friction_static = -0.1; }},
      {"friction_dynamic", [](tofu_world_def& d) { d.material.friction_dynamic = kNaN; }},
      {"friction_dynamic", [](tofu_world_def& d) { d.material.friction_dynamic = 4.0; }},
      {"time_step", [](tofu_world_def& d) { d.time_step = 0; }},
      {"time_step", [](tofu_world_def& d) { d.time_step = kInf; }},
      {"time_step", [](tofu_world_def& d) { d.time_step = -1e-3; }},
      {"substeps", [](tofu_world_def& d) { d.substeps = 100001; }},
      {"integrator", [](tofu_world_def& d) { d.integrator = tofu_integrator(99); }},
      {"gravity", [](tofu_world_def& d) { d.gravity[2] = kNaN; }},
      {"ground_height", [](tofu_world_def& d) { d.ground_height = -kInf; }},
      {"force_filter_window", [](tofu_world_def& d) { d.force_filter_window = 0; }},
      {"features", [](tofu_world_def& d) { d.features = 0x80000000u; }},
      {"struct_size", [](tofu_world_def& d) { d.struct_size = 2; }},  // under 4; smaller: AbiGrowth.*
  };
  for (const BadField& c : cases) {
    tofu_world_def def = tofu_world_def_paper();
    c.spoil(def);
    tofu_world* w = reinterpret_cast<tofu_world*>(0x1);  // must stay untouched
    EXPECT_EQ(tofu_world_create(mesh.get(), &def, &w), TOFU_E_INVALID_ARGUMENT) << c.field;
    EXPECT_EQ(w, reinterpret_cast<tofu_world*>(0x1)) << c.field;
    EXPECT_NE(std::strstr(tofu_last_error(), c.field), nullptr) << c.field << ": " << tofu_last_error();
  }
}

TEST(WorldBadInput, NullPointersAreRefused) {
  MeshPtr mesh = small_mesh();
  const tofu_world_def def = tofu_world_def_paper();
  tofu_world* w = nullptr;
  EXPECT_EQ(tofu_world_create(nullptr, &def, &w), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_world_create(mesh.get(), nullptr, &w), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_world_create(mesh.get(), &def, nullptr), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_world_step(nullptr, 1), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_world_get_report(nullptr, nullptr), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_world_set_state(nullptr, nullptr, nullptr), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_world_set_tool(nullptr, nullptr), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_world_node_count(nullptr), 0u);
  EXPECT_EQ(tofu_world_positions(nullptr), nullptr);
  tofu_world_destroy(nullptr);
  EXPECT_STRNE(tofu_last_error(), "");
}

TEST(WorldBadInput, NonFiniteStateIsRefusedAndNothingChanges) {
  MeshPtr mesh = small_mesh();
  WorldPtr w = make_world(mesh.get(), tofu_world_def_paper());
  const size_t n3 = 3 * tofu_world_node_count(w.get());
  const std::vector<double> before(tofu_world_positions(w.get()), tofu_world_positions(w.get()) + n3);
  std::vector<double> x = before, v(n3, 0.0);
  x[n3 - 1] = kNaN;
  EXPECT_EQ(tofu_world_set_state(w.get(), x.data(), nullptr), TOFU_E_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(tofu_last_error(), "positions"), nullptr) << tofu_last_error();
  v[4] = kInf;
  x = before;
  x[0] += 0.001;  // valid positions with invalid velocities: neither is applied
  EXPECT_EQ(tofu_world_set_state(w.get(), x.data(), v.data()), TOFU_E_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(tofu_last_error(), "velocities"), nullptr) << tofu_last_error();
  for (size_t i = 0; i < n3; ++i) {
    EXPECT_EQ(tofu_world_positions(w.get())[i], before[i]);
    EXPECT_EQ(tofu_world_velocities(w.get())[i], 0.0);
  }
}

TEST(WorldBadInput, BadToolKeepsTheOldToolAndPose) {
  MeshPtr mesh = small_mesh();
  WorldPtr w = make_world(mesh.get(), tofu_world_def_paper());
  const double p[3] = {0, 0.05, 0};
  EXPECT_EQ(tofu_world_set_tool_pose(w.get(), p, nullptr), TOFU_E_STATE);  // no tool yet
  const tofu_tool_def stick = tofu_tool_round_stick();
  ASSERT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
  ASSERT_EQ(tofu_world_set_tool_pose(w.get(), p, nullptr), TOFU_OK);

  tofu_tool_def bad = stick;
  bad.radius = -0.004;
  EXPECT_EQ(tofu_world_set_tool(w.get(), &bad), TOFU_E_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(tofu_last_error(), "radius"), nullptr);
  bad = stick;
  bad.length = kNaN;
  EXPECT_EQ(tofu_world_set_tool(w.get(), &bad), TOFU_E_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(tofu_last_error(), "length"), nullptr);
  bad = tofu_tool_square_stick();
  bad.width = 0;
  EXPECT_EQ(tofu_world_set_tool(w.get(), &bad), TOFU_E_INVALID_ARGUMENT);
  bad.shape = tofu_tool_shape(42);
  EXPECT_EQ(tofu_world_set_tool(w.get(), &bad), TOFU_E_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(tofu_last_error(), "shape"), nullptr);
  bad = stick;
  bad.struct_size = 2;
  EXPECT_EQ(tofu_world_set_tool(w.get(), &bad), TOFU_E_INVALID_ARGUMENT);

  const double nan_pos[3] = {0, kNaN, 0};
  EXPECT_EQ(tofu_world_set_tool_pose(w.get(), nan_pos, nullptr), TOFU_E_INVALID_ARGUMENT);
  const double zero_q[4] = {0, 0, 0, 0};
  EXPECT_EQ(tofu_world_set_tool_pose(w.get(), p, zero_q), TOFU_E_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(tofu_last_error(), "orientation"), nullptr);
  double now[3], q[4];
  ASSERT_EQ(tofu_world_get_tool_pose(w.get(), now, q), TOFU_OK);  // old tool, old pose
  EXPECT_EQ(now[1], 0.05);
  EXPECT_EQ(q[0], 1.0);
}

}  // namespace
