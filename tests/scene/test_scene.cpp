// Scene files: the default scene, the example scenes, every kind of error
// naming its key path, the scripted motion, and short runs of what a scene
// names (and nothing it does not).
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/scene_test_helpers.h"

namespace {

using namespace scene_test;

#ifdef TOFU_TEST_HAVE_SCENE

ScenePtr parse(const std::string& json, tofu_status expect = TOFU_OK) {
  tofu_scene* s = nullptr;
  const tofu_status st = tofu_scene_parse(json.c_str(), nullptr, &s);
  EXPECT_EQ(st, expect) << json << "\n" << tofu_last_error();
  return ScenePtr(s);
}

// The default scene is the paper's press on the default (solid) material;
// examples/scenes/paper_cube_press.json is the same press on the paper's model.
TEST(Scene, DefaultIsTheCubePressOnTheSolidModel) {
  ScenePtr s = parse(tofu_scene_default_json());
  ASSERT_TRUE(s);
  tofu_scene_info i{};
  ASSERT_EQ(tofu_scene_get_info(s.get(), &i), TOFU_OK);
  EXPECT_EQ(i.mesh.shape, TOFU_SHAPE_BOX);
  for (double e : i.mesh.size) EXPECT_DOUBLE_EQ(e, 0.03);
  const tofu_world_def solid = tofu_world_def_default();
  EXPECT_EQ(i.world.material.model, TOFU_MODEL_SOLID);
  EXPECT_EQ(std::memcmp(&i.world.material, &solid.material, sizeof solid.material), 0);
  EXPECT_EQ(i.world.integrator, TOFU_INTEGRATOR_SYMPLECTIC_EULER);
  EXPECT_EQ(i.world.substeps, 0u);  // automatic
  EXPECT_DOUBLE_EQ(i.world.time_step, 0.001);
  EXPECT_TRUE(i.has_tool);
  EXPECT_DOUBLE_EQ(i.tool.radius, 0.004);  // the 8 mm round stick
  EXPECT_EQ(i.motion, TOFU_SCENE_MOTION_WAYPOINTS);
  EXPECT_EQ(i.ticks, 31000u);              // 31 mm at 1 mm/s
  EXPECT_STREQ(i.output_directory, "tofu-out");
  EXPECT_TRUE(i.has_force_csv && i.has_recording && i.has_pictures);
  double p[3], q[4];
  ASSERT_EQ(tofu_scene_tool_pose(s.get(), 0.0, p, q), TOFU_OK);
  EXPECT_DOUBLE_EQ(p[1], 0.031);
  ASSERT_EQ(tofu_scene_tool_pose(s.get(), 15.5, p, q), TOFU_OK);
  EXPECT_NEAR(p[1], 0.031 - 0.0155, 1e-12);
  ASSERT_EQ(tofu_scene_tool_pose(s.get(), 100.0, p, q), TOFU_OK);  // held at the end
  EXPECT_NEAR(p[1], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(q[0], 1.0);
}

TEST(Scene, ExampleScenesAllLoad) {
  size_t count = 0;
  for (const auto& e : std::filesystem::directory_iterator(TOFU_TEST_SCENES_DIR)) {
    if (e.path().extension() != ".json") continue;
    tofu_scene* s = nullptr;
    EXPECT_EQ(tofu_scene_load(e.path().c_str(), &s), TOFU_OK) << e.path() << ": " << tofu_last_error();
    tofu_scene_destroy(s);
    ++count;
  }
  EXPECT_GE(count, 3u);
}

TEST(Scene, PaperExperimentsHaveThePapersObjects) {
  const auto info = [](const char* file, tofu_scene_info* i) {
    tofu_scene* s = nullptr;
    ASSERT_EQ(tofu_scene_load((std::string(TOFU_TEST_SCENES_DIR) + "/" + file).c_str(), &s), TOFU_OK) << tofu_last_error();
    i->struct_size = sizeof *i;
    tofu_scene_get_info(s, i);
    static std::vector<ScenePtr> keep;  // the info's strings belong to the scene
    keep.emplace_back(s);
  };
  tofu_scene_info i{};
  info("paper_block_press.json", &i);
  EXPECT_DOUBLE_EQ(i.mesh.size[1], 0.01);
  EXPECT_DOUBLE_EQ(i.world.material.total_mass, 0.011);
  info("paper_sphere_press.json", &i);
  EXPECT_EQ(i.mesh.shape, TOFU_SHAPE_SPHERE);
  EXPECT_DOUBLE_EQ(i.mesh.radius, 0.02);
  EXPECT_DOUBLE_EQ(i.world.material.total_mass, 0.036);
  EXPECT_DOUBLE_EQ(i.tool.length, 0.1);
}

struct BadCase {
  const char* json;
  const char* message;  // must appear in tofu_last_error()
};

TEST(Scene, ThePaperModelByNameIsTable1) {
  ScenePtr s = parse(R"({"material": {"model": "paper"}, "duration": 1})");
  ASSERT_TRUE(s);
  tofu_scene_info i{};
  ASSERT_EQ(tofu_scene_get_info(s.get(), &i), TOFU_OK);
  const tofu_world_def paper = tofu_world_def_paper();
  EXPECT_EQ(std::memcmp(&i.world.material, &paper.material, sizeof paper.material), 0);
  EXPECT_EQ(i.world.integrator, TOFU_INTEGRATOR_EXPONENTIAL);
  EXPECT_EQ(i.world.substeps, 1u);
  EXPECT_DOUBLE_EQ(i.world.material.total_mass, 0.030);
}

// simulation.guard is the tick guard's own key (on by default), apart from
// features.energy; a non-boolean is an error naming it.
TEST(Scene, TheGuardIsItsOwnKey) {
  tofu_scene_info i{};
  ScenePtr on = parse(R"({"simulation": {"features": {"energy": false}}, "duration": 1})");
  ASSERT_TRUE(on);
  ASSERT_EQ(tofu_scene_get_info(on.get(), &i), TOFU_OK);
  EXPECT_EQ(i.world.guard, 1u);
  EXPECT_EQ(i.world.features & TOFU_FEATURE_ENERGY, 0u);
  ScenePtr off = parse(R"({"simulation": {"guard": false}, "duration": 1})");
  ASSERT_TRUE(off);
  ASSERT_EQ(tofu_scene_get_info(off.get(), &i), TOFU_OK);
  EXPECT_EQ(i.world.guard, 0u);
  EXPECT_EQ(i.world.features, uint32_t(TOFU_FEATURE_ALL));
  EXPECT_FALSE(parse(R"({"simulation": {"guard": 1}})", TOFU_E_PARSE));
  EXPECT_NE(std::string(tofu_last_error()).find("simulation.guard"), std::string::npos) << tofu_last_error();
}

TEST(Scene, ErrorsNameTheKeyPath) {
  const BadCase cases[] = {
      {R"({"tool": {"radius": -1}})", "tool.radius: must be > 0"},
      {R"({"tool": {"radus": 0.004}})", "tool.radus: unknown key"},
      {R"({"tool": {"preset": "spoon"}})", "tool.preset: must be one of round, square, diagonal"},
      {R"({"tool": {"shape": "convex_hull"}})", "tool.points: is needed"},
      {R"({"object": {"size": [0.03, 0.03]}})", "object.size: must be an array of 3 numbers"},
      {R"({"object": {"size": [0.03, -1, 0.03]}})", "object.size[1]: must be > 0"},
      {R"({"object": {"shape": "cone"}})", "object.shape: must be one of"},
      {R"({"object": {"shape": "sphere", "size": [1, 1, 1]}})", "object.size: only for a box"},
      {R"({"object": {"shape": "file"}})", "object.file: is needed"},
      {R"({"object": {"mass": 0}})", "object.mass: must be > 0"},
      {R"({"object": {"relax_iterations": 1.5}})", "object.relax_iterations: must be an integer"},
      {R"({"material": {"model": "paper", "spring_k": "stiff"}})", "material.spring_k: must be a number"},
      {R"({"material": {"model": "paper", "stretch_limit": 0.9}})", "material.stretch_limit: must be > 1"},
      {R"({"material": {"spring_k": 30}})", "material.spring_k: is a key of material.model \"paper\""},
      {R"({"material": {"model": "paper", "youngs_modulus": 1e4}})", "material.youngs_modulus: is a key of material.model \"solid\""},
      {R"({"material": {"model": "tofu"}})", "material.model: must be \"solid\" or \"paper\""},
      {R"({"material": {"poisson_ratio": 0.5}})", "material.poisson_ratio: must be in [0, 0.499]"},
      {R"({"material": {"youngs_modulus": -1}})", "material.youngs_modulus: must be > 0 Pa"},
      {R"({"material": {"crush_strain": 1}})", "material.crush_strain: must be in"},
      {R"({"material": {"friction_dynamic": 4}})", "material.friction_dynamic: must not exceed"},
      {R"({"simulation": {"substeps": 100001}})", "simulation.substeps: must be in [0, 100000]"},
      {R"({"simulation": {"integrator": "rk4"}})", "simulation.integrator: must be one of"},
      {R"({"simulation": {"features": {"cuting": true}}})", "simulation.features.cuting: unknown key"},
      {R"({"simulation": {"gravity": [0, "down", 0]}})", "simulation.gravity[1]: must be a number"},
      {R"({"tool": {}, "motion": {"type": "press", "speed": 0}})", "motion.speed: must be > 0"},
      {R"({"tool": {}, "motion": {"type": "fly"}})", "motion.type: must be one of press, waypoints, device, none"},
      {R"({"tool": {}, "motion": {"type": "none"}})", "duration: is needed"},
      {R"({"motion": {"type": "press"}})", "motion: needs a tool"},
      {R"({"tool": {}, "motion": {"type": "device"}, "duration": 1})", "motion.plugin: is needed"},
      {R"({"tool": {}, "motion": {"type": "waypoints", "waypoints": [{"t": 1, "position": [0, 0, 0]},
            {"t": 0.5, "position": [0, 0, 0]}]}})", "motion.waypoints[1].t: time goes backwards"},
      {R"({"tool": {}, "motion": {"type": "waypoints", "waypoints": [{"t": 1}]}})",
       "motion.waypoints[0].position: is needed"},
      {R"({"tool": {}, "motion": {"type": "press", "orientation": [0, 0, 0, 0]}})",
       "motion.orientation: must be a non-zero quaternion"},
      {R"({"duration": -2})", "duration: must be > 0"},
      {R"({"duration": 1, "outputs": {"pictures": {"width": 0}}})", "outputs.pictures.width: must be in [1, 8192]"},
      {R"({"duration": 1, "outputs": {"pictures": {"camera": {"fov_y": 0}}}})", "outputs.pictures.camera.fov_y"},
      {R"({"duration": 1, "outputs": {"recording": {"rate": -1}}})", "outputs.recording.rate: must be >= 0"},
      {R"({"duration": 3600, "outputs": {"pictures": {"fps": 60}}})", "outputs.pictures.fps: would make 216000 pictures"},
      {R"({"duration": 1, "outputs": {"recording": {"compression": 12}}})", "outputs.recording.compression"},
      {R"({"duration": 1, "outputs": {"force_csv": 3}})", "outputs.force_csv: must be an object"},
      {R"({"duration": 1, "outputs": {"movie": "x.mp4"}})", "outputs.movie.file: must end in .gif"},
      {R"({"duration": 1, "outputs": {"film": "x.gif"}})", "outputs.film: unknown key"},
      {R"({"duration": 1, "version": 2})", "version: this library reads scene version 1"},
      {R"({"duration": 1, "colour": "red"})", "colour: unknown key"},
      {R"([1, 2])", "scene: must be an object"},
      {R"({"object": )", "scene is not valid JSON"},
  };
  for (const BadCase& c : cases) {
    tofu_scene* s = nullptr;
    EXPECT_EQ(tofu_scene_parse(c.json, nullptr, &s), TOFU_E_PARSE) << c.json;
    EXPECT_EQ(s, nullptr);
    EXPECT_NE(std::string(tofu_last_error()).find(c.message), std::string::npos)
        << c.json << "\n  got: " << tofu_last_error() << "\n  want: " << c.message;
  }
}

