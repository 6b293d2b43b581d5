// Shared bits of the device tests: paths from the build, scoped env vars,
// scratch folders.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "tofu/tofu_device.h"

namespace device_test {

// ctest sets TOFU_PLUGIN_PATH; running the binary by hand works too.
inline void ensure_plugin_path() { setenv("TOFU_PLUGIN_PATH", TOFU_TEST_PLUGIN_PATH, 0); }

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) {
      had_ = true;
      old_ = old;
    }
    if (value) setenv(name, value, 1);
    else unsetenv(name);
  }
  ~ScopedEnv() {
    if (had_) setenv(name_.c_str(), old_.c_str(), 1);
    else unsetenv(name_.c_str());
  }

 private:
  std::string name_, old_;
  bool had_ = false;
};

// A fresh folder under the build's tests/device/work.
inline std::string scratch_dir(const std::string& name) {
  std::string base = TOFU_TEST_WORK_DIR;
  mkdir(base.c_str(), 0755);
  std::string dir = base + "/" + name;
  std::string cmd = "rm -rf '" + dir + "'";
  if (std::system(cmd.c_str()) != 0) return dir;
  mkdir(dir.c_str(), 0755);
  return dir;
}

inline bool copy_file(const std::string& from, const std::string& to, mode_t mode) {
  std::ifstream in(from, std::ios::binary);
  std::ofstream out(to, std::ios::binary);
  out << in.rdbuf();
  out.close();
  return in && out && chmod(to.c_str(), mode) == 0;
}

inline std::string echo_plugin_file() {
  return std::string(TOFU_TEST_PLUGIN_DIR) + "/libtofu_device_echo.so";
}

inline bool contains(const char* text, const char* part) {
  return std::string(text).find(part) != std::string::npos;
}

}  // namespace device_test
