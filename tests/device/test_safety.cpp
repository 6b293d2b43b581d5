// Host-side safety: what reaches a device whatever the caller passes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "device_test_helpers.h"

using device_test::contains;

namespace {

class Safety : public ::testing::Test {
 protected:
  void open(const char* config) {
    device_test::ensure_plugin_path();
    ASSERT_EQ(tofu_device_open("echo", config, &dev_), TOFU_OK) << tofu_last_error();
    ASSERT_EQ(tofu_device_start(dev_), TOFU_OK);
  }
  void TearDown() override { tofu_device_close(dev_); }
  // The echo plugin reports the last force it got as its position.
  tofu_status read(tofu_device_state* s) {
    *s = tofu_device_state{};
    s->struct_size = sizeof *s;
    return tofu_device_read_state(dev_, s);
  }
  tofu_device_stats stats() {
    tofu_device_stats st{};
    st.struct_size = sizeof st;
    EXPECT_EQ(tofu_device_get_stats(dev_, &st), TOFU_OK);
    return st;
  }
  tofu_device* dev_ = nullptr;
};

TEST_F(Safety, NonFiniteForceSendsZeroAndSaysSo) {
  open(nullptr);
  const double good[3] = {1, 2, 0.5};
  ASSERT_EQ(tofu_device_write_force(dev_, good), TOFU_OK);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double bad[3] = {0.1, nan, 0.2};
  EXPECT_EQ(tofu_device_write_force(dev_, bad), TOFU_E_INVALID_ARGUMENT);
  EXPECT_TRUE(contains(tofu_last_error(), "zero force sent")) << tofu_last_error();
  tofu_device_state s;
  ASSERT_EQ(read(&s), TOFU_OK);
  EXPECT_EQ(s.position[0], 0.0);
  EXPECT_EQ(s.position[1], 0.0);
  EXPECT_EQ(s.position[2], 0.0);
  const double bad2[3] = {-inf, 0, 0};
  EXPECT_EQ(tofu_device_write_force(dev_, bad2), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(stats().nonfinite_forces, 2u);
  EXPECT_EQ(stats().writes, 3u);
}

TEST_F(Safety, ForceIsClampedToMaxForceAndCounted) {
  open("{\"max_force\": 2.0}");
  const double big[3] = {0, 6, 8};  // norm 10
  EXPECT_EQ(tofu_device_write_force(dev_, big), TOFU_OK);
  tofu_device_state s;
  ASSERT_EQ(read(&s), TOFU_OK);
  EXPECT_NEAR(s.position[1], 1.2, 1e-12);  // direction kept
  EXPECT_NEAR(s.position[2], 1.6, 1e-12);
  const double ok[3] = {0, 1.9, 0};
  EXPECT_EQ(tofu_device_write_force(dev_, ok), TOFU_OK);
  ASSERT_EQ(read(&s), TOFU_OK);
  EXPECT_DOUBLE_EQ(s.position[1], 1.9);
  tofu_device_stats st = stats();
  EXPECT_EQ(st.clamped_forces, 1u);
  EXPECT_DOUBLE_EQ(st.last_force_sent[1], 1.9);
}

TEST_F(Safety, OptionalRateLimitBoundsTheChangePerWrite) {
  open(nullptr);
  ASSERT_EQ(tofu_device_set_force_rate_limit(dev_, 0.25), TOFU_OK);
  const double f[3] = {1, 0, 0};
  tofu_device_state s;
  for (double expected : {0.25, 0.5, 0.75, 1.0, 1.0}) {
    ASSERT_EQ(tofu_device_write_force(dev_, f), TOFU_OK);
    ASSERT_EQ(read(&s), TOFU_OK);
    EXPECT_NEAR(s.position[0], expected, 1e-12);
  }
  EXPECT_EQ(stats().rate_limited_forces, 3u);
  EXPECT_EQ(tofu_device_set_force_rate_limit(dev_, -1), TOFU_E_INVALID_ARGUMENT);
}

TEST_F(Safety, NonFinitePoseIsRejectedAndTheLastGoodOneKept) {
  open("{\"nan_pose_after\": 1}");
  const double f[3] = {0.3, 0.2, 0.1};
  ASSERT_EQ(tofu_device_write_force(dev_, f), TOFU_OK);
  tofu_device_state s;
  ASSERT_EQ(read(&s), TOFU_OK);  // the first read is good
  EXPECT_DOUBLE_EQ(s.position[1], 0.2);
  const double g[3] = {1, 1, 1};
  ASSERT_EQ(tofu_device_write_force(dev_, g), TOFU_OK);
  EXPECT_EQ(read(&s), TOFU_E_DEVICE);  // NaN from now on
  EXPECT_TRUE(contains(tofu_last_error(), "non-finite pose")) << tofu_last_error();
  EXPECT_DOUBLE_EQ(s.position[0], 0.3);
  EXPECT_DOUBLE_EQ(s.position[1], 0.2);
  EXPECT_FALSE(std::isnan(s.position[1]));
  EXPECT_EQ(read(&s), TOFU_E_DEVICE);
  EXPECT_EQ(stats().rejected_poses, 2u);
  EXPECT_EQ(stats().reads, 1u);
}

TEST_F(Safety, ReadAndWriteNeedAStartedDevice) {
  device_test::ensure_plugin_path();
  ASSERT_EQ(tofu_device_open("echo", nullptr, &dev_), TOFU_OK);
  tofu_device_state s;
  EXPECT_EQ(read(&s), TOFU_E_STATE);
  const double f[3] = {0, 0, 0};
  EXPECT_EQ(tofu_device_write_force(dev_, f), TOFU_E_STATE);
  ASSERT_EQ(tofu_device_start(dev_), TOFU_OK);
  EXPECT_EQ(tofu_device_start(dev_), TOFU_E_STATE);
  EXPECT_EQ(tofu_device_stop(dev_), TOFU_OK);
  EXPECT_EQ(tofu_device_stop(dev_), TOFU_OK);
}

TEST_F(Safety, StopSendsZeroForce) {
  open(nullptr);
  const double f[3] = {1, 1, 1};
  ASSERT_EQ(tofu_device_write_force(dev_, f), TOFU_OK);
  ASSERT_EQ(tofu_device_stop(dev_), TOFU_OK);
  ASSERT_EQ(tofu_device_start(dev_), TOFU_OK);
  tofu_device_state s;
  ASSERT_EQ(read(&s), TOFU_OK);
  EXPECT_EQ(s.position[0], 0.0);
}

}  // namespace
