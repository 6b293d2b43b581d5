// The isolated check of HDF5 files (libtofu/src/io/h5_isolate.h): a child
// that dies reading a file is a damaged file for the host, which lives on
// with its world unchanged; the child's crash handlers are the defaults and
// its memory is capped; TOFU_HDF5_NO_ISOLATION=1 skips it; absurd sizes are
// refused before they are read. The child's faults are made on purpose
// through the TOFU_HDF5_CHECK_FAULT test hook.
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "../support/scene_test_helpers.h"

namespace {

using namespace scene_test;

#ifdef TOFU_TEST_HAVE_HDF5

// Sets an environment variable for one scope.
struct ScopedEnv {
  std::string name;
  ScopedEnv(const char* n, const char* v) : name(n) { setenv(n, v, 1); }
  ~ScopedEnv() { unsetenv(name.c_str()); }
};

std::vector<double> positions(tofu_world* w) {
  const double* p = tofu_world_positions(w);
  return std::vector<double>(p, p + 3 * tofu_world_node_count(w));
}

struct Files {
  std::string checkpoint, recording;
};

// A checkpoint of a pressed world and a short recording of it.
Files make_files(const tofu_mesh* mesh, const std::string& dir) {
  WorldPtr a = world(mesh);
  const tofu_tool_def stick = tofu_tool_round_stick();
  EXPECT_EQ(tofu_world_set_tool(a.get(), &stick), TOFU_OK);
  Files f{dir + "/ck.h5", dir + "/rec.h5"};
  tofu_recording* rec = nullptr;
  tofu_recording_def rd = tofu_recording_def_default();
  rd.write_xdmf = 0;
  EXPECT_EQ(tofu_recording_create(f.recording.c_str(), a.get(), &rd, &rec), TOFU_OK) << tofu_last_error();
  for (int i = 0; i < 5; ++i) {
    press(a.get(), 20 * i, 20 * (i + 1), 0.02);
    EXPECT_EQ(tofu_recording_add_frame(rec, a.get(), 1, nullptr), TOFU_OK) << tofu_last_error();
  }
  EXPECT_EQ(tofu_recording_close(rec), TOFU_OK);
  EXPECT_EQ(tofu_world_save(a.get(), f.checkpoint.c_str()), TOFU_OK) << tofu_last_error();
  return f;
}

// A host crash handler the child must not run: it would exit 42.
void host_handler(int) { _exit(42); }

// The faults need the library's test hooks (CMake: TOFU_TEST_HOOKS, on in the
// Makefile's builds).
#ifdef TOFU_TEST_HAVE_HOOKS
#define SKIP_WITHOUT_HOOKS() (void)0
#else
#define SKIP_WITHOUT_HOOKS() GTEST_SKIP() << "libtofu built without TOFU_TEST_HOOKS (no TOFU_HDF5_CHECK_FAULT)"
#endif

TEST(Hdf5Isolation, ChildThatDiesIsADamagedFileAndTheHostLivesOn) {
  SKIP_WITHOUT_HOOKS();
  MeshPtr mesh = cube(0.005);
  const Files f = make_files(mesh.get(), work_dir("isolation_signal"));
  WorldPtr b = world(mesh.get());
  const tofu_tool_def stick = tofu_tool_round_stick();
  ASSERT_EQ(tofu_world_set_tool(b.get(), &stick), TOFU_OK);
  const std::vector<double> before = positions(b.get());
  struct sigaction mine {}, old {};
  mine.sa_handler = host_handler;
  sigaction(SIGSEGV, &mine, &old);
  {
    ScopedEnv fault("TOFU_HDF5_CHECK_FAULT", "signal");
    EXPECT_EQ(tofu_world_load(b.get(), f.checkpoint.c_str()), TOFU_E_IO);
    // signal 11, not the host handler's exit 42: the child's handlers are reset.
    EXPECT_NE(std::string(tofu_last_error()).find(f.checkpoint + " is damaged: the HDF5 library failed reading it (signal 11)"),
              std::string::npos)
        << tofu_last_error();
    EXPECT_EQ(positions(b.get()), before);
    tofu_recording_reader* r = nullptr;
    EXPECT_EQ(tofu_recording_open(f.recording.c_str(), &r), TOFU_E_IO);
    EXPECT_EQ(r, nullptr);
    EXPECT_NE(std::string(tofu_last_error()).find("is damaged: the HDF5 library failed reading it (signal 11)"),
              std::string::npos)
        << tofu_last_error();
  }
  sigaction(SIGSEGV, &old, nullptr);
  // Without the fault the same files load and read.
  ASSERT_EQ(tofu_world_load(b.get(), f.checkpoint.c_str()), TOFU_OK) << tofu_last_error();
  EXPECT_NE(positions(b.get()), before);
  tofu_recording_reader* r = nullptr;
  ASSERT_EQ(tofu_recording_open(f.recording.c_str(), &r), TOFU_OK) << tofu_last_error();
  tofu_recording_info info{};
  info.struct_size = sizeof info;
  ASSERT_EQ(tofu_recording_get_info(r, &info), TOFU_OK);
  EXPECT_EQ(info.frame_count, 5u);
  std::vector<double> pos(3 * info.node_count);
  for (uint64_t k = 0; k < info.frame_count; ++k) {
    tofu_recording_frame fr{};
    fr.struct_size = sizeof fr;
    fr.positions = pos.data();
    EXPECT_EQ(tofu_recording_read_frame(r, k, &fr), TOFU_OK) << tofu_last_error();
  }
  tofu_recording_reader_close(r);
}

TEST(Hdf5Isolation, ChildMemoryIsCapped) {
  SKIP_WITHOUT_HOOKS();
  MeshPtr mesh = cube(0.005);
  const Files f = make_files(mesh.get(), work_dir("isolation_alloc"));
  WorldPtr b = world(mesh.get());
  const tofu_tool_def stick = tofu_tool_round_stick();
  ASSERT_EQ(tofu_world_set_tool(b.get(), &stick), TOFU_OK);
  // The child asks for 4 GiB (untouched: without the cap, overcommit grants it).
  ScopedEnv fault("TOFU_HDF5_CHECK_FAULT", "alloc");
  EXPECT_EQ(tofu_world_load(b.get(), f.checkpoint.c_str()), TOFU_E_IO);
  const std::string m = tofu_last_error();
  // A release build throws bad_alloc; ASan (allocator_may_return_null=0) dies.
  EXPECT_TRUE(m.find("needs more memory than a libtofu file of its size can") != std::string::npos ||
              m.find("is damaged: the HDF5 library failed reading it") != std::string::npos)
      << m;
}

TEST(Hdf5Isolation, NoIsolationSkipsTheChild) {
  SKIP_WITHOUT_HOOKS();
  MeshPtr mesh = cube(0.005);
  const Files f = make_files(mesh.get(), work_dir("isolation_off"));
  WorldPtr b = world(mesh.get());
  const tofu_tool_def stick = tofu_tool_round_stick();
  ASSERT_EQ(tofu_world_set_tool(b.get(), &stick), TOFU_OK);
  ScopedEnv fault("TOFU_HDF5_CHECK_FAULT", "signal");
  ScopedEnv off("TOFU_HDF5_NO_ISOLATION", "1");
  EXPECT_EQ(tofu_world_load(b.get(), f.checkpoint.c_str()), TOFU_OK) << tofu_last_error();
  tofu_recording_reader* r = nullptr;
  EXPECT_EQ(tofu_recording_open(f.recording.c_str(), &r), TOFU_OK) << tofu_last_error();
  tofu_recording_reader_close(r);
}

TEST(Hdf5Isolation, FilesLargerThanTheImageLimitAreRefusedUnread) {
  const std::string path = work_dir("isolation_huge") + "/huge.h5";
  {
    std::ofstream o(path, std::ios::binary | std::ios::trunc);
    o << "\x89HDF\r\n\x1a\n";
  }
  std::filesystem::resize_file(path, (uintmax_t(4) << 30) + 1);  // sparse: no disk used
  MeshPtr mesh = cube(0.005);
  WorldPtr b = world(mesh.get());
  EXPECT_EQ(tofu_world_load(b.get(), path.c_str()), TOFU_E_IO);
  EXPECT_NE(std::string(tofu_last_error()).find("4294967297 bytes, more than the 4096 MiB"), std::string::npos)
      << tofu_last_error();
  tofu_recording_reader* r = nullptr;
  EXPECT_EQ(tofu_recording_open(path.c_str(), &r), TOFU_E_IO);
  std::filesystem::remove(path);
}

#endif  // TOFU_TEST_HAVE_HDF5

}  // namespace
