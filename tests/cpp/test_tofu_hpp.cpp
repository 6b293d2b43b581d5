// tofu.hpp: RAII ownership, moves, exceptions, live views.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "tofu.hpp"

namespace {

static_assert(!std::is_copy_constructible_v<tofu::Mesh> && !std::is_copy_assignable_v<tofu::Mesh>);
static_assert(!std::is_copy_constructible_v<tofu::World> && !std::is_copy_assignable_v<tofu::World>);
static_assert(!std::is_copy_constructible_v<tofu::Device> && !std::is_copy_assignable_v<tofu::Device>);
static_assert(!std::is_copy_constructible_v<tofu::Runner> && !std::is_copy_assignable_v<tofu::Runner>);
static_assert(std::is_nothrow_move_constructible_v<tofu::Mesh> && std::is_nothrow_move_assignable_v<tofu::Mesh>);
static_assert(std::is_nothrow_move_constructible_v<tofu::World> && std::is_nothrow_move_assignable_v<tofu::World>);
static_assert(std::is_nothrow_move_constructible_v<tofu::Device>);
static_assert(std::is_nothrow_move_constructible_v<tofu::Runner>);

tofu::Mesh pair_mesh() { return tofu::Mesh::from_springs({0, 0, 0, 0.01, 0, 0}, {0, 1}); }

tofu_world_def bare() {
  tofu_world_def d = tofu_world_def_paper();
  d.gravity[0] = d.gravity[1] = d.gravity[2] = 0;
  d.features &= ~uint32_t(TOFU_FEATURE_GROUND);
  return d;
}

TEST(TofuHpp, VersionMatchesTheHeader) {
  EXPECT_EQ(tofu_version(), uint32_t(TOFU_VERSION));
  EXPECT_EQ(tofu::version_string(), std::to_string(TOFU_VERSION_MAJOR) + "." + std::to_string(TOFU_VERSION_MINOR) +
                                        "." + std::to_string(TOFU_VERSION_PATCH));
}

TEST(TofuHpp, MovesTransferOwnership) {
  tofu::Mesh a = pair_mesh();
  tofu_mesh* raw = a.get();
  tofu::Mesh b = std::move(a);
  EXPECT_EQ(b.get(), raw);
  EXPECT_FALSE(a);
  EXPECT_EQ(b.node_count(), 2u);
  tofu::World w(b, bare());
  tofu::World w2;
  w2 = std::move(w);
  EXPECT_FALSE(w);
  EXPECT_TRUE(w2);
  w2.step(3);
  EXPECT_EQ(w2.report().tick, 3u);
  // A moved-from owner throws a StateError-like tofu::Error, it does not crash.
  try {
    w.step();
    FAIL() << "no throw";
  } catch (const tofu::Error& e) {
    EXPECT_EQ(e.status(), TOFU_E_STATE);
  }
}

TEST(TofuHpp, ErrorsCarryStatusAndSentence) {
  try {
    tofu::Mesh::box({0.03, 0.03, 0.03}, -1.0);
    FAIL() << "no throw";
  } catch (const tofu::Error& e) {
    EXPECT_EQ(e.status(), TOFU_E_INVALID_ARGUMENT);
    EXPECT_STREQ(e.status_name(), "TOFU_E_INVALID_ARGUMENT");
    EXPECT_NE(std::string(e.what()).find("spacing"), std::string::npos) << e.what();
  }
  try {
    tofu::Mesh::from_file(std::string(TOFU_TEST_DATA_DIR) + "/malformed.obj");
    FAIL() << "no throw";
  } catch (const tofu::Error& e) {
    EXPECT_EQ(e.status(), TOFU_E_PARSE);
  }
  EXPECT_THROW(tofu::Mesh::from_file("/nonexistent/x.obj"), tofu::Error);
  EXPECT_THROW(tofu::Device::open("no_such_device"), tofu::Error);
}

TEST(TofuHpp, SpansAreLiveViews) {
  tofu::Mesh mesh = pair_mesh();
  tofu::World w(mesh, bare());
  tofu::Span<double> x = w.positions();
  ASSERT_EQ(x.size(), 6u);
  w.set_state({1, 2, 3, 4, 5, 6});
  EXPECT_EQ(x[4], 5.0);  // the old view shows the new state
  EXPECT_EQ(x.row<3>(1), (tofu::Vec3{4, 5, 6}));
  EXPECT_EQ(w.positions().data(), x.data());
  EXPECT_EQ(mesh.springs().to_vector(), (std::vector<uint32_t>{0, 1}));
  EXPECT_NEAR(mesh.rest_lengths()[0], 0.01, 1e-15);
  EXPECT_EQ(w.spring_alive().size(), 1u);
  EXPECT_THROW(x.at(6), std::out_of_range);
  try {
    w.set_state({1, 2, 3});
    FAIL() << "no throw";
  } catch (const tofu::Error& e) {
    EXPECT_EQ(e.status(), TOFU_E_INVALID_ARGUMENT);
  }
  EXPECT_EQ(x[0], 1.0);  // nothing changed
}

TEST(TofuHpp, CuttingThroughTheWrapper) {
  tofu::Mesh mesh = pair_mesh();
  tofu_world_def d = bare();
  d.material.spring_k = 1e-12;
  d.material.damping_alpha = 0;
  tofu::World w(mesh, d);
  w.set_velocities({-0.01, 0, 0, 0.01, 0, 0});
  w.step(149);
  EXPECT_EQ(w.spring_alive()[0], 1);
  w.step(3);
  EXPECT_EQ(w.spring_alive()[0], 0);
}

TEST(TofuHpp, ToolsAndPose) {
  tofu::Mesh mesh = tofu::Mesh::box({0.01, 0.01, 0.01});
  tofu::World w(mesh);
  w.set_tool(tofu::tools::sphere(0.002));
  w.set_tool_pose({0, 0.02, 0}, {1, 0, 0, 0});
  w.step();
  EXPECT_EQ(w.tool_pose().first[1], 0.02);
  EXPECT_THROW(w.set_tool(tofu::tools::cylinder(-1, 0.05)), tofu::Error);
  w.clear_tool();
}

}  // namespace

