// The one scene loop: tofu_scene_run's on_tick, a run on the caller's world
// (tofu_scene_build_mesh + tofu_scene_create_world), ticks and no_outputs.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "../support/scene_test_helpers.h"

namespace {

using namespace scene_test;

// A short press that cuts (the paper model at a low stretch limit).
const char kPress[] = R"({
  "object": {"spacing": 0.006},
  "material": {"model": "paper", "stretch_limit": 1.1},
  "tool": {"preset": "round"},
  "motion": {"type": "press", "start": [0, 0.031, 0], "speed": 0.05, "depth": 0.02}})";

ScenePtr parse(const std::string& json) {
  tofu_scene* s = nullptr;
  EXPECT_EQ(tofu_scene_parse(json.c_str(), nullptr, &s), TOFU_OK) << tofu_last_error();
  return ScenePtr(s);
}

bool scene_built() { return tofu_scene_parse("{}", nullptr, nullptr) != TOFU_E_UNSUPPORTED; }

// What on_tick saw: every report, and the world's positions after the last.
struct Seen {
  std::vector<tofu_step_report> reports;
  std::vector<double> positions;
  uint64_t stop_at = 0;  // 0: never stop
  tofu_status stop_with = TOFU_E_CANCELLED;
};

tofu_status remember(void* user, tofu_world* w, const tofu_step_report* r) {
  auto* seen = static_cast<Seen*>(user);
  seen->reports.push_back(*r);
  const double* x = tofu_world_positions(w);
  seen->positions.assign(x, x + 3 * tofu_world_node_count(w));
  return seen->reports.size() == seen->stop_at ? seen->stop_with : TOFU_OK;
}

// A run def whose on_tick keeps what it sees in `seen`.
tofu_scene_run_def seen_by(Seen& seen) {
  tofu_scene_run_def run = tofu_scene_run_def_default();
  run.on_tick = remember;
  run.user = &seen;
  return run;
}

tofu_scene_summary summary() {
  tofu_scene_summary s{};
  s.struct_size = sizeof s;
  return s;
}

TEST(SceneLoop, OnTickSeesEveryTickWithItsReport) {
  if (!scene_built()) GTEST_SKIP() << "scenes not built";
  ScenePtr s = parse(kPress);
  Seen seen;
  const tofu_scene_run_def run = seen_by(seen);
  tofu_scene_summary sum = summary();
  ASSERT_EQ(tofu_scene_run(s.get(), &run, &sum), TOFU_OK) << tofu_last_error();
  ASSERT_EQ(seen.reports.size(), 400u);  // 2 cm at 5 cm/s, 1 ms ticks
  EXPECT_EQ(sum.ticks, 400u);
  size_t cut = 0;
  double peak_y = 0;
  for (size_t k = 0; k < seen.reports.size(); ++k) {
    EXPECT_EQ(seen.reports[k].tick, k + 1);
    cut += seen.reports[k].springs_cut_last_tick;
    peak_y = std::max(peak_y, seen.reports[k].tool_force_filtered[1]);
  }
  EXPECT_GT(cut, 0u);
  EXPECT_EQ(cut, sum.springs_cut);
  EXPECT_EQ(peak_y, sum.peak_force_y);
  EXPECT_EQ(0, std::memcmp(seen.reports.back().tool_force_filtered, sum.final_force, sizeof sum.final_force));
}

TEST(SceneLoop, OnTickStopsTheRunWithItsStatusAndTheOutputsAreWritten) {
  if (!scene_built()) GTEST_SKIP() << "scenes not built";
  ScenePtr s = parse(std::string(kPress, sizeof kPress - 2) +
                     R"(, "outputs": {"summary": "summary.json", "force_csv": {"file": "f.csv", "every": 100}}})");
  const std::string dir = work_dir("scene_loop_stop");
  Seen seen;
  seen.stop_at = 7;
  tofu_scene_run_def run = seen_by(seen);
  run.output_directory = dir.c_str();
  tofu_scene_summary sum = summary();
  EXPECT_EQ(tofu_scene_run(s.get(), &run, &sum), TOFU_E_CANCELLED);
  EXPECT_NE(std::string(tofu_last_error()).find("stopped by on_tick at tick 7"), std::string::npos)
      << tofu_last_error();
  EXPECT_EQ(seen.reports.size(), 7u);
  EXPECT_EQ(sum.ticks, 7u);
  EXPECT_EQ(sum.cancelled, 0);  // the cancel flag did not stop it
  EXPECT_EQ(sum.csv_rows, 2u);  // tick 0 and the last tick
  EXPECT_NE(read_text(dir + "/summary.json").find("\"ticks\": 7"), std::string::npos);
}