TEST(Scene, MangledScenesAreParseErrorsNeverCrashes) {
  // Seeded byte mutations and truncations of the default scene.
  const std::string base = tofu_scene_default_json();
  uint64_t state = 0x9E3779B97F4A7C15ull;
  const auto next = [&state] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  const char junk[] = "{}[],:\"-0123456789.eE+ truefalsnul\\x";
  size_t ok = 0, parse_errors = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string text = base;
    const int edits = 1 + int(next() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = size_t(next() % text.size());
      switch (next() % 3) {
        case 0: text[at] = junk[next() % (sizeof junk - 1)]; break;
        case 1: text.erase(at, 1 + next() % 8); break;
        default: text.insert(at, 1, junk[next() % (sizeof junk - 1)]); break;
      }
      if (text.empty()) text = "{";
    }
    if (next() % 10 == 0) text.resize(size_t(next() % text.size()));
    tofu_scene* s = nullptr;
    const tofu_status st = tofu_scene_parse(text.c_str(), nullptr, &s);
    if (st == TOFU_OK) {
      ++ok;
      tofu_scene_info info{};
      EXPECT_EQ(tofu_scene_get_info(s, &info), TOFU_OK);
      tofu_scene_destroy(s);
    } else {
      ++parse_errors;
      ASSERT_EQ(st, TOFU_E_PARSE) << text;
      ASSERT_EQ(s, nullptr);
      ASSERT_STRNE(tofu_last_error(), "");
    }
  }
  EXPECT_GT(parse_errors, 1000u);
  EXPECT_GT(ok, 0u);  // some mutations only touch strings or digits
}