static_assert(!std::is_copy_constructible_v<tofu::Scene> && std::is_nothrow_move_constructible_v<tofu::Scene>);
static_assert(!std::is_copy_constructible_v<tofu::Recording> && std::is_nothrow_move_constructible_v<tofu::Recording>);
static_assert(!std::is_copy_constructible_v<tofu::Renderer> && std::is_nothrow_move_constructible_v<tofu::Renderer>);

namespace {

TEST(TofuHpp, AWorldAdoptsACHandleAndKnowsItsSprings) {
  tofu::Mesh mesh = pair_mesh();
  tofu_world* raw = nullptr;
  const tofu_world_def d = bare();
  ASSERT_EQ(tofu_world_create(mesh.get(), &d, &raw), TOFU_OK);
  tofu::World w(raw);
  EXPECT_EQ(w.get(), raw);
  EXPECT_EQ(w.spring_count(), 1u);
  EXPECT_EQ(w.spring_alive().size(), 1u);
  tofu::World moved = std::move(w);
  EXPECT_FALSE(w);
  EXPECT_EQ(moved.get(), raw);
}

TEST(TofuHpp, PrefetchChangesNoBitAndRefusesNoTime) {
  tofu::Mesh mesh = pair_mesh();
  const tofu_world_def d = bare();
  tofu::World plain(mesh, d), warmed(mesh, d);
  for (int t = 0; t < 5; ++t) {
    warmed.prefetch();
    warmed.prefetch(1e-4);
    plain.step();
    warmed.step();
  }
  for (size_t i = 0; i < plain.positions().size(); ++i) EXPECT_EQ(plain.positions()[i], warmed.positions()[i]);
  try {
    warmed.prefetch(0.0);
    FAIL() << "a prefetch with no time was accepted";
  } catch (const tofu::Error& e) {
    EXPECT_EQ(e.status(), TOFU_E_INVALID_ARGUMENT);
  }
}

TEST(TofuHpp, SceneBuildsItsWorldAndRunsIt) {
  if (tofu_scene_parse("{}", nullptr, nullptr) == TOFU_E_UNSUPPORTED) GTEST_SKIP() << "scenes not built";
  const tofu::Scene scene = tofu::Scene::parse(R"({"object": {"spacing": 0.006}, "duration": 0.005})");
  EXPECT_EQ(scene.info().ticks, 5u);
  const tofu::Mesh mesh = scene.build_mesh();
  tofu::World world = scene.create_world(mesh);
  EXPECT_EQ(world.spring_count(), mesh.spring_count());
  tofu_scene_run_def run = tofu_scene_run_def_default();
  run.world = world.get();
  run.no_outputs = 1;
  EXPECT_EQ(scene.run(run).ticks, 5u);
  EXPECT_EQ(world.report().tick, 5u);
  try {
    tofu::Scene::parse(R"({"tool": {"radius": -1}})");
    FAIL() << "a negative radius parsed";
  } catch (const tofu::Error& e) {
    EXPECT_EQ(e.status(), TOFU_E_PARSE);
    EXPECT_NE(std::string(e.what()).find("tool.radius"), std::string::npos) << e.what();
  }
}

TEST(TofuHpp, PlainOwnersFreeWhatTheyHold) {
  tofu::Renderer empty;
  EXPECT_FALSE(empty);
  tofu_renderer* raw = nullptr;
  if (tofu_renderer_create(nullptr, &raw) == TOFU_OK) {  // with OSMesa: the default picture
    tofu::Renderer r(raw);
    EXPECT_EQ(r.get(), raw);
    tofu::Renderer moved = std::move(r);
    EXPECT_FALSE(r);
    EXPECT_EQ(moved.release(), raw);
    tofu_renderer_destroy(raw);
  }
}

}  // namespace
