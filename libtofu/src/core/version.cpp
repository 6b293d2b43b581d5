#include "tofu/tofu.h"

extern "C" uint32_t tofu_version(void) { return TOFU_VERSION; }

extern "C" const char* tofu_status_string(tofu_status s) {
  switch (s) {
    case TOFU_OK: return "TOFU_OK";
    case TOFU_E_INVALID_ARGUMENT: return "TOFU_E_INVALID_ARGUMENT";
    case TOFU_E_OUT_OF_MEMORY: return "TOFU_E_OUT_OF_MEMORY";
    case TOFU_E_IO: return "TOFU_E_IO";
    case TOFU_E_PARSE: return "TOFU_E_PARSE";
    case TOFU_E_UNSUPPORTED: return "TOFU_E_UNSUPPORTED";
    case TOFU_E_UNSTABLE: return "TOFU_E_UNSTABLE";
    case TOFU_E_DEVICE: return "TOFU_E_DEVICE";
    case TOFU_E_PLUGIN: return "TOFU_E_PLUGIN";
    case TOFU_E_STATE: return "TOFU_E_STATE";
    case TOFU_E_INTERNAL: return "TOFU_E_INTERNAL";
    case TOFU_E_CANCELLED: return "TOFU_E_CANCELLED";
  }
  return "TOFU_E_UNKNOWN";
}

#define TOFU_STRINGIFY_(x) #x
#define TOFU_STRINGIFY(x) TOFU_STRINGIFY_(x)
extern "C" const char* tofu_version_string(void) {
  return TOFU_STRINGIFY(TOFU_VERSION_MAJOR) "." TOFU_STRINGIFY(TOFU_VERSION_MINOR) "." TOFU_STRINGIFY(TOFU_VERSION_PATCH);
}