TEST(SceneLoop, TheCallersWorldFromCreateWorldTicksAsTheRunsOwn) {
  if (!scene_built()) GTEST_SKIP() << "scenes not built";
  ScenePtr s = parse(kPress);
  Seen own;
  tofu_scene_run_def run = seen_by(own);
  tofu_scene_summary own_sum = summary();
  ASSERT_EQ(tofu_scene_run(s.get(), &run, &own_sum), TOFU_OK) << tofu_last_error();

  tofu_mesh* m = nullptr;
  ASSERT_EQ(tofu_scene_build_mesh(s.get(), &m), TOFU_OK) << tofu_last_error();
  MeshPtr mesh(m);
  tofu_world* w = nullptr;
  ASSERT_EQ(tofu_scene_create_world(s.get(), mesh.get(), &w), TOFU_OK) << tofu_last_error();
  WorldPtr world(w);
  double p[3], q[4];
  ASSERT_EQ(tofu_world_get_tool_pose(w, p, q), TOFU_OK);
  EXPECT_EQ(p[1], 0.031);  // the press's start
  EXPECT_EQ(q[0], 1.0);

  // In two runs of 150 and 250 ticks: the second goes on where the first stopped.
  Seen mine;
  run.user = &mine;
  run.world = w;
  run.no_outputs = 1;
  run.ticks = 150;
  tofu_scene_summary first = summary(), second = summary();
  ASSERT_EQ(tofu_scene_run(s.get(), &run, &first), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(first.ticks, 150u);
  run.ticks = 250;
  ASSERT_EQ(tofu_scene_run(s.get(), &run, &second), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(second.ticks, 250u);
  EXPECT_EQ(second.sim_time, own_sum.sim_time);
  ASSERT_EQ(mine.reports.size(), own.reports.size());
  EXPECT_EQ(mine.reports.back().tick, 400u);
  ASSERT_EQ(mine.positions.size(), own.positions.size());
  EXPECT_EQ(0, std::memcmp(mine.positions.data(), own.positions.data(), own.positions.size() * sizeof(double)));
  EXPECT_EQ(first.springs_cut + second.springs_cut, own_sum.springs_cut);
  EXPECT_EQ(0, std::memcmp(second.final_force, own_sum.final_force, sizeof own_sum.final_force));
  EXPECT_EQ(second.fragments, own_sum.fragments);
}

TEST(SceneLoop, NoOutputsWritesNoFile) {
  if (!scene_built()) GTEST_SKIP() << "scenes not built";
  ScenePtr s = parse(R"({"object": {"spacing": 0.006}, "duration": 0.01,
      "outputs": {"summary": "summary.json", "force_csv": "f.csv", "checkpoint": "c.h5"}})");
  const std::string dir = work_dir("scene_loop_no_outputs");
  tofu_scene_run_def run = tofu_scene_run_def_default();
  run.output_directory = dir.c_str();
  run.no_outputs = 1;
  tofu_scene_summary sum = summary();
  ASSERT_EQ(tofu_scene_run(s.get(), &run, &sum), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(sum.ticks, 10u);
  EXPECT_EQ(sum.csv_rows, 0u);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(SceneLoop, CreateWorldPlacesTheToolAtToolPositionWithoutMotion) {
  if (!scene_built()) GTEST_SKIP() << "scenes not built";
  ScenePtr s = parse(R"({"object": {"spacing": 0.006}, "duration": 0.01,
      "tool": {"preset": "round", "position": [0.002, 0.04, -0.001]}, "motion": {"type": "none"}})");
  tofu_mesh* m = nullptr;
  ASSERT_EQ(tofu_scene_build_mesh(s.get(), &m), TOFU_OK) << tofu_last_error();
  MeshPtr mesh(m);
  tofu_world* w = nullptr;
  ASSERT_EQ(tofu_scene_create_world(s.get(), mesh.get(), &w), TOFU_OK) << tofu_last_error();
  WorldPtr world(w);
  double p[3];
  ASSERT_EQ(tofu_world_get_tool_pose(w, p, nullptr), TOFU_OK);
  EXPECT_EQ(p[0], 0.002);
  EXPECT_EQ(p[1], 0.04);
  EXPECT_EQ(p[2], -0.001);
}

TEST(SceneLoop, BadArgumentsAreRefusedWithASentence) {
  if (!scene_built()) GTEST_SKIP() << "scenes not built";
  ScenePtr s = parse(kPress);
  tofu_world* w = reinterpret_cast<tofu_world*>(1);
  EXPECT_EQ(tofu_scene_create_world(s.get(), nullptr, &w), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(w, nullptr);
  EXPECT_NE(std::string(tofu_last_error()).find("mesh is NULL"), std::string::npos) << tofu_last_error();
  EXPECT_EQ(tofu_scene_create_world(nullptr, nullptr, &w), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_scene_create_world(s.get(), nullptr, nullptr), TOFU_E_INVALID_ARGUMENT);
  tofu_mesh* m = reinterpret_cast<tofu_mesh*>(1);
  EXPECT_EQ(tofu_scene_build_mesh(nullptr, &m), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(m, nullptr);
  EXPECT_EQ(tofu_scene_build_mesh(s.get(), nullptr), TOFU_E_INVALID_ARGUMENT);
}

}  // namespace