TEST(Scene, BadArgumentsAndFiles) {
  tofu_scene* s = nullptr;
  EXPECT_EQ(tofu_scene_parse(nullptr, nullptr, &s), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_scene_parse("{}", nullptr, nullptr), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_scene_load("/nonexistent/scene.json", &s), TOFU_E_IO);
  EXPECT_NE(std::string(tofu_last_error()).find("/nonexistent/scene.json"), std::string::npos);
  const std::string dir = work_dir("scene_bad_file");
  { std::ofstream(dir + "/bad.json") << R"({"tool": {"radius": -1}})"; }
  EXPECT_EQ(tofu_scene_load((dir + "/bad.json").c_str(), &s), TOFU_E_PARSE);
  EXPECT_NE(std::string(tofu_last_error()).find("bad.json: tool.radius"), std::string::npos) << tofu_last_error();
  tofu_scene_info i{};
  EXPECT_EQ(tofu_scene_get_info(nullptr, &i), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_scene_run(nullptr, nullptr, nullptr), TOFU_E_INVALID_ARGUMENT);
  ScenePtr none = parse(R"({"duration": 0.01})");
  double p[3], q[4];
  EXPECT_EQ(tofu_scene_tool_pose(none.get(), 0, p, q), TOFU_E_STATE);
  tofu_scene_destroy(nullptr);
}

