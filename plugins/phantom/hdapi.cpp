#include "hdapi.h"

#include <dlfcn.h>

#include <cstdio>
#include <cstring>

namespace tofu_hd {

namespace {

template <typename F>
bool resolve(void* library, const char* name, F* out, std::string* missing) {
  void* symbol = ::dlsym(library, name);
  if (symbol == nullptr) {
    if (missing->empty()) *missing = name;
    return false;
  }
  static_assert(sizeof(F) == sizeof symbol, "function and data pointers differ");
  std::memcpy(out, &symbol, sizeof symbol);
  return true;
}

}  // namespace

bool Api::load(const std::string& path, std::string* error) {
  const std::string file = path.empty() ? "libHD.so" : path;
  library = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    const char* why = ::dlerror();
    *error = "OpenHaptics runtime (libHD.so) not found: " + std::string(why ? why : file) +
             " (install OpenHaptics, or set \"library_path\" or LD_LIBRARY_PATH)";
    return false;
  }
  std::string missing;
  bool ok = resolve(library, "hdInitDevice", &hdInitDevice, &missing);
  ok &= resolve(library, "hdDisableDevice", &hdDisableDevice, &missing);
  ok &= resolve(library, "hdMakeCurrentDevice", &hdMakeCurrentDevice, &missing);
  ok &= resolve(library, "hdGetError", &hdGetError, &missing);
  ok &= resolve(library, "hdGetErrorString", &hdGetErrorString, &missing);
  ok &= resolve(library, "hdEnable", &hdEnable, &missing);
  ok &= resolve(library, "hdStartScheduler", &hdStartScheduler, &missing);
  ok &= resolve(library, "hdStopScheduler", &hdStopScheduler, &missing);
  ok &= resolve(library, "hdScheduleAsynchronous", &hdScheduleAsynchronous, &missing);
  ok &= resolve(library, "hdUnschedule", &hdUnschedule, &missing);
  ok &= resolve(library, "hdBeginFrame", &hdBeginFrame, &missing);
  ok &= resolve(library, "hdEndFrame", &hdEndFrame, &missing);
  ok &= resolve(library, "hdGetDoublev", &hdGetDoublev, &missing);
  ok &= resolve(library, "hdGetIntegerv", &hdGetIntegerv, &missing);
  ok &= resolve(library, "hdSetDoublev", &hdSetDoublev, &missing);
  ok &= resolve(library, "hdCheckCalibration", &hdCheckCalibration, &missing);
  std::string optional;
  resolve(library, "hdUpdateCalibration", &hdUpdateCalibration, &optional);
  if (!ok) {
    *error = file + " is not a usable OpenHaptics runtime: it has no " + missing;
    unload();
    return false;
  }
  return true;
}

void Api::unload() {
  if (library != nullptr) ::dlclose(library);
  *this = Api();
}

std::string Api::take_error() {
  HDErrorInfo e = hdGetError();
  if (e.errorCode == HD_SUCCESS) return "";
  const char* text = hdGetErrorString(e.errorCode);
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "%s (HDAPI error 0x%04x, device code %d)",
                text ? text : "unknown error", e.errorCode, e.internalErrorCode);
  return buffer;
}

}  // namespace tofu_hd
