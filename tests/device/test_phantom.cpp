// The phantom plugin against the fake libHD.so (fake_hd.cpp).
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include "device_test_helpers.h"

using device_test::contains;
using device_test::ScopedEnv;

namespace {

const std::string kConfig = std::string("{\"library_path\": \"") + TOFU_TEST_FAKE_HD + "\"}";

// The fake's test hooks, reached through the same loaded copy as the plugin's.
struct FakeHooks {
  void* lib = nullptr;
  void (*last_force)(double*) = nullptr;
  long (*frames)() = nullptr;
  int (*force_output)() = nullptr;
  int (*calibration_updated)() = nullptr;
  FakeHooks() {
    lib = dlopen(TOFU_TEST_FAKE_HD, RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr) return;
    last_force = reinterpret_cast<void (*)(double*)>(dlsym(lib, "fake_hd_last_force"));
    frames = reinterpret_cast<long (*)()>(dlsym(lib, "fake_hd_frames"));
    force_output = reinterpret_cast<int (*)()>(dlsym(lib, "fake_hd_force_output"));
    calibration_updated = reinterpret_cast<int (*)()>(dlsym(lib, "fake_hd_calibration_updated"));
  }
  ~FakeHooks() {
    if (lib) dlclose(lib);
  }
};

class Phantom : public ::testing::Test {
 protected:
  void SetUp() override {
    device_test::ensure_plugin_path();
    for (const char* v : {"FAKE_HD_INIT_FAIL", "FAKE_HD_CALIBRATION", "FAKE_HD_FAIL_AFTER_FRAMES",
                          "FAKE_HD_POSITION", "FAKE_HD_VELOCITY", "FAKE_HD_BUTTONS"})
      unsetenv(v);
  }
  void TearDown() override { tofu_device_close(dev_); }
  tofu_device_state read(tofu_status expected = TOFU_OK) {
    tofu_device_state s{};
    s.struct_size = sizeof s;
    EXPECT_EQ(tofu_device_read_state(dev_, &s), expected) << tofu_last_error();
    return s;
  }
  static void wait_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }
  tofu_device* dev_ = nullptr;
};

