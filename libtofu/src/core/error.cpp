#include "core/error.h"

#include <cstdio>

namespace tofu {
namespace {
thread_local char last_error[1024] = "";
}

tofu_status fail(tofu_status status, const char* format, ...) {
  va_list args;
  va_start(args, format);
  std::vsnprintf(last_error, sizeof last_error, format, args);
  va_end(args);
  return status;
}

void clear_error() { last_error[0] = '\0'; }

}  // namespace tofu

extern "C" const char* tofu_last_error(void) { return tofu::last_error; }
