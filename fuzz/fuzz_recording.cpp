// The recording reader on any bytes written to a file: open, info, the mesh
// and the first and last frames read into buffers of the sizes the info
// gives (ASan checks nothing is written past them), and a frame past the
// end refused.
#include <vector>

#include "fuzz_common.h"
#include "tofu/tofu_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = fuzz::write_input("recording.h5", data, size);
  tofu_recording_reader* r = nullptr;
  const tofu_status s = tofu_recording_open(path.c_str(), &r);
  fuzz::check_status(s);
  if (s != TOFU_OK) {
    FUZZ_CHECK(r == nullptr, "a failed open returned a reader");
    return 0;
  }
  const tofu::RecordingReader owner(r);
  tofu_recording_info info{};
  info.struct_size = sizeof info;
  FUZZ_CHECK(tofu_recording_get_info(r, &info) == TOFU_OK, "get_info failed");
  // A file may claim any size; only read what is plausible for a fuzz input.
  const size_t kMax = size_t(1) << 20;
  if (info.node_count < kMax && info.spring_count < kMax && info.tet_count < kMax) {
    std::vector<double> rest(3 * info.node_count);
    std::vector<uint32_t> springs(2 * info.spring_count), tets(4 * info.tet_count);
    std::vector<uint8_t> flags(info.node_count);
    fuzz::check_status(tofu_recording_read_mesh(r, rest.data(), springs.data(), tets.data(), flags.data()));
    std::vector<double> positions(3 * info.node_count);
    std::vector<uint8_t> alive(info.spring_count);
    const uint64_t frames[] = {0, info.frame_count ? info.frame_count - 1 : 0, info.frame_count};
    for (uint64_t index : frames) {
      tofu_recording_frame f{};
      f.struct_size = sizeof f;
      f.positions = positions.data();
      f.spring_alive = alive.data();
      const tofu_status fs = tofu_recording_read_frame(r, index, &f);
      fuzz::check_status(fs);
      if (index >= info.frame_count) FUZZ_CHECK(fs == TOFU_E_INVALID_ARGUMENT, "a frame past the end was read");
    }
  }
  return 0;
}
