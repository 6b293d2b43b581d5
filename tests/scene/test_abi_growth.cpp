// The ABI's growth rules (core/abi.h) at every entry point of tofu.h,
// tofu_io.h and tofu_scene.h that takes a def or writes an output struct,
// each called as an older caller would, with a deliberately smaller struct:
//  - a def is read as the defaults, then the caller's first struct_size
//    bytes: a field past them is set to a value that would be refused, and
//    the call must succeed with the default instead;
//  - an output is written to at most the caller's struct_size bytes (the
//    bytes past them stay as they were), the same bytes a full-size caller
//    gets, and struct_size then says how many were written.
// (The device and renderer entry points: tests/device/test_abi.cpp,
// Render.ASmallerDefGetsTheDefaultsPastItsSize.)
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "../support/scene_test_helpers.h"

namespace {

using namespace scene_test;

constexpr unsigned char kUntouched = 0xAB;

// An output call into a buffer of the caller's `size`, compared with a
// full-size caller's bytes.
template <class T>
void expect_prefix_written(const char* what, size_t size, const std::function<tofu_status(T*)>& call) {
  SCOPED_TRACE(what);
  alignas(16) unsigned char full[sizeof(T) + 32], part[sizeof(T) + 32];
  std::memset(full, kUntouched, sizeof full);
  std::memset(part, kUntouched, sizeof part);
  const uint32_t whole = sizeof(T), smaller = uint32_t(size);
  std::memcpy(full, &whole, 4);
  std::memcpy(part, &smaller, 4);
  ASSERT_EQ(call(reinterpret_cast<T*>(full)), TOFU_OK) << tofu_last_error();
  ASSERT_EQ(call(reinterpret_cast<T*>(part)), TOFU_OK) << tofu_last_error();
  uint32_t written = 0;
  std::memcpy(&written, part, 4);
  EXPECT_EQ(written, smaller);
  EXPECT_EQ(std::memcmp(part + 4, full + 4, size - 4), 0) << "the prefix differs from a full-size caller's";
  for (size_t i = size; i < sizeof part; ++i) ASSERT_EQ(part[i], kUntouched) << "byte " << i << " written";
  // Under 4 bytes there is no room for struct_size: refused.
  std::memset(part, kUntouched, sizeof part);
  const uint32_t tiny = 2;
  std::memcpy(part, &tiny, 4);
  EXPECT_EQ(call(reinterpret_cast<T*>(part)), TOFU_E_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(tofu_last_error(), "struct_size"), nullptr) << tofu_last_error();
}

// A def of the caller's `size` whose bytes past it hold what `spoil` puts
// there (a refused value): the call must take the defaults instead.
template <class T>
T smaller_def(T def, size_t size, const std::function<void(T&)>& spoil) {
  spoil(def);
  def.struct_size = uint32_t(size);
  return def;
}

TEST(AbiGrowth, ASmallerDefGetsTheDefaultsPastItsSize) {
  // tofu_mesh_build: min_tet_quality past the caller's size (5 is refused).
  const tofu_mesh_def mesh_def = smaller_def<tofu_mesh_def>(
      tofu_mesh_def_default(), offsetof(tofu_mesh_def, min_tet_quality), [](tofu_mesh_def& d) {
        d.spacing = 0.006;
        d.min_tet_quality = 5;
      });
  tofu_mesh* raw_mesh = nullptr;
  ASSERT_EQ(tofu_mesh_build(&mesh_def, &raw_mesh), TOFU_OK) << tofu_last_error();
  MeshPtr mesh(raw_mesh);
  tofu_mesh_def full_def = tofu_mesh_def_default();
  full_def.spacing = 0.006;
  MeshPtr same = [&] {
    tofu_mesh* m = nullptr;
    EXPECT_EQ(tofu_mesh_build(&full_def, &m), TOFU_OK);
    return MeshPtr(m);
  }();
  tofu_mesh_info a{}, b{};
  a.struct_size = b.struct_size = sizeof a;
  tofu_mesh_get_info(mesh.get(), &a);
  tofu_mesh_get_info(same.get(), &b);
  EXPECT_EQ(a.node_count, b.node_count);
  EXPECT_EQ(a.tet_count, b.tet_count);

  // tofu_mesh_build_from_file: the same def.
  const std::string dir = work_dir("abi_growth");
  const std::string obj = dir + "/cube.obj";
  std::filesystem::copy_file(std::string(TOFU_TEST_SCENES_DIR) + "/../../tests/data/cube.obj", obj,
                             std::filesystem::copy_options::overwrite_existing);
  ASSERT_EQ(tofu_mesh_build_from_file(obj.c_str(), &mesh_def, &raw_mesh), TOFU_OK) << tofu_last_error();
  tofu_mesh_destroy(raw_mesh);

  // tofu_world_create: threads past the size (1000 is refused).
  const tofu_world_def world_def = smaller_def<tofu_world_def>(
      tofu_world_def_default(), offsetof(tofu_world_def, threads), [](tofu_world_def& d) { d.threads = 1000; });
  tofu_world* raw_world = nullptr;
  ASSERT_EQ(tofu_world_create(mesh.get(), &world_def, &raw_world), TOFU_OK) << tofu_last_error();
  WorldPtr w(raw_world);
  tofu_world_def got{};
  got.struct_size = sizeof got;
  ASSERT_EQ(tofu_world_get_def(w.get(), &got), TOFU_OK);
  EXPECT_EQ(got.threads, tofu_world_def_default().threads);
  EXPECT_EQ(got.struct_size, sizeof got);

  // tofu_world_set_tool: the length past the size (-1 is refused): the round stick's.
  const tofu_tool_def tool = smaller_def<tofu_tool_def>(tofu_tool_round_stick(), offsetof(tofu_tool_def, length),
                                                        [](tofu_tool_def& d) { d.length = -1; });
  EXPECT_EQ(tofu_world_set_tool(w.get(), &tool), TOFU_OK) << tofu_last_error();

  if (hdf5_built()) {  // tofu_recording_create: write_xdmf past the size: the default, 1
    const tofu_recording_def rec_def = smaller_def<tofu_recording_def>(
        tofu_recording_def_default(), offsetof(tofu_recording_def, write_xdmf),
        [](tofu_recording_def& d) { d.write_xdmf = 0; });
    tofu_recording* rec = nullptr;
    const std::string path = dir + "/r.h5";
    ASSERT_EQ(tofu_recording_create(path.c_str(), w.get(), &rec_def, &rec), TOFU_OK) << tofu_last_error();
    ASSERT_EQ(tofu_recording_close(rec), TOFU_OK);
    EXPECT_TRUE(std::filesystem::exists(path + ".xmf"));
  }

  if (tofu_scene_parse("{}", nullptr, nullptr) != TOFU_E_UNSUPPORTED) {  // tofu_scene_run: cancel past the size
    int stop = 1;
    const tofu_scene_run_def run = smaller_def<tofu_scene_run_def>(
        tofu_scene_run_def_default(), offsetof(tofu_scene_run_def, cancel),
        [&](tofu_scene_run_def& d) { d.cancel = &stop; });
    tofu_scene* s = nullptr;
    ASSERT_EQ(tofu_scene_parse(R"({"object": {"spacing": 0.006}, "duration": 0.003})", nullptr, &s), TOFU_OK)
        << tofu_last_error();
    tofu_scene_summary sum{};
    sum.struct_size = sizeof sum;
    EXPECT_EQ(tofu_scene_run(s, &run, &sum), TOFU_OK) << tofu_last_error();
    EXPECT_EQ(sum.ticks, 3u);  // not cancelled: the default cancel is NULL
    EXPECT_EQ(sum.cancelled, 0);
    // on_tick, world, ticks and no_outputs past the size: none, the run's own world, the scene's ticks.
    const tofu_scene_run_def older = smaller_def<tofu_scene_run_def>(
        tofu_scene_run_def_default(), offsetof(tofu_scene_run_def, on_tick), [](tofu_scene_run_def& d) {
          d.on_tick = [](void*, tofu_world*, const tofu_step_report*) { return TOFU_E_INTERNAL; };
          d.ticks = 1;
        });
    EXPECT_EQ(tofu_scene_run(s, &older, &sum), TOFU_OK) << tofu_last_error();
    EXPECT_EQ(sum.ticks, 3u);
    tofu_scene_destroy(s);
  }
}

// A caller built before tofu_world_def.guard (its def ends at threads) gets
// the guard on, as it had then; a caller's 0 past its size is not read.
TEST(AbiGrowth, ADefOlderThanTheGuardGetsTheGuardOn) {
  MeshPtr mesh = [] {
    tofu_mesh_def d = tofu_mesh_def_default();
    d.spacing = 0.006;
    tofu_mesh* m = nullptr;
    EXPECT_EQ(tofu_mesh_build(&d, &m), TOFU_OK) << tofu_last_error();
    return MeshPtr(m);
  }();
  const tofu_world_def older = smaller_def<tofu_world_def>(
      tofu_world_def_paper(), offsetof(tofu_world_def, guard), [](tofu_world_def& d) { d.guard = 0; });
  tofu_world* raw = nullptr;
  ASSERT_EQ(tofu_world_create(mesh.get(), &older, &raw), TOFU_OK) << tofu_last_error();
  WorldPtr w(raw);
  tofu_world_def got{};
  got.struct_size = sizeof got;
  ASSERT_EQ(tofu_world_get_def(w.get(), &got), TOFU_OK);
  EXPECT_EQ(got.guard, 1u);
  EXPECT_EQ(tofu_world_def_default().guard, 1u);
  EXPECT_EQ(tofu_world_def_paper().guard, 1u);
}

TEST(AbiGrowth, AnOutputIsWrittenToAtMostTheCallersSize) {
  MeshPtr mesh = cube(0.006);
  WorldPtr w = world(mesh.get());
  ASSERT_EQ(tofu_world_step(w.get(), 3), TOFU_OK);
  const tofu_mesh* m = mesh.get();
  tofu_world* wp = w.get();
  expect_prefix_written<tofu_mesh_info>("tofu_mesh_get_info", offsetof(tofu_mesh_info, volume),
                                        [&](tofu_mesh_info* o) { return tofu_mesh_get_info(m, o); });
  expect_prefix_written<tofu_step_report>("tofu_world_get_report", offsetof(tofu_step_report, potential_energy),
                                          [&](tofu_step_report* o) { return tofu_world_get_report(wp, o); });
  expect_prefix_written<tofu_world_def>("tofu_world_get_def", offsetof(tofu_world_def, threads),
                                        [&](tofu_world_def* o) { return tofu_world_get_def(wp, o); });
  expect_prefix_written<tofu_tet_stats>("tofu_world_get_tet_stats", offsetof(tofu_tet_stats, intact_volume_ratio),
                                        [&](tofu_tet_stats* o) { return tofu_world_get_tet_stats(wp, o); });
  expect_prefix_written<tofu_surface>("tofu_world_surface", offsetof(tofu_surface, fracture_triangle_count),
                                      [&](tofu_surface* o) { return tofu_world_surface(wp, o); });

  if (hdf5_built()) {
    const std::string path = work_dir("abi_growth_out") + "/r.h5";
    tofu_recording_def d = tofu_recording_def_default();
    d.write_xdmf = 0;
    tofu_recording* rec = nullptr;
    ASSERT_EQ(tofu_recording_create(path.c_str(), wp, &d, &rec), TOFU_OK) << tofu_last_error();
    ASSERT_EQ(tofu_recording_add_frame(rec, wp, 1, nullptr), TOFU_OK);
    ASSERT_EQ(tofu_recording_close(rec), TOFU_OK);
    tofu_recording_reader* r = nullptr;
    ASSERT_EQ(tofu_recording_open(path.c_str(), &r), TOFU_OK) << tofu_last_error();
    expect_prefix_written<tofu_recording_info>(
        "tofu_recording_get_info", offsetof(tofu_recording_info, frames_in_file),
        [&](tofu_recording_info* o) { return tofu_recording_get_info(r, o); });
    // In and out: an older frame without spring_alive gets the positions it
    // asks for, and nothing past its size.
    std::vector<double> x(3 * tofu_world_node_count(wp));
    expect_prefix_written<tofu_recording_frame>("tofu_recording_read_frame",
                                                offsetof(tofu_recording_frame, spring_alive),
                                                [&](tofu_recording_frame* o) {
                                                  double* into = x.data();
                                                  std::memcpy(reinterpret_cast<unsigned char*>(o) +
                                                                  offsetof(tofu_recording_frame, positions),
                                                              &into, sizeof into);
                                                  if (o->struct_size == sizeof *o) o->spring_alive = nullptr;
                                                  return tofu_recording_read_frame(r, 0, o);
                                                });
    EXPECT_EQ(0, std::memcmp(x.data(), tofu_world_positions(wp), x.size() * sizeof(double)));
    tofu_recording_reader_close(r);
  }

  if (tofu_scene_parse("{}", nullptr, nullptr) != TOFU_E_UNSUPPORTED) {
    tofu_scene* s = nullptr;
    ASSERT_EQ(tofu_scene_parse(R"({"object": {"spacing": 0.006}, "duration": 0.002})", nullptr, &s), TOFU_OK)
        << tofu_last_error();
    expect_prefix_written<tofu_scene_info>("tofu_scene_get_info", offsetof(tofu_scene_info, has_checkpoint),
                                           [&](tofu_scene_info* o) { return tofu_scene_get_info(s, o); });
    const tofu_scene_run_def run = tofu_scene_run_def_default();
    expect_prefix_written<tofu_scene_summary>(
        "tofu_scene_run", offsetof(tofu_scene_summary, movie_frames), [&](tofu_scene_summary* o) {
          const tofu_status st = tofu_scene_run(s, &run, o);
          if (st == TOFU_OK) {  // the wall time differs run to run: the rest must not
            const double zero = 0;
            if (o->struct_size > offsetof(tofu_scene_summary, ticks_per_second)) {
              std::memcpy(reinterpret_cast<unsigned char*>(o) + offsetof(tofu_scene_summary, wall_seconds), &zero, 8);
              std::memcpy(reinterpret_cast<unsigned char*>(o) + offsetof(tofu_scene_summary, ticks_per_second),
                          &zero, 8);
            }
          }
          return st;
        });
    tofu_scene_destroy(s);
  }
}

}  // namespace