TEST(Scene, MeshFileIsRelativeToTheSceneFile) {
  const std::string dir = work_dir("scene_mesh_file");
  std::filesystem::copy_file(std::string(TOFU_TEST_SCENES_DIR) + "/../../tests/data/cube.obj", dir + "/cube.obj");
  { std::ofstream(dir + "/s.json") << R"({"object": {"file": "cube.obj", "spacing": 0.005}, "duration": 0.002})"; }
  tofu_scene* raw = nullptr;
  ASSERT_EQ(tofu_scene_load((dir + "/s.json").c_str(), &raw), TOFU_OK) << tofu_last_error();
  ScenePtr s(raw);
  tofu_scene_info i{};
  tofu_scene_get_info(s.get(), &i);
  EXPECT_EQ(std::filesystem::path(i.mesh_file), std::filesystem::path(dir) / "cube.obj");
  tofu_scene_run_def run = tofu_scene_run_def_default();
  const std::string out = dir + "/out";
  run.output_directory = out.c_str();
  tofu_scene_summary sum{};
  ASSERT_EQ(tofu_scene_run(s.get(), &run, &sum), TOFU_OK) << tofu_last_error();
  EXPECT_GT(sum.node_count, 50u);
  EXPECT_EQ(sum.ticks, 2u);
  // Nothing named, nothing written: not even the output folder.
  EXPECT_FALSE(std::filesystem::exists(out));
}

