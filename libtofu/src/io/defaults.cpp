// tofu_recording_def_default: built with or without HDF5.
#include "tofu/tofu_io.h"

extern "C" tofu_recording_def tofu_recording_def_default(void) {
  tofu_recording_def d{};
  d.struct_size = sizeof d;
  d.rate = 100.0;
  d.compression = 4;
  d.flush_every = 10;
  d.write_xdmf = 1;
  return d;
}