TEST_F(Phantom, ConvertsMillimetresToMetresAndReadsButtons) {
  ScopedEnv p("FAKE_HD_POSITION", "12.5,40,-7");
  ScopedEnv b("FAKE_HD_BUTTONS", "3");
  ASSERT_EQ(tofu_device_open("phantom", kConfig.c_str(), &dev_), TOFU_OK) << tofu_last_error();
  tofu_device_info info{};
  info.struct_size = sizeof info;
  ASSERT_EQ(tofu_device_get_info(dev_, &info), TOFU_OK);
  EXPECT_DOUBLE_EQ(info.max_force, 3.3);
  EXPECT_DOUBLE_EQ(info.nominal_rate, 1000);
  EXPECT_NEAR(info.workspace_min[0], -0.08, 1e-12);
  EXPECT_NEAR(info.workspace_max[1], 0.06, 1e-12);
  EXPECT_NEAR(info.workspace_max[2], 0.035, 1e-12);
  ASSERT_EQ(tofu_device_start(dev_), TOFU_OK) << tofu_last_error();
  tofu_device_state s = read();
  EXPECT_NEAR(s.position[0], 0.0125, 1e-12);
  EXPECT_NEAR(s.position[1], 0.040, 1e-12);
  EXPECT_NEAR(s.position[2], -0.007, 1e-12);
  EXPECT_EQ(s.buttons, 3u);
  // The fake's stylus is turned 90 degrees about +Y.
  EXPECT_NEAR(s.orientation[0], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(s.orientation[1], 0.0, 1e-12);
  EXPECT_NEAR(s.orientation[2], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(s.orientation[3], 0.0, 1e-12);
}

TEST_F(Phantom, VelocityIsInMetresPerSecondAndOffsetScaleApply) {
  ScopedEnv p("FAKE_HD_POSITION", "10,20,30");
  ScopedEnv v("FAKE_HD_VELOCITY", "0,-50,0");
  const std::string config = std::string("{\"library_path\": \"") + TOFU_TEST_FAKE_HD +
                             "\", \"offset\": [0, 0.015, 0], \"scale\": 0.5}";
  ASSERT_EQ(tofu_device_open("phantom", config.c_str(), &dev_), TOFU_OK) << tofu_last_error();
  ASSERT_EQ(tofu_device_start(dev_), TOFU_OK) << tofu_last_error();
  tofu_device_state s = read();
  EXPECT_NEAR(s.velocity[1], -0.025, 1e-12);  // 0.5 * 50 mm/s
  EXPECT_NEAR(s.position[0], 0.005, 1e-12);
  // y = 0.015 + 0.5 * (20 mm - 50 mm/s * t): the stylus moves down.
  EXPECT_LE(s.position[1], 0.025 + 1e-12);
  EXPECT_GT(s.position[1], 0.015);
  // The fake's servo thread moves it on; on a busy machine it may take a
  // while to run (a minute is a hang, not a speed limit).
  tofu_device_state later = s;
  for (int i = 0; i < 60000 && later.position[1] == s.position[1]; ++i) {
    wait_ms(1);
    later = read();
  }
  EXPECT_LT(later.position[1], s.position[1]);
  EXPECT_GT(later.timestamp, s.timestamp);
}

TEST_F(Phantom, SendsForcesInNewtonsAndZeroOnStop) {
  FakeHooks hooks;
  ASSERT_NE(hooks.last_force, nullptr);
  ASSERT_EQ(tofu_device_open("phantom", kConfig.c_str(), &dev_), TOFU_OK) << tofu_last_error();
  ASSERT_EQ(tofu_device_start(dev_), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(hooks.force_output(), 1);
  ASSERT_EQ(tofu_device_set_force_rate_limit(dev_, 0), TOFU_OK);  // the plugin's units, not the ramp
  const double f[3] = {0.5, 1.25, -0.75};
  ASSERT_EQ(tofu_device_write_force(dev_, f), TOFU_OK);
  double got[3] = {0, 0, 0};
  for (int i = 0; i < 60000 && got[1] != 1.25; ++i) {  // the fake's servo applies it (a minute: a hang)
    wait_ms(1);
    hooks.last_force(got);
  }
  EXPECT_DOUBLE_EQ(got[0], 0.5);
  EXPECT_DOUBLE_EQ(got[1], 1.25);
  EXPECT_DOUBLE_EQ(got[2], -0.75);
  EXPECT_GT(hooks.frames(), 0);
  ASSERT_EQ(tofu_device_stop(dev_), TOFU_OK) << tofu_last_error();
  hooks.last_force(got);
  EXPECT_EQ(got[0], 0.0);
  EXPECT_EQ(got[1], 0.0);
  EXPECT_EQ(got[2], 0.0);
}

TEST_F(Phantom, InitFailureIsAClearDeviceError) {
  ScopedEnv e("FAKE_HD_INIT_FAIL", "1");
  const std::string config = std::string("{\"library_path\": \"") + TOFU_TEST_FAKE_HD +
                             "\", \"device_name\": \"Left Touch\"}";
  EXPECT_EQ(tofu_device_open("phantom", config.c_str(), &dev_), TOFU_E_DEVICE);
  EXPECT_TRUE(contains(tofu_last_error(), "cannot initialise haptic device 'Left Touch'"))
      << tofu_last_error();
  EXPECT_TRUE(contains(tofu_last_error(), "HD_COMM_CONFIG_ERROR")) << tofu_last_error();
  EXPECT_EQ(dev_, nullptr);
}

TEST_F(Phantom, DefaultDeviceNameIsDefaultPhantom) {
  ScopedEnv e("FAKE_HD_INIT_FAIL", "1");
  EXPECT_EQ(tofu_device_open("phantom", kConfig.c_str(), &dev_), TOFU_E_DEVICE);
  EXPECT_TRUE(contains(tofu_last_error(), "'Default PHANToM'")) << tofu_last_error();
}

TEST_F(Phantom, ManualCalibrationNeededIsReported) {
  ScopedEnv e("FAKE_HD_CALIBRATION", "manual");
  EXPECT_EQ(tofu_device_open("phantom", kConfig.c_str(), &dev_), TOFU_E_DEVICE);
  EXPECT_TRUE(contains(tofu_last_error(), "needs calibration")) << tofu_last_error();
  EXPECT_TRUE(contains(tofu_last_error(), "inkwell")) << tofu_last_error();
}

TEST_F(Phantom, AutomaticCalibrationIsUpdatedOnOpen) {
  FakeHooks hooks;
  ScopedEnv e("FAKE_HD_CALIBRATION", "update");
  ASSERT_EQ(tofu_device_open("phantom", kConfig.c_str(), &dev_), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(hooks.calibration_updated(), 1);
  tofu_device_close(dev_);
  dev_ = nullptr;
  const std::string config = std::string("{\"library_path\": \"") + TOFU_TEST_FAKE_HD +
                             "\", \"auto_calibrate\": false}";
  EXPECT_EQ(tofu_device_open("phantom", config.c_str(), &dev_), TOFU_E_DEVICE);
  EXPECT_TRUE(contains(tofu_last_error(), "needs calibration (update)")) << tofu_last_error();
}

TEST_F(Phantom, SchedulerErrorMidRunStopsTheDeviceWithAMessage) {
  ScopedEnv e("FAKE_HD_FAIL_AFTER_FRAMES", "30");
  ASSERT_EQ(tofu_device_open("phantom", kConfig.c_str(), &dev_), TOFU_OK) << tofu_last_error();
  ASSERT_EQ(tofu_device_start(dev_), TOFU_OK) << tofu_last_error();
  tofu_device_state good = read();
  // Frame 30 fails: read until the failure shows (a minute: a hang).
  tofu_device_state s{};
  s.struct_size = sizeof s;
  tofu_status got = TOFU_OK;
  for (int i = 0; i < 60000 && got == TOFU_OK; ++i) {
    wait_ms(1);
    got = tofu_device_read_state(dev_, &s);
  }
  ASSERT_EQ(got, TOFU_E_DEVICE) << tofu_last_error();
  EXPECT_TRUE(contains(tofu_last_error(), "HD_COMM_ERROR")) << tofu_last_error();
  EXPECT_TRUE(contains(tofu_last_error(), "servo")) << tofu_last_error();
  EXPECT_DOUBLE_EQ(s.position[1], good.position[1]);  // the host keeps the last good pose
  const double f[3] = {0, 1, 0};
  EXPECT_EQ(tofu_device_write_force(dev_, f), TOFU_E_DEVICE);
  tofu_device_stats st{};
  st.struct_size = sizeof st;
  ASSERT_EQ(tofu_device_get_stats(dev_, &st), TOFU_OK);
  EXPECT_GE(st.device_errors, 2u);
  EXPECT_EQ(tofu_device_stop(dev_), TOFU_OK) << tofu_last_error();  // orderly teardown still
}

TEST_F(Phantom, RuntimeAbsentFailsAtOnceWithAClearMessage) {
  EXPECT_EQ(tofu_device_open("phantom", "{\"library_path\": \"/nonexistent/libHD.so\"}", &dev_),
            TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), "OpenHaptics runtime (libHD.so) not found"))
      << tofu_last_error();
  // Along the normal search path too, where this machine has no OpenHaptics.
  void* real = dlopen("libHD.so", RTLD_NOW | RTLD_LOCAL);
  if (real != nullptr) {
    dlclose(real);
    GTEST_SKIP() << "a libHD.so is installed here";
  }
  EXPECT_EQ(tofu_device_open("phantom", nullptr, &dev_), TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), "OpenHaptics runtime (libHD.so) not found"))
      << tofu_last_error();
}

TEST_F(Phantom, UnknownConfigKeyIsAParseError) {
  EXPECT_EQ(tofu_device_open("phantom", "{\"device\": \"x\"}", &dev_), TOFU_E_PARSE);
  EXPECT_TRUE(contains(tofu_last_error(), "config.device:")) << tofu_last_error();
}

}  // namespace