void count_progress(void* user, uint64_t tick, uint64_t total, double, double) {
  auto* calls = static_cast<std::vector<uint64_t>*>(user);
  calls->push_back(tick);
  EXPECT_LE(tick, total);
}

TEST(Scene, ShortPressWritesTheCsvAndSummary) {
  ScenePtr s = parse(R"({
    "object": {"spacing": 0.005},
    "tool": {"preset": "square"},
    "motion": {"type": "press", "start": [0, 0.031, 0], "speed": 0.02, "depth": 0.01},
    "outputs": {"summary": "summary.json", "force_csv": {"file": "f.csv", "every": 10}}})");
  ASSERT_TRUE(s);
  const std::string dir = work_dir("scene_short_press");
  tofu_scene_run_def run = tofu_scene_run_def_default();
  run.output_directory = dir.c_str();
  std::vector<uint64_t> calls;
  run.progress = count_progress;
  run.user = &calls;
  run.progress_interval = 0;
  tofu_scene_summary sum{};
  ASSERT_EQ(tofu_scene_run(s.get(), &run, &sum), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(sum.ticks, 500u);  // 1 cm at 2 cm/s
  EXPECT_NEAR(sum.sim_time, 0.5, 1e-12);
  EXPECT_GT(sum.ticks_per_second, 0);
  EXPECT_GT(sum.peak_force_y, 0.0);  // pressed 9 mm into the cube
  EXPECT_GE(sum.fragments, 1u);
  EXPECT_EQ(sum.csv_rows, 51u);      // tick 0, then every 10th
  ASSERT_FALSE(calls.empty());
  EXPECT_EQ(calls.back(), 500u);
  const std::string csv = read_text(dir + "/f.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 52);
  EXPECT_EQ(csv.rfind("time_s,tick,", 0), 0u);
  const std::string summary = read_text(dir + "/summary.json");
  EXPECT_NE(summary.find("\"ticks\": 500"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"fragments\""), std::string::npos);
}

TEST(Scene, NoToolNoMotionJustFalls) {
  ScenePtr s = parse(R"({"object": {"spacing": 0.006}, "duration": 0.05,
                          "simulation": {"features": {"ground": true, "energy": false}}})");
  tofu_scene_summary sum{};
  ASSERT_EQ(tofu_scene_run(s.get(), nullptr, &sum), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(sum.ticks, 50u);
  EXPECT_EQ(sum.peak_force_y, 0.0);
  EXPECT_EQ(sum.springs_cut, 0u);
  EXPECT_EQ(sum.fragments, 1u);
}

TEST(Scene, UnbuiltPartsSayUnsupportedBeforeRunning) {
  const bool hdf5 = hdf5_built();
  ScenePtr s = parse(R"({"object": {"spacing": 0.006}, "duration": 0.01,
                          "outputs": {"recording": "r.h5"}})");
  const std::string dir = work_dir("scene_unsupported");
  tofu_scene_run_def run = tofu_scene_run_def_default();
  run.output_directory = dir.c_str();
  tofu_scene_summary sum{};
  const tofu_status st = tofu_scene_run(s.get(), &run, &sum);
  if (hdf5) {
    EXPECT_EQ(st, TOFU_OK) << tofu_last_error();
    EXPECT_TRUE(std::filesystem::exists(dir + "/r.h5"));
  } else {
    EXPECT_EQ(st, TOFU_E_UNSUPPORTED);
    EXPECT_NE(std::string(tofu_last_error()).find("outputs.recording"), std::string::npos);
    EXPECT_EQ(sum.ticks, 0u);  // failed before the first tick
  }
  // Asked to, the run goes on without the part (tofu-run's default scene).
  run.skip_unsupported_outputs = 1;
  const std::string dir2 = work_dir("scene_unsupported_skipped");
  run.output_directory = dir2.c_str();
  ASSERT_EQ(tofu_scene_run(s.get(), &run, &sum), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(sum.ticks, 10u);
  EXPECT_EQ(sum.recording_skipped, hdf5 ? 0 : 1);
  EXPECT_EQ(std::filesystem::exists(dir2 + "/r.h5"), hdf5);
}

TEST(Scene, AllOutputsTogetherWithSixtyFramesPerSecond) {
  if (!hdf5_built() || !osmesa_built()) GTEST_SKIP() << "needs HDF5 and OSMesa";
  ScenePtr s = parse(R"({
    "object": {"spacing": 0.005},
    "tool": {"preset": "round"},
    "motion": {"type": "press", "start": [0, 0.031, 0], "speed": 0.02, "depth": 0.002},
    "outputs": {"summary": "summary.json", "force_csv": "f.csv", "recording": {"file": "r.h5", "rate": 100},
                "checkpoint": {"file": "ck.h5", "time": 0.05},
                "pictures": {"prefix": "movie/frame", "fps": 60, "width": 64, "height": 48, "last": true}}})");
  ASSERT_TRUE(s);
  const std::string dir = work_dir("scene_all_outputs");
  tofu_scene_run_def run = tofu_scene_run_def_default();
  run.output_directory = dir.c_str();
  tofu_scene_summary sum{};
  ASSERT_EQ(tofu_scene_run(s.get(), &run, &sum), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(sum.ticks, 100u);
  // 0.1 s at 60 frames/s: t = 0, 1/60, ..., 6/60 (the last tick is one of them).
  EXPECT_EQ(sum.pictures_written, 7u);
  for (int k = 0; k < 7; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/movie/frame_%04d.png", k);
    EXPECT_TRUE(std::filesystem::exists(dir + name)) << name;
  }
  EXPECT_EQ(sum.frames_recorded, 11u);
  EXPECT_TRUE(std::filesystem::exists(dir + "/r.h5.xmf"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/ck.h5"));
  const std::string summary = read_text(dir + "/summary.json");
  EXPECT_NE(summary.find("frame_0006.png"), std::string::npos);
}

#ifdef TOFU_TEST_SIMULATED_PLUGIN
TEST(Scene, DeviceMotionDrivesTheToolAndGetsTheForce) {
  const std::string json = std::string(R"({"object": {"spacing": 0.005}, "tool": {"preset": "round"},
    "motion": {"type": "device", "plugin": ")") + TOFU_TEST_SIMULATED_PLUGIN + R"(",
               "config": {"mode": "script", "press": {"start": [0, 0.031, 0], "speed": 0.02, "depth": 0.01}}},
    "duration": 0.6, "outputs": {"force_csv": {"file": "f.csv", "every": 100}}})";
  ScenePtr s = parse(json);
  ASSERT_TRUE(s);
  const std::string dir = work_dir("scene_device");
  tofu_scene_run_def run = tofu_scene_run_def_default();
  run.output_directory = dir.c_str();
  tofu_scene_summary sum{};
  ASSERT_EQ(tofu_scene_run(s.get(), &run, &sum), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(sum.ticks, 600u);
  EXPECT_GT(sum.peak_force_y, 0.0);
  const std::string csv = read_text(dir + "/f.csv");
  // The last row's tool height: the device pressed it 1 cm down.
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  double t, y;
  unsigned long long tick;
  double x;
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%llu,%lf,%lf", &t, &tick, &x, &y), 4) << last;
  EXPECT_NEAR(y, 0.021, 2e-4);
}

// A relative plugin path is the scene file's, not the working directory's
// (docs/scene-format.md): the scene in <dir> names ./sub/<plugin>, and is
// loaded from a working directory that has no sub/.
TEST(Scene, RelativePluginPathIsTakenFromTheSceneFilesFolder) {
  namespace fs = std::filesystem;
  const std::string dir = work_dir("scene_relative_plugin");
  fs::create_directories(dir + "/sub");
  const std::string plugin = dir + "/sub/libtofu_device_simulated.so";
  fs::copy_file(TOFU_TEST_SIMULATED_PLUGIN, plugin);
  fs::permissions(plugin, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
  const std::string scene_file = dir + "/scene.json";
  std::ofstream(scene_file) << R"({"object": {"spacing": 0.006}, "tool": {"preset": "round"},
    "motion": {"type": "device", "plugin": "./sub/libtofu_device_simulated.so",
               "config": {"mode": "script", "press": {"start": [0, 0.031, 0], "speed": 0.02, "depth": 0.01}}},
    "duration": 0.05})";
  ASSERT_FALSE(fs::exists("sub/libtofu_device_simulated.so"));  // not in the working directory
  tofu_scene* raw = nullptr;
  ASSERT_EQ(tofu_scene_load(scene_file.c_str(), &raw), TOFU_OK) << tofu_last_error();
  ScenePtr s(raw);
  tofu_scene_info info{};
  info.struct_size = sizeof info;
  ASSERT_EQ(tofu_scene_get_info(s.get(), &info), TOFU_OK);
  ASSERT_NE(info.device_plugin, nullptr);
  EXPECT_EQ(fs::path(info.device_plugin), fs::absolute(plugin).lexically_normal());
  tofu_scene_summary sum{};
  EXPECT_EQ(tofu_scene_run(s.get(), nullptr, &sum), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(sum.ticks, 50u);
}

#ifdef TOFU_TEST_ECHO_PLUGIN
// A device that never gives a good pose (every read NaN): the tool stays at
// the scene's tool.position, above the cube, as the runner leaves it; it is
// never put at (0, 0, 0), inside the object.
TEST(Scene, DeviceWithoutAGoodPoseLeavesTheToolWhereTheSceneHasIt) {
  const std::string json = std::string(R"({"object": {"spacing": 0.006},
    "tool": {"preset": "round", "position": [0, 0.05, 0]},
    "motion": {"type": "device", "plugin": ")") + TOFU_TEST_ECHO_PLUGIN + R"(",
               "config": {"nan_pose_after": 0}},
    "duration": 0.05, "outputs": {"force_csv": {"file": "f.csv", "every": 1}}})";
  ScenePtr s = parse(json);
  ASSERT_TRUE(s);
  const std::string dir = work_dir("scene_device_no_pose");
  tofu_scene_run_def run = tofu_scene_run_def_default();
  run.output_directory = dir.c_str();
  tofu_scene_summary sum{};
  ASSERT_EQ(tofu_scene_run(s.get(), &run, &sum), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(sum.ticks, 50u);
  std::istringstream csv(read_text(dir + "/f.csv"));
  std::string line;
  std::getline(csv, line);  // header
  int rows = 0;
  while (std::getline(csv, line)) {
    double t, x, y, z;
    unsigned long long tick;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%llu,%lf,%lf,%lf", &t, &tick, &x, &y, &z), 5) << line;
    EXPECT_EQ(x, 0.0) << line;
    EXPECT_EQ(y, 0.05) << line;
    EXPECT_EQ(z, 0.0) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 51);
  EXPECT_EQ(sum.springs_cut, 0u);
}
#endif

TEST(Scene, MissingPluginIsAPluginError) {
  ScenePtr s = parse(R"({"tool": {}, "motion": {"type": "device", "plugin": "/nonexistent/libtofu_device_x.so"},
                          "duration": 0.01, "object": {"spacing": 0.006}})");
  tofu_scene_summary sum{};
  EXPECT_EQ(tofu_scene_run(s.get(), nullptr, &sum), TOFU_E_PLUGIN);
  EXPECT_NE(std::string(tofu_last_error()).find("motion.plugin"), std::string::npos) << tofu_last_error();
}
#endif

#else  // !TOFU_TEST_HAVE_SCENE

TEST(Scene, UnsupportedWithoutJson) {
  tofu_scene* s = nullptr;
  EXPECT_EQ(tofu_scene_parse("{}", nullptr, &s), TOFU_E_UNSUPPORTED);
  EXPECT_NE(std::string(tofu_last_error()).find("nlohmann"), std::string::npos);
}

#endif

}  // namespace
