// tofu_device_open("simulated", <input as JSON>): the plugin found through
// TOFU_PLUGIN_PATH (set to this build's plugin folder unless given). On
// success the device is started, read and written: every state it returns
// is finite, and the force the plugin receives is finite and within the
// device's max_force, whatever force is asked for.
#include <dlfcn.h>

#include <cstdlib>
#include <string>

#include "fuzz_common.h"
#include "tofu/tofu_device.h"

#ifndef TOFU_FUZZ_PLUGIN_DIR
#error "define TOFU_FUZZ_PLUGIN_DIR"
#endif

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("TOFU_PLUGIN_PATH", TOFU_FUZZ_PLUGIN_DIR, 0);
  // libFuzzer cannot follow a module unloaded while it runs (its coverage
  // counters vanish): hold the plugin for the whole process, so each
  // tofu_device_close only drops a reference.
  const std::string dir = std::getenv("TOFU_PLUGIN_PATH");
  const std::string file = dir.substr(0, dir.find(':')) + "/libtofu_device_simulated.so";
  if (!dlopen(file.c_str(), RTLD_NOW | RTLD_NODELETE)) fuzz::violated("cannot preload the plugin", dlerror());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  tofu_device* dev = nullptr;
  const tofu_status s = tofu_device_open("simulated", text.c_str(), &dev);
  fuzz::check_status(s);
  if (s != TOFU_OK) {
    FUZZ_CHECK(dev == nullptr, "a failed open returned a device");
    return 0;
  }
  const tofu::Device owner(dev);  // closed at the end: stopped, zero force first
  tofu_device_info info{};
  info.struct_size = sizeof info;
  FUZZ_CHECK(tofu_device_get_info(dev, &info) == TOFU_OK, "get_info failed");
  FUZZ_CHECK(info.max_force > 0 && std::isfinite(info.max_force), "max_force");
  const tofu_status st = tofu_device_start(dev);
  fuzz::check_status(st);
  if (st == TOFU_OK) {
    const double huge = 1e300, nan = std::nan("");
    const double forces[][3] = {{0, 1, 0}, {huge, -huge, 0}, {nan, 0, 0}, {0, 0, 1e-3}, {-5, 5, 5}};
    for (const auto& f : forces) {
      tofu_device_state state{};
      state.struct_size = sizeof state;
      const tofu_status r = tofu_device_read_state(dev, &state);
      fuzz::check_status(r);
      FUZZ_CHECK(r == TOFU_OK || r == TOFU_E_DEVICE, "read_state status");
      FUZZ_CHECK(fuzz::finite_n(state.position, 3) && fuzz::finite_n(state.orientation, 4) &&
                     fuzz::finite_n(state.velocity, 3) && std::isfinite(state.timestamp),
                 "non-finite device state passed to the host");
      fuzz::check_status(tofu_device_write_force(dev, f));
      tofu_device_stats stats{};
      stats.struct_size = sizeof stats;
      FUZZ_CHECK(tofu_device_get_stats(dev, &stats) == TOFU_OK, "get_stats failed");
      const double* g = stats.last_force_sent;
      FUZZ_CHECK(fuzz::finite_n(g, 3), "non-finite force sent to the device");
      FUZZ_CHECK(std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) <= info.max_force * (1 + 1e-9),
                 "force over max_force sent to the device");
    }
  }
  return 0;
}
