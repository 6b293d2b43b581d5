// HDF5 recordings read back through the C API, a killed writer's file,
// checkpoints that resume bit for bit, and bad files that never crash.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>

#include "../support/scene_test_helpers.h"

#ifdef TOFU_TEST_HAVE_HDF5
#include <hdf5.h>
#endif

namespace {

using namespace scene_test;

#ifdef TOFU_TEST_HAVE_HDF5

using ReaderPtr = tofu::RecordingReader;

ReaderPtr open_reader(const std::string& path) {
  tofu_recording_reader* r = nullptr;
  EXPECT_EQ(tofu_recording_open(path.c_str(), &r), TOFU_OK) << tofu_last_error();
  return ReaderPtr(r);
}

TEST(Recording, FramesAtTheRateReadBackExactly) {
  MeshPtr mesh = cube(0.005);
  WorldPtr w = world(mesh.get());
  const tofu_tool_def stick = tofu_tool_round_stick();
  ASSERT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
  const std::string dir = work_dir("recording_rate");
  const std::string path = dir + "/r.h5";
  tofu_recording_def d = tofu_recording_def_default();
  d.rate = 100;  // every 10th tick
  d.compression = 6;
  tofu_recording* rec = nullptr;
  ASSERT_EQ(tofu_recording_create(path.c_str(), w.get(), &d, &rec), TOFU_OK) << tofu_last_error();
  const size_t n = tofu_world_node_count(w.get());
  tofu_mesh_info info{};
  tofu_mesh_get_info(mesh.get(), &info);
  std::vector<std::vector<double>> kept_positions;
  std::vector<tofu_step_report> kept_reports;
  int written = 0;
  const double start[3] = {0, 0.031, 0};
  ASSERT_EQ(tofu_world_set_tool_pose(w.get(), start, nullptr), TOFU_OK);
  ASSERT_EQ(tofu_recording_add_frame(rec, w.get(), 0, &written), TOFU_OK);
  EXPECT_EQ(written, 1);  // the first call always writes
  kept_positions.emplace_back(tofu_world_positions(w.get()), tofu_world_positions(w.get()) + 3 * n);
  kept_reports.push_back({});
  tofu_world_get_report(w.get(), &kept_reports.back());
  for (uint32_t t = 0; t < 300; ++t) {
    press(w.get(), t, t + 1, 0.02);
    ASSERT_EQ(tofu_recording_add_frame(rec, w.get(), 0, &written), TOFU_OK) << tofu_last_error();
    if (written) {
      kept_positions.emplace_back(tofu_world_positions(w.get()), tofu_world_positions(w.get()) + 3 * n);
      kept_reports.push_back({});
      tofu_world_get_report(w.get(), &kept_reports.back());
    }
  }
  EXPECT_EQ(tofu_recording_frame_count(rec), 31u);  // t = 0, 0.01, ..., 0.30
  ASSERT_EQ(tofu_recording_close(rec), TOFU_OK) << tofu_last_error();
  EXPECT_TRUE(std::filesystem::exists(path + ".xmf"));
  EXPECT_NE(read_text(path + ".xmf").find("r.h5:/xdmf/positions/000030"), std::string::npos);

  ReaderPtr r = open_reader(path);
  ASSERT_TRUE(r);
  tofu_recording_info ri{};
  ASSERT_EQ(tofu_recording_get_info(r.get(), &ri), TOFU_OK);
  EXPECT_EQ(ri.node_count, n);
  EXPECT_EQ(ri.spring_count, info.spring_count);
  EXPECT_EQ(ri.tet_count, info.tet_count);
  EXPECT_EQ(ri.frame_count, 31u);
  EXPECT_EQ(ri.library_version, tofu_version());
  EXPECT_DOUBLE_EQ(ri.rate, 100);
  EXPECT_DOUBLE_EQ(ri.time_step, 0.001);
  std::vector<double> rest(3 * n);
  std::vector<uint32_t> springs(2 * info.spring_count), tets(4 * info.tet_count);
  std::vector<uint8_t> flags(n);
  ASSERT_EQ(tofu_recording_read_mesh(r.get(), rest.data(), springs.data(), tets.data(), flags.data()), TOFU_OK);
  EXPECT_EQ(0, std::memcmp(rest.data(), tofu_mesh_rest_positions(mesh.get()), rest.size() * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(tets.data(), tofu_mesh_tets(mesh.get()), tets.size() * sizeof(uint32_t)));
  std::vector<double> x(3 * n);
  std::vector<uint8_t> alive(info.spring_count);
  for (uint64_t k = 0; k < ri.frame_count; ++k) {
    tofu_recording_frame f{};
    f.struct_size = sizeof f;
    f.positions = x.data();
    f.spring_alive = alive.data();
    ASSERT_EQ(tofu_recording_read_frame(r.get(), k, &f), TOFU_OK) << tofu_last_error();
    EXPECT_EQ(f.time, kept_reports[k].time);
    EXPECT_EQ(f.tick, kept_reports[k].tick);
    EXPECT_EQ(0, std::memcmp(x.data(), kept_positions[k].data(), x.size() * sizeof(double))) << k;
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(f.force[i], kept_reports[k].tool_force[i]);
      EXPECT_EQ(f.force_filtered[i], kept_reports[k].tool_force_filtered[i]);
    }
    EXPECT_DOUBLE_EQ(f.tool_orientation[0], 1.0);
  }
  tofu_recording_frame f{};
  f.struct_size = sizeof f;
  EXPECT_EQ(tofu_recording_read_frame(r.get(), 31, &f), TOFU_E_INVALID_ARGUMENT);
}

TEST(Recording, KilledWriterLeavesTheFlushedFrames) {
  MeshPtr mesh = cube(0.006);
  const std::string dir = work_dir("recording_killed");
  const std::string path = dir + "/killed.h5";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the writer: 25 frames, flushed every 10, then killed
    WorldPtr w = world(mesh.get());
    tofu_recording_def d = tofu_recording_def_default();
    d.rate = 0;
    d.flush_every = 10;
    tofu_recording* rec = nullptr;
    if (tofu_recording_create(path.c_str(), w.get(), &d, &rec) != TOFU_OK) _exit(2);
    for (int k = 0; k < 25; ++k) {
      tofu_world_step(w.get(), 1);
      if (tofu_recording_add_frame(rec, w.get(), 0, nullptr) != TOFU_OK) _exit(3);
    }
    _exit(0);  // no close, no flush: as if killed
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  ReaderPtr r = open_reader(path);
  ASSERT_TRUE(r);
  tofu_recording_info ri{};
  tofu_recording_get_info(r.get(), &ri);
  EXPECT_GE(ri.frame_count, 20u);
  EXPECT_LE(ri.frame_count, 25u);
  std::vector<double> x(3 * ri.node_count);
  for (uint64_t k = 0; k < ri.frame_count; ++k) {
    tofu_recording_frame f{};
    f.struct_size = sizeof f;
    f.positions = x.data();
    ASSERT_EQ(tofu_recording_read_frame(r.get(), k, &f), TOFU_OK) << tofu_last_error();
    EXPECT_EQ(f.tick, k + 1);
  }
}

TEST(Recording, BadArguments) {
  MeshPtr mesh = cube(0.006);
  WorldPtr w = world(mesh.get());
  tofu_recording* rec = nullptr;
  EXPECT_EQ(tofu_recording_create(nullptr, w.get(), nullptr, &rec), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_recording_create("/nonexistent/dir/r.h5", w.get(), nullptr, &rec), TOFU_E_IO);
  EXPECT_NE(std::string(tofu_last_error()).find("/nonexistent/dir/r.h5"), std::string::npos);
  tofu_recording_def d = tofu_recording_def_default();
  d.rate = -1;
  EXPECT_EQ(tofu_recording_create("/tmp/x.h5", w.get(), &d, &rec), TOFU_E_INVALID_ARGUMENT);
  d = tofu_recording_def_default();
  d.compression = 10;
  EXPECT_EQ(tofu_recording_create("/tmp/x.h5", w.get(), &d, &rec), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_recording_add_frame(nullptr, w.get(), 0, nullptr), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_recording_close(nullptr), TOFU_OK);
}

// ------------------------------------------------------------ bad files

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(Recording, BadFilesAreErrorsNotCrashes) {
  const std::string dir = work_dir("recording_bad");
  tofu_recording_reader* r = nullptr;
  EXPECT_EQ(tofu_recording_open((dir + "/missing.h5").c_str(), &r), TOFU_E_IO);
  write_file(dir + "/text.h5", "this is not HDF5\n");
  EXPECT_EQ(tofu_recording_open((dir + "/text.h5").c_str(), &r), TOFU_E_PARSE);
  EXPECT_NE(std::string(tofu_last_error()).find("not an HDF5 file"), std::string::npos);

  // A good recording, then damaged copies of it.
  MeshPtr mesh = cube(0.006);
  WorldPtr w = world(mesh.get());
  const std::string good = dir + "/good.h5";
  tofu_recording* rec = nullptr;
  tofu_recording_def d = tofu_recording_def_default();
  d.rate = 0;
  d.compression = 0;
  ASSERT_EQ(tofu_recording_create(good.c_str(), w.get(), &d, &rec), TOFU_OK);
  for (int k = 0; k < 5; ++k) {
    tofu_world_step(w.get(), 1);
    tofu_recording_add_frame(rec, w.get(), 0, nullptr);
  }
  ASSERT_EQ(tofu_recording_close(rec), TOFU_OK);
  const std::string bytes = read_text(good);
  for (double cut : {0.9, 0.5, 0.1, 0.01}) {
    const std::string p = dir + "/truncated.h5";
    write_file(p, bytes.substr(0, size_t(double(bytes.size()) * cut)));
    const tofu_status st = tofu_recording_open(p.c_str(), &r);
    if (st == TOFU_OK) {  // the header survived: reading the frames must fail cleanly
      tofu_recording_info ri{};
      tofu_recording_get_info(r, &ri);
      std::vector<double> x(3 * ri.node_count);
      bool failed = false;
      for (uint64_t k = 0; k < ri.frame_count; ++k) {
        tofu_recording_frame f{};
        f.struct_size = sizeof f;
        f.positions = x.data();
        const tofu_status fs = tofu_recording_read_frame(r, k, &f);
        if (fs != TOFU_OK) {
          EXPECT_TRUE(fs == TOFU_E_IO || fs == TOFU_E_PARSE) << tofu_status_string(fs);
          failed = true;
        }
      }
      (void)failed;
      tofu_recording_reader_close(r);
    } else {
      EXPECT_TRUE(st == TOFU_E_IO || st == TOFU_E_PARSE) << cut << ": " << tofu_status_string(st);
      EXPECT_STRNE(tofu_last_error(), "");
    }
  }
  // Wrong layout: an HDF5 file with the format tag but positions of the wrong shape.
  const std::string wrong = dir + "/wrong_shape.h5";
  {
    hid_t f = H5Fcreate(wrong.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 15);
    hid_t a = H5Acreate2(f, "tofu_format", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, "tofu-recording");
    H5Aclose(a);
    const uint32_t one = 1;
    a = H5Acreate2(f, "format_version", H5T_STD_U32LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_UINT32, &one);
    H5Aclose(a);
    for (const char* name : {"library_version"}) {
      a = H5Acreate2(f, name, H5T_STD_U32LE, sp, H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(a, H5T_NATIVE_UINT32, &one);
      H5Aclose(a);
    }
    const double v = 0.001;
    for (const char* name : {"time_step", "frame_rate"}) {
      a = H5Acreate2(f, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
      H5Aclose(a);
    }
    hid_t g = H5Gcreate2(f, "mesh", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[2] = {4, 2};  // rest positions must be (n, 3)
    hid_t ds = H5Screate_simple(2, dims, nullptr);
    hid_t d2 = H5Dcreate2(g, "rest_positions", H5T_IEEE_F64LE, ds, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(d2);
    H5Sclose(ds);
    H5Gclose(g);
    H5Tclose(t);
    H5Sclose(sp);
    H5Fclose(f);
  }
  EXPECT_EQ(tofu_recording_open(wrong.c_str(), &r), TOFU_E_PARSE);
  EXPECT_NE(std::string(tofu_last_error()).find("rest_positions"), std::string::npos) << tofu_last_error();
  // A checkpoint is not a recording, and the other way round.
  const std::string ck = dir + "/ck.h5";
  ASSERT_EQ(tofu_world_save(w.get(), ck.c_str()), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(tofu_recording_open(ck.c_str(), &r), TOFU_E_PARSE);
  EXPECT_NE(std::string(tofu_last_error()).find("not a libtofu recording"), std::string::npos);
  EXPECT_EQ(tofu_world_load(w.get(), good.c_str()), TOFU_E_PARSE);
  EXPECT_NE(std::string(tofu_last_error()).find("not a libtofu checkpoint"), std::string::npos);
}

// ------------------------------------------------------------ checkpoints

void expect_same_state(tofu_world* a, tofu_world* b, const tofu_mesh* mesh) {
  const size_t n = tofu_world_node_count(a);
  tofu_mesh_info info{};
  tofu_mesh_get_info(mesh, &info);
  // Every double, bit for bit.
  EXPECT_EQ(0, std::memcmp(tofu_world_positions(a), tofu_world_positions(b), 3 * n * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(tofu_world_velocities(a), tofu_world_velocities(b), 3 * n * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(tofu_world_spring_alive(a), tofu_world_spring_alive(b), info.spring_count));
  tofu_step_report ra{}, rb{};
  tofu_world_get_report(a, &ra);
  tofu_world_get_report(b, &rb);
  EXPECT_EQ(ra.tick, rb.tick);
  EXPECT_EQ(0, std::memcmp(&ra.time, &rb.time, sizeof(double)));
  EXPECT_EQ(0, std::memcmp(ra.tool_force, rb.tool_force, sizeof ra.tool_force));
  EXPECT_EQ(0, std::memcmp(ra.tool_force_filtered, rb.tool_force_filtered, sizeof ra.tool_force_filtered));
  EXPECT_EQ(ra.contact_count, rb.contact_count);
  EXPECT_EQ(ra.ground_contact_count, rb.ground_contact_count);
  EXPECT_EQ(ra.springs_alive, rb.springs_alive);
  EXPECT_EQ(0, std::memcmp(&ra.kinetic_energy, &rb.kinetic_energy, sizeof(double)));
  EXPECT_EQ(0, std::memcmp(&ra.potential_energy, &rb.potential_energy, sizeof(double)));
  double pa[3], qa[4], pb[3], qb[4];
  ASSERT_EQ(tofu_world_get_tool_pose(a, pa, qa), TOFU_OK);
  ASSERT_EQ(tofu_world_get_tool_pose(b, pb, qb), TOFU_OK);
  EXPECT_EQ(0, std::memcmp(pa, pb, sizeof pa));
  EXPECT_EQ(0, std::memcmp(qa, qb, sizeof qa));
}

TEST(Checkpoint, ResumedRunIsBitIdentical) {
  MeshPtr mesh = cube();  // the paper's cube
  const tofu_tool_def stick = tofu_tool_round_stick();
  WorldPtr a = world(mesh.get());
  ASSERT_EQ(tofu_world_set_tool(a.get(), &stick), TOFU_OK);
  // Far enough in to hold contacts, cut springs and fill the force filter.
  press(a.get(), 0, 900, 0.01);
  tofu_step_report r{};
  tofu_world_get_report(a.get(), &r);
  ASSERT_GT(r.contact_count, 0u);
  const std::string dir = work_dir("checkpoint_resume");
  const std::string ck = dir + "/at900.h5";
  ASSERT_EQ(tofu_world_save(a.get(), ck.c_str()), TOFU_OK) << tofu_last_error();
  press(a.get(), 900, 1500, 0.01);
  tofu_world_get_report(a.get(), &r);
  tofu_mesh_info info{};
  tofu_mesh_get_info(mesh.get(), &info);
  EXPECT_LT(r.springs_alive, info.spring_count);  // the stick has cut some by now

  WorldPtr b = world(mesh.get());
  ASSERT_EQ(tofu_world_set_tool(b.get(), &stick), TOFU_OK);
  ASSERT_EQ(tofu_world_load(b.get(), ck.c_str()), TOFU_OK) << tofu_last_error();
  tofu_step_report rb{};
  tofu_world_get_report(b.get(), &rb);
  EXPECT_EQ(rb.tick, 900u);
  press(b.get(), 900, 1500, 0.01);
  expect_same_state(a.get(), b.get(), mesh.get());
}

// The same on the solid model (docs/material.md), whose element state
// (intact tets, residual springs) is derived from the cut springs.
TEST(Checkpoint, ResumedSolidRunIsBitIdentical) {
  MeshPtr mesh = cube();
  const tofu_tool_def stick = tofu_tool_round_stick();
  const tofu_world_def solid = tofu_world_def_default();
  WorldPtr a = world(mesh.get(), solid);
  ASSERT_EQ(tofu_world_set_tool(a.get(), &stick), TOFU_OK);
  press(a.get(), 0, 700, 0.01);  // 6 mm deep at 10 mm/s: past the yield
  tofu_step_report r{};
  tofu_world_get_report(a.get(), &r);
  tofu_mesh_info info{};
  tofu_mesh_get_info(mesh.get(), &info);
  ASSERT_LT(r.springs_alive, info.spring_count);  // broken edges, eroded tets, residual springs
  const std::string dir = work_dir("checkpoint_resume_solid");
  const std::string ck = dir + "/at700.h5";
  ASSERT_EQ(tofu_world_save(a.get(), ck.c_str()), TOFU_OK) << tofu_last_error();
  press(a.get(), 700, 1100, 0.01);
  WorldPtr b = world(mesh.get(), solid);
  ASSERT_EQ(tofu_world_set_tool(b.get(), &stick), TOFU_OK);
  ASSERT_EQ(tofu_world_load(b.get(), ck.c_str()), TOFU_OK) << tofu_last_error();
  press(b.get(), 700, 1100, 0.01);
  expect_same_state(a.get(), b.get(), mesh.get());
}

// The guard taking part (no damping, or little: alpha 0 and 0.05, the
// stick pressed fast): the straight run refuses ticks (TOFU_E_UNSTABLE,
// rolled back). A resumed run must refuse the same ticks and end in the
// same bits, so the guard's ledger is saved, and with implicit Euler its
// warm start. Returns the statuses of ticks from..to.
std::vector<tofu_status> press_recording(tofu_world* w, uint32_t from_tick, uint32_t to_tick, double speed) {
  std::vector<tofu_status> statuses;
  for (uint32_t t = from_tick; t < to_tick; ++t) {
    const double p[3] = {0.0, 0.031 - speed * 0.001 * (t + 1), 0.0};
    EXPECT_EQ(tofu_world_set_tool_pose(w, p, nullptr), TOFU_OK) << tofu_last_error();
    statuses.push_back(tofu_world_step(w, 1));
  }
  return statuses;
}

// The guarded press of the tests below: a world pressed fast to tick 40 and
// saved to `ck` (then `edit` may change the file), pressed on to tick 160;
// a second world loads `ck` and is pressed over the same ticks.
struct ResumedPress {
  WorldPtr straight_world, resumed_world;
  std::vector<tofu_status> straight, resumed;
};
void press_save_and_resume(const tofu_mesh* mesh, const tofu_world_def& def, const std::string& ck, ResumedPress* out,
                           const std::function<void(const std::string&)>& edit = nullptr) {
  const tofu_tool_def stick = tofu_tool_round_stick();
  out->straight_world = world(mesh, def);
  ASSERT_EQ(tofu_world_set_tool(out->straight_world.get(), &stick), TOFU_OK);
  press_recording(out->straight_world.get(), 0, 40, 0.2);
  ASSERT_EQ(tofu_world_save(out->straight_world.get(), ck.c_str()), TOFU_OK) << tofu_last_error();
  if (edit) {
    ASSERT_NO_FATAL_FAILURE(edit(ck));
  }
  out->straight = press_recording(out->straight_world.get(), 40, 160, 0.2);
  out->resumed_world = world(mesh, def);
  ASSERT_EQ(tofu_world_set_tool(out->resumed_world.get(), &stick), TOFU_OK);
  ASSERT_EQ(tofu_world_load(out->resumed_world.get(), ck.c_str()), TOFU_OK) << tofu_last_error();
  out->resumed = press_recording(out->resumed_world.get(), 40, 160, 0.2);
}

TEST(Checkpoint, ResumedRunWithTheGuardActiveIsBitIdentical) {
  MeshPtr mesh = cube();  // the paper's cube
  const std::string dir = work_dir("checkpoint_guard");
  for (tofu_integrator integrator : {TOFU_INTEGRATOR_EXPONENTIAL, TOFU_INTEGRATOR_IMPLICIT_EULER}) {
    for (double alpha : {0.0, 0.05}) {
      SCOPED_TRACE("integrator " + std::to_string(int(integrator)) + ", alpha " + std::to_string(alpha));
      tofu_world_def def = tofu_world_def_paper();
      def.material.damping_alpha = alpha;
      def.integrator = integrator;
      ResumedPress r;
      ASSERT_NO_FATAL_FAILURE(press_save_and_resume(mesh.get(), def, dir + "/at40.h5", &r));
      size_t refused = 0, differ = 0;
      for (size_t i = 0; i < r.straight.size(); ++i) {
        refused += r.straight[i] == TOFU_E_UNSTABLE;
        differ += r.straight[i] != r.resumed[i];
      }
      std::printf("integrator %d alpha %g: %zu ticks refused in the straight run, %zu statuses differ\n",
                  int(integrator), alpha, refused, differ);
      EXPECT_EQ(differ, 0u);
      expect_same_state(r.straight_world.get(), r.resumed_world.get(), mesh.get());
    }
  }
}

TEST(Checkpoint, MismatchedWorldsAreRefusedAndLeftUnchanged) {
  MeshPtr mesh = cube(0.005);
  const tofu_tool_def stick = tofu_tool_round_stick();
  WorldPtr a = world(mesh.get());
  ASSERT_EQ(tofu_world_set_tool(a.get(), &stick), TOFU_OK);
  press(a.get(), 0, 200, 0.02);
  const std::string dir = work_dir("checkpoint_mismatch");
  const std::string ck = dir + "/ck.h5";
  ASSERT_EQ(tofu_world_save(a.get(), ck.c_str()), TOFU_OK);

  // No tool set.
  WorldPtr b = world(mesh.get());
  const std::vector<double> before(tofu_world_positions(b.get()), tofu_world_positions(b.get()) + 3 * tofu_world_node_count(b.get()));
  EXPECT_EQ(tofu_world_load(b.get(), ck.c_str()), TOFU_E_STATE);
  EXPECT_NE(std::string(tofu_last_error()).find("tofu_world_set_tool"), std::string::npos) << tofu_last_error();
  EXPECT_EQ(0, std::memcmp(before.data(), tofu_world_positions(b.get()), before.size() * sizeof(double)));
  // Another tool.
  const tofu_tool_def square = tofu_tool_square_stick();
  ASSERT_EQ(tofu_world_set_tool(b.get(), &square), TOFU_OK);
  EXPECT_EQ(tofu_world_load(b.get(), ck.c_str()), TOFU_E_STATE);
  EXPECT_NE(std::string(tofu_last_error()).find("tool shape"), std::string::npos) << tofu_last_error();
  // Another def.
  tofu_world_def def = tofu_world_def_paper();
  def.material.spring_k = 40;
  WorldPtr c = world(mesh.get(), def);
  ASSERT_EQ(tofu_world_set_tool(c.get(), &stick), TOFU_OK);
  EXPECT_EQ(tofu_world_load(c.get(), ck.c_str()), TOFU_E_STATE);
  EXPECT_NE(std::string(tofu_last_error()).find("material.spring_k"), std::string::npos) << tofu_last_error();
  // Another mesh.
  MeshPtr other = cube(0.006);
  WorldPtr e = world(other.get());
  ASSERT_EQ(tofu_world_set_tool(e.get(), &stick), TOFU_OK);
  EXPECT_EQ(tofu_world_load(e.get(), ck.c_str()), TOFU_E_STATE);
  EXPECT_NE(std::string(tofu_last_error()).find("another mesh"), std::string::npos) << tofu_last_error();
  // Bad files.
  EXPECT_EQ(tofu_world_load(e.get(), (dir + "/missing.h5").c_str()), TOFU_E_IO);
  write_file(dir + "/junk.h5", std::string(1000, 'x'));
  EXPECT_EQ(tofu_world_load(e.get(), (dir + "/junk.h5").c_str()), TOFU_E_PARSE);
  const std::string bytes = read_text(ck);
  for (double cut : {0.95, 0.7, 0.3, 0.05}) {
    write_file(dir + "/cut.h5", bytes.substr(0, size_t(double(bytes.size()) * cut)));
    WorldPtr f = world(mesh.get());
    ASSERT_EQ(tofu_world_set_tool(f.get(), &stick), TOFU_OK);
    const tofu_status st = tofu_world_load(f.get(), (dir + "/cut.h5").c_str());
    EXPECT_TRUE(st == TOFU_E_IO || st == TOFU_E_PARSE) << cut << ": " << tofu_status_string(st) << " " << tofu_last_error();
  }
  EXPECT_EQ(tofu_world_save(nullptr, ck.c_str()), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_world_save(a.get(), "/nonexistent/dir/ck.h5"), TOFU_E_IO);
  EXPECT_EQ(tofu_world_load(a.get(), nullptr), TOFU_E_INVALID_ARGUMENT);
}

// data/checkpoint_format2.h5 was written by the format-2 writer (the def
// as doubles named def.material.spring_k, def.gravity[0] ...): two tets of
// 1 cm (the nodes below), the paper's def, 60 ticks fallen onto the ground.
// It still loads, and resumes as the run that was not interrupted.
void expect_same_state_without_tool(tofu_world* a, tofu_world* b) {
  const size_t n = tofu_world_node_count(a);
  EXPECT_EQ(0, std::memcmp(tofu_world_positions(a), tofu_world_positions(b), 3 * n * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(tofu_world_velocities(a), tofu_world_velocities(b), 3 * n * sizeof(double)));
  tofu_step_report ra{}, rb{};
  tofu_world_get_report(a, &ra);
  tofu_world_get_report(b, &rb);
  EXPECT_EQ(ra.tick, rb.tick);
  EXPECT_EQ(ra.ground_contact_count, rb.ground_contact_count);
  EXPECT_EQ(ra.springs_alive, rb.springs_alive);
  EXPECT_EQ(0, std::memcmp(&ra.potential_energy, &rb.potential_energy, sizeof(double)));
}

TEST(Checkpoint, Format2FilesStillLoad) {
  const double nodes[] = {0, 5e-5, 0, 0.01, 5e-5, 0, 0, 5e-5, 0.01, 0, 0.01005, 0, 0.01, 0.01005, 0.01};
  const uint32_t tets[] = {0, 2, 1, 3, 1, 3, 2, 4};
  tofu_mesh* raw = nullptr;
  ASSERT_EQ(tofu_mesh_from_tets(nodes, 5, tets, 2, &raw), TOFU_OK) << tofu_last_error();
  MeshPtr mesh(raw);
  WorldPtr straight = world(mesh.get());
  ASSERT_EQ(tofu_world_step(straight.get(), 60), TOFU_OK);
  WorldPtr resumed = world(mesh.get());
  ASSERT_EQ(tofu_world_load(resumed.get(), TOFU_TEST_DATA_DIR "/checkpoint_format2.h5"), TOFU_OK) << tofu_last_error();
  tofu_step_report r{};
  tofu_world_get_report(resumed.get(), &r);
  EXPECT_EQ(r.tick, 60u);
  EXPECT_EQ(r.ground_contact_count, 3u);
  expect_same_state_without_tool(straight.get(), resumed.get());
  ASSERT_EQ(tofu_world_step(straight.get(), 100), TOFU_OK);
  ASSERT_EQ(tofu_world_step(resumed.get(), 100), TOFU_OK);
  expect_same_state_without_tool(straight.get(), resumed.get());
  // Another def is refused under the old names too, naming the field.
  tofu_world_def def = tofu_world_def_paper();
  def.gravity[1] = -9.8;
  WorldPtr other = world(mesh.get(), def);
  EXPECT_EQ(tofu_world_load(other.get(), TOFU_TEST_DATA_DIR "/checkpoint_format2.h5"), TOFU_E_STATE);
  EXPECT_NE(std::string(tofu_last_error()).find("saved with gravity[1] = -9.81"), std::string::npos)
      << tofu_last_error();
}

// The guard taking part with TOFU_FEATURE_ENERGY off: the report holds no
// energies, so the guard's own (saved in /guard since format 4) are what a
// resumed run needs to refuse the ticks the straight one refuses.
TEST(Checkpoint, ResumedRunWithTheGuardActiveAndTheEnergyOffIsBitIdentical) {
  MeshPtr mesh = cube();
  const std::string dir = work_dir("checkpoint_guard_energy_off");
  tofu_world_def def = tofu_world_def_paper();
  def.material.damping_alpha = 0;
  def.features &= ~uint32_t(TOFU_FEATURE_ENERGY);
  ResumedPress r;
  ASSERT_NO_FATAL_FAILURE(press_save_and_resume(mesh.get(), def, dir + "/at40.h5", &r));
  EXPECT_NE(std::count(r.straight.begin(), r.straight.end(), TOFU_E_UNSTABLE), 0);  // the guard took part
  EXPECT_EQ(r.resumed, r.straight);
  expect_same_state(r.straight_world.get(), r.resumed_world.get(), mesh.get());
}

// Implicit Euler's warm start (its last dv) is state: a resumed run's
// conjugate gradient starts from the straight run's guess and ends in the
// same bits. With the energy feature off too, where the guard's energies
// come from the checkpoint's /guard, not the report.
TEST(Checkpoint, ResumedImplicitRunIsBitIdentical) {
  MeshPtr mesh = cube();
  const tofu_tool_def stick = tofu_tool_round_stick();
  const std::string dir = work_dir("checkpoint_implicit");
  for (bool energy : {true, false}) {
    SCOPED_TRACE(energy ? "energy on" : "energy off");
    tofu_world_def def = tofu_world_def_paper();
    def.integrator = TOFU_INTEGRATOR_IMPLICIT_EULER;
    if (!energy) def.features &= ~uint32_t(TOFU_FEATURE_ENERGY);
    WorldPtr a = world(mesh.get(), def);
    ASSERT_EQ(tofu_world_set_tool(a.get(), &stick), TOFU_OK);
    press(a.get(), 0, 300, 0.01);
    const std::string ck = dir + "/at300.h5";
    ASSERT_EQ(tofu_world_save(a.get(), ck.c_str()), TOFU_OK) << tofu_last_error();
    press(a.get(), 300, 500, 0.01);
    WorldPtr b = world(mesh.get(), def);
    ASSERT_EQ(tofu_world_set_tool(b.get(), &stick), TOFU_OK);
    ASSERT_EQ(tofu_world_load(b.get(), ck.c_str()), TOFU_OK) << tofu_last_error();
    press(b.get(), 300, 500, 0.01);
    expect_same_state(a.get(), b.get(), mesh.get());
  }
}

// A format-3 checkpoint (made here from a format-4 one: no def attribute
// `guard`, no guard energies) still loads: its guard energies are the
// report's, so the resumed run refuses the ticks the straight one does and
// ends in the same bits. A world with the guard off refuses it (format 3's
// guard was always on).
void downgrade_to_format3(const std::string& path) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const uint32_t three = 3;
  hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_UINT32, &three);
  H5Aclose(a);
  EXPECT_GE(H5Adelete(f, "guard"), 0);
  hid_t g = H5Gopen2(f, "guard", H5P_DEFAULT);
  EXPECT_GE(H5Adelete(g, "kinetic_energy"), 0);
  EXPECT_GE(H5Adelete(g, "potential_energy"), 0);
  H5Gclose(g);
  H5Fclose(f);
}

TEST(Checkpoint, Format3FilesStillLoad) {
  MeshPtr mesh = cube();
  const tofu_tool_def stick = tofu_tool_round_stick();
  const std::string dir = work_dir("checkpoint_format3");
  tofu_world_def def = tofu_world_def_paper();
  def.material.damping_alpha = 0;  // the guard takes part (Checkpoint.ResumedRunWithTheGuardActiveIsBitIdentical)
  const std::string ck = dir + "/at40.h5";
  ResumedPress r;
  ASSERT_NO_FATAL_FAILURE(press_save_and_resume(mesh.get(), def, ck, &r, downgrade_to_format3));
  EXPECT_EQ(r.resumed, r.straight);
  EXPECT_NE(std::count(r.straight.begin(), r.straight.end(), TOFU_E_UNSTABLE), 0);  // the guard took part
  expect_same_state(r.straight_world.get(), r.resumed_world.get(), mesh.get());

  tofu_world_def off = def;
  off.guard = 0;
  WorldPtr c = world(mesh.get(), off);
  ASSERT_EQ(tofu_world_set_tool(c.get(), &stick), TOFU_OK);
  EXPECT_EQ(tofu_world_load(c.get(), ck.c_str()), TOFU_E_STATE);
  EXPECT_NE(std::string(tofu_last_error()).find("saved with guard = 1, this world has 0"), std::string::npos)
      << tofu_last_error();
}

#else  // !TOFU_TEST_HAVE_HDF5

TEST(Recording, UnsupportedWithoutHdf5) {
  MeshPtr mesh = cube(0.006);
  WorldPtr w = world(mesh.get());
  tofu_recording* rec = nullptr;
  EXPECT_EQ(tofu_recording_create("/tmp/x.h5", w.get(), nullptr, &rec), TOFU_E_UNSUPPORTED);
  EXPECT_NE(std::string(tofu_last_error()).find("libhdf5-dev"), std::string::npos);
  EXPECT_EQ(tofu_world_save(w.get(), "/tmp/x.h5"), TOFU_E_UNSUPPORTED);
}

#endif

}  // namespace
