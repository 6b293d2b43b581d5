// A recording whose writer was killed mid-run: a compressed chunk of one
// series damaged, or the file cut short. The reader opens it with the
// frames before the first one it cannot read intact, bit for bit those that
// were written, and says where and why it stopped
// (tofu_recording_reader_note); before, the whole file was refused
// ("cannot read /frames/tick (truncated file?)").
#include <cstring>
#include <filesystem>
#include <fstream>

#include "../support/scene_test_helpers.h"

#ifdef TOFU_TEST_HAVE_HDF5
#include <hdf5.h>
#endif

namespace {

using namespace scene_test;

#ifdef TOFU_TEST_HAVE_HDF5

struct Written {
  std::string path;
  size_t node_count = 0;
  std::vector<std::vector<double>> positions;
  std::vector<uint64_t> ticks;
};

// 40 frames of a press, one a tick, compressed.
Written write_recording(const std::string& name) {
  Written out;
  MeshPtr mesh = cube(0.005);
  WorldPtr w = world(mesh.get());
  const tofu_tool_def stick = tofu_tool_round_stick();
  EXPECT_EQ(tofu_world_set_tool(w.get(), &stick), TOFU_OK);
  out.path = work_dir(name) + "/r.h5";
  tofu_recording_def d = tofu_recording_def_default();
  d.rate = 0;
  d.write_xdmf = 0;
  tofu_recording* rec = nullptr;
  EXPECT_EQ(tofu_recording_create(out.path.c_str(), w.get(), &d, &rec), TOFU_OK) << tofu_last_error();
  out.node_count = tofu_world_node_count(w.get());
  for (uint32_t t = 0; t < 40; ++t) {
    press(w.get(), t, t + 1, 0.02);
    EXPECT_EQ(tofu_recording_add_frame(rec, w.get(), 0, nullptr), TOFU_OK) << tofu_last_error();
    const double* x = tofu_world_positions(w.get());
    out.positions.emplace_back(x, x + 3 * out.node_count);
    out.ticks.push_back(t + 1);
  }
  EXPECT_EQ(tofu_recording_close(rec), TOFU_OK) << tofu_last_error();
  return out;
}

// The file offset and size of the chunk of /frames/<series> holding `frame`,
// and the first frame of that chunk.
struct Chunk {
  haddr_t offset = HADDR_UNDEF;
  hsize_t size = 0;
  uint64_t first_frame = 0;
};
Chunk chunk_of(const std::string& path, const char* series, uint64_t frame) {
  Chunk c;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, (std::string("/frames/") + series).c_str(), H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(d);
  hsize_t dims[3] = {0, 0, 0};
  const int rank = H5Pget_chunk(dcpl, 3, dims);
  c.first_frame = frame / dims[0] * dims[0];
  hsize_t at[3] = {c.first_frame, 0, 0};
  unsigned mask = 0;
  EXPECT_GE(H5Dget_chunk_info_by_coord(d, at, &mask, &c.offset, &c.size), 0);
  EXPECT_GT(rank, 0);
  H5Pclose(dcpl);
  H5Dclose(d);
  H5Fclose(f);
  return c;
}

using ReaderPtr = tofu::RecordingReader;

// The reader gives exactly frames [0, intact), bit for bit as written
// (intact 0: as many as it says, at most `at_most`).
void expect_intact_prefix(const Written& w, uint64_t intact, const char* why, uint64_t at_most = 0) {
  tofu_recording_reader* raw = nullptr;
  ASSERT_EQ(tofu_recording_open(w.path.c_str(), &raw), TOFU_OK) << tofu_last_error();
  ReaderPtr r(raw);
  tofu_recording_info info{};
  info.struct_size = sizeof info;
  ASSERT_EQ(tofu_recording_get_info(r.get(), &info), TOFU_OK);
  if (at_most > 0) {
    EXPECT_GT(info.frame_count, 0u);
    EXPECT_LE(info.frame_count, at_most);
    intact = info.frame_count;
  }
  EXPECT_EQ(info.frame_count, intact);
  EXPECT_EQ(info.frames_in_file, 40u);
  const std::string note = tofu_recording_reader_note(r.get());
  const std::string where = "frames " + std::to_string(intact) + " to 39 of the 40 the file declares";
  EXPECT_NE(note.find(where), std::string::npos) << note;
  EXPECT_NE(note.find(why), std::string::npos) << note;
  std::vector<double> x(3 * w.node_count);
  for (uint64_t k = 0; k < intact; ++k) {
    tofu_recording_frame f{};
    f.struct_size = sizeof f;
    f.positions = x.data();
    ASSERT_EQ(tofu_recording_read_frame(r.get(), k, &f), TOFU_OK) << tofu_last_error();
    EXPECT_EQ(f.tick, w.ticks[k]);
    EXPECT_EQ(0, std::memcmp(x.data(), w.positions[k].data(), x.size() * sizeof(double))) << "frame " << k;
  }
  tofu_recording_frame f{};
  f.struct_size = sizeof f;
  EXPECT_EQ(tofu_recording_read_frame(r.get(), intact, &f), TOFU_E_INVALID_ARGUMENT);
}

TEST(RecordingDamage, ADamagedCompressedChunkEndsTheFramesWhereItStarts) {
  if (!hdf5_built()) GTEST_SKIP() << "built without HDF5";
  const Written w = write_recording("recording_damaged_chunk");
  const Chunk c = chunk_of(w.path, "positions", 25);
  ASSERT_NE(c.offset, HADDR_UNDEF);
  ASSERT_GT(c.first_frame, 0u);
  {  // garbage over the middle of the chunk's deflate stream
    std::fstream f(w.path, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(std::streamoff(c.offset + c.size / 4));
    const std::string junk(size_t(c.size / 2), '\x5a');
    f.write(junk.data(), std::streamsize(junk.size()));
  }
  expect_intact_prefix(w, c.first_frame, "cannot read /frames/positions");
  // An intact file has no note and every frame.
  const Written whole = write_recording("recording_whole");
  tofu_recording_reader* raw = nullptr;
  ASSERT_EQ(tofu_recording_open(whole.path.c_str(), &raw), TOFU_OK) << tofu_last_error();
  ReaderPtr r(raw);
  EXPECT_STREQ(tofu_recording_reader_note(r.get()), "");
  tofu_recording_info info{};
  info.struct_size = sizeof info;
  ASSERT_EQ(tofu_recording_get_info(r.get(), &info), TOFU_OK);
  EXPECT_EQ(info.frame_count, 40u);
  EXPECT_EQ(info.frames_in_file, 40u);
}

TEST(RecordingDamage, AFileCutShortGivesTheFramesInTheBytesLeft) {
  // Cut in the middle of the positions chunk of frame 30: libhdf5 refuses a
  // file shorter than its superblock says, so the reader fills the lost
  // end with zeros, which no compressed chunk inflates from.
  if (!hdf5_built()) GTEST_SKIP() << "built without HDF5";
  const Written w = write_recording("recording_cut_short");
  const Chunk c = chunk_of(w.path, "positions", 30);
  ASSERT_NE(c.offset, HADDR_UNDEF);
  std::filesystem::resize_file(w.path, c.offset + c.size / 2);
  expect_intact_prefix(w, 0, "the file is cut short", c.first_frame);
}

TEST(RecordingDamage, ATickChunkOfZerosEndsTheFramesAtTheFirstNeverWritten) {
  // The datasets extended for frames whose data never reached the file:
  // the tick chunk holding frame 30 on reads as zeros (uncompressed here).
  if (!hdf5_built()) GTEST_SKIP() << "built without HDF5";
  MeshPtr mesh = cube(0.005);
  WorldPtr wd = world(mesh.get());
  Written w;
  w.path = work_dir("recording_unwritten") + "/r.h5";
  tofu_recording_def d = tofu_recording_def_default();
  d.rate = 0;
  d.write_xdmf = 0;
  d.compression = 0;
  tofu_recording* rec = nullptr;
  ASSERT_EQ(tofu_recording_create(w.path.c_str(), wd.get(), &d, &rec), TOFU_OK) << tofu_last_error();
  w.node_count = tofu_world_node_count(wd.get());
  for (uint32_t t = 0; t < 40; ++t) {
    ASSERT_EQ(tofu_world_step(wd.get(), 1), TOFU_OK);
    ASSERT_EQ(tofu_recording_add_frame(rec, wd.get(), 0, nullptr), TOFU_OK);
    const double* x = tofu_world_positions(wd.get());
    w.positions.emplace_back(x, x + 3 * w.node_count);
    w.ticks.push_back(t + 1);
  }
  ASSERT_EQ(tofu_recording_close(rec), TOFU_OK);
  const Chunk c = chunk_of(w.path, "tick", 0);  // one chunk holds every tick
  {
    std::fstream f(w.path, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(std::streamoff(c.offset + 8 * 30));
    const std::string zeros(8 * 10, '\0');
    f.write(zeros.data(), std::streamsize(zeros.size()));
  }
  expect_intact_prefix(w, 30, "frame 30 has tick 0, below the 30 of the frame before");
}

#endif

}  // namespace
