// Recordings and checkpoints when libtofu is built without HDF5
// (TOFU_WITH_HDF5 off or not found): each entry point says so.
#include "core/error.h"
#include "tofu/tofu_io.h"

namespace {
tofu_status unsupported() {
  return tofu::fail(TOFU_E_UNSUPPORTED, "HDF5 recordings and checkpoints are not built into this libtofu: "
                                        "install libhdf5-dev and build with -DTOFU_WITH_HDF5=ON");
}
}  // namespace

extern "C" tofu_status tofu_recording_create(const char*, const tofu_world*, const tofu_recording_def*,
                                             tofu_recording** out) {
  if (out) *out = nullptr;
  return unsupported();
}
extern "C" tofu_status tofu_recording_add_frame(tofu_recording*, const tofu_world*, int, int* written) {
  if (written) *written = 0;
  return unsupported();
}
extern "C" tofu_status tofu_recording_flush(tofu_recording*) { return unsupported(); }
extern "C" uint64_t tofu_recording_frame_count(const tofu_recording*) { return 0; }
extern "C" tofu_status tofu_recording_set_text(tofu_recording*, const char*, const char*) { return unsupported(); }
extern "C" tofu_status tofu_recording_close(tofu_recording* rec) { return rec ? unsupported() : TOFU_OK; }
extern "C" tofu_status tofu_recording_open(const char*, tofu_recording_reader** out) {
  if (out) *out = nullptr;
  return unsupported();
}
extern "C" void tofu_recording_reader_close(tofu_recording_reader*) {}
extern "C" const char* tofu_recording_reader_note(const tofu_recording_reader*) { return ""; }
extern "C" tofu_status tofu_recording_get_info(const tofu_recording_reader*, tofu_recording_info*) {
  return unsupported();
}
extern "C" tofu_status tofu_recording_read_mesh(const tofu_recording_reader*, double*, uint32_t*, uint32_t*,
                                                uint8_t*) {
  return unsupported();
}
extern "C" tofu_status tofu_recording_read_frame(const tofu_recording_reader*, uint64_t, tofu_recording_frame*) {
  return unsupported();
}
extern "C" tofu_status tofu_world_save(const tofu_world*, const char*) { return unsupported(); }
extern "C" tofu_status tofu_world_load(tofu_world*, const char*) { return unsupported(); }
