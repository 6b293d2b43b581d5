// The runner: the cube press with the simulated device, whole snapshots for
// a concurrent reader, start/stop/start, destroy while running, overruns.
// Functional checks only: no assertion here depends on the machine's speed
// (the achieved rate, jitter and overruns are bench/bench_runner.cpp's).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "device_test_helpers.h"

namespace {

const char* kPress =
    R"({"mode": "script", "press": {"start": [0, 0.031, 0], "speed": 0.001, "depth": 0.031}})";

class Runner : public ::testing::Test {
 protected:
  void SetUp() override {
    device_test::ensure_plugin_path();
    tofu_mesh_def md = tofu_mesh_def_default();
    ASSERT_EQ(tofu_mesh_build(&md, &mesh_), TOFU_OK) << tofu_last_error();
    tofu_world_def wd = tofu_world_def_paper();
    ASSERT_EQ(tofu_world_create(mesh_, &wd, &world_), TOFU_OK) << tofu_last_error();
    tofu_tool_def stick = tofu_tool_round_stick();
    ASSERT_EQ(tofu_world_set_tool(world_, &stick), TOFU_OK) << tofu_last_error();
    ASSERT_EQ(tofu_device_open("simulated", kPress, &dev_), TOFU_OK) << tofu_last_error();
    tofu_runner_def rd = tofu_runner_def_default();
    ASSERT_EQ(tofu_runner_create(world_, dev_, &rd, &runner_), TOFU_OK) << tofu_last_error();
  }
  void TearDown() override {
    tofu_runner_destroy(runner_);
    tofu_device_close(dev_);
    tofu_world_destroy(world_);
    tofu_mesh_destroy(mesh_);
    runner_ = nullptr;
    dev_ = nullptr;
    world_ = nullptr;
    mesh_ = nullptr;
  }
  tofu_runner_stats stats() {
    tofu_runner_stats s{};
    s.struct_size = sizeof s;
    EXPECT_EQ(tofu_runner_get_stats(runner_, &s), TOFU_OK);
    return s;
  }

  tofu_mesh* mesh_ = nullptr;
  tofu_world* world_ = nullptr;
  tofu_device* dev_ = nullptr;
  tofu_runner* runner_ = nullptr;
};

// Where the press puts the tool at servo tick n (1-based): the device's
// clock advances 1 ms per read, one read per tick.
double press_y(uint64_t runner_tick) {
  return std::max(0.0, 0.031 - 0.001 * 1e-3 * static_cast<double>(runner_tick - 1));
}

// Runs the press with a renderer-like reader taking snapshots as fast as it
// can and checking each one is whole, until the servo has run `ticks` ticks
// and the reader has taken `snapshots` snapshots. No figure here depends on
// the machine's speed: a loaded machine only takes longer (the timing
// itself is measured by bench/bench_runner.cpp).
struct Measured {
  tofu_runner_stats while_running;
  int taken, bad;
};

// Polls until done() or a minute has gone by (a hang, not a speed limit).
template <class F>
bool wait_for(F done) {
  for (int i = 0; i < 60000; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return done();
}

Measured run_with_reader(tofu_runner* runner, size_t nodes, uint64_t ticks, int snapshots) {
  std::atomic<bool> done{false};
  std::atomic<int> taken{0}, bad{0};
  std::thread reader([&] {
    std::vector<double> positions(3 * nodes);
    tofu_snapshot snap = tofu_snapshot_default();
    snap.positions = positions.data();
    snap.node_capacity = nodes;
    std::vector<uint8_t> alive;
    uint64_t last_tick = 0;
    while (!done.load()) {
      if (alive.empty()) {  // learn the spring count first
        tofu_snapshot probe = tofu_snapshot_default();
        if (tofu_runner_snapshot(runner, &probe) != TOFU_OK) ++bad;
        alive.resize(probe.spring_count);
        snap.spring_alive = alive.data();
        snap.spring_capacity = alive.size();
      }
      if (tofu_runner_snapshot(runner, &snap) != TOFU_OK) ++bad;
      if (snap.runner_tick > 0) {
        ++taken;
        const bool whole = snap.checksum == tofu_snapshot_checksum(&snap) &&
                           snap.report.tick == snap.tick && snap.tick >= last_tick &&
                           std::fabs(snap.tool_position[1] - press_y(snap.runner_tick)) < 1e-12 &&
                           std::fabs(snap.report.time - 1e-3 * static_cast<double>(snap.tick)) < 1e-9;
        if (!whole) ++bad;
        last_tick = snap.tick;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
  });
  Measured m{};
  m.while_running.struct_size = sizeof m.while_running;
  EXPECT_EQ(tofu_runner_start(runner), TOFU_OK) << tofu_last_error();
  EXPECT_TRUE(wait_for([&] {
    tofu_runner_get_stats(runner, &m.while_running);
    return m.while_running.ticks >= ticks && taken.load() >= snapshots;
  })) << "the runner made no progress";
  EXPECT_EQ(tofu_runner_stop(runner), TOFU_OK) << tofu_last_error();
  done = true;
  reader.join();
  m.taken = taken.load();
  m.bad = bad.load();
  return m;
}

TEST_F(Runner, CubePressGivesWholeSnapshotsAndCountsThatAddUp) {
  const size_t nodes = tofu_world_node_count(world_);
  const Measured m = run_with_reader(runner_, nodes, 1000, 100);
  EXPECT_EQ(m.bad, 0);
  EXPECT_GE(m.taken, 100);
  EXPECT_EQ(m.while_running.running, 1);

  // The counts add up: one device read, one world tick and one published
  // snapshot per servo tick; every tick wrote a force, and the stop's
  // ramp-down wrote more.
  const tofu_runner_stats s = stats();
  EXPECT_EQ(s.running, 0);
  EXPECT_GE(s.ticks, 1000u);
  EXPECT_EQ(s.device_errors, 0u);
  EXPECT_EQ(s.world_errors, 0u);
  EXPECT_GE(s.missed_periods, s.overruns);  // each overrun skips at least one deadline
  tofu_step_report report{};
  report.struct_size = sizeof report;
  ASSERT_EQ(tofu_world_get_report(world_, &report), TOFU_OK);
  EXPECT_EQ(report.tick, s.ticks);
  tofu_device_stats ds{};
  ds.struct_size = sizeof ds;
  ASSERT_EQ(tofu_device_get_stats(dev_, &ds), TOFU_OK);
  EXPECT_EQ(ds.reads, s.ticks);
  EXPECT_GE(ds.writes, s.ticks);

  // The last snapshot: after stop it is the last tick, force as sent.
  tofu_snapshot last = tofu_snapshot_default();
  ASSERT_EQ(tofu_runner_snapshot(runner_, &last), TOFU_OK);
  EXPECT_EQ(last.runner_tick, s.ticks);
  EXPECT_EQ(last.tick, s.ticks);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(last.force_sent[i]));
  const double* f = last.report.tool_force_filtered;
  const double norm = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  const double k = norm > 3.3 ? 3.3 / norm : 1.0;  // the device's clamp
  // Object on tool = force to the hand (unless the watchdog saw a device
  // call stall, on a very busy machine, and the ramp restarted from zero).
  if (s.stalls == 0) {
    EXPECT_NEAR(last.force_sent[1], k * f[1], 1e-12);
  }
  // Stopped: zero force left on the device.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(ds.last_force_sent[i], 0.0);
}

TEST_F(Runner, StartStopStart) {
  ASSERT_EQ(tofu_runner_start(runner_), TOFU_OK) << tofu_last_error();
  EXPECT_EQ(tofu_runner_start(runner_), TOFU_E_STATE);
  ASSERT_TRUE(wait_for([&] { return stats().ticks >= 10; }));
  ASSERT_EQ(tofu_runner_stop(runner_), TOFU_OK);
  EXPECT_EQ(tofu_runner_stop(runner_), TOFU_OK);  // again: fine
  const uint64_t min_ticks = 10;
  const uint64_t first = stats().ticks;
  EXPECT_GE(first, min_ticks);
  tofu_step_report r1{};
  r1.struct_size = sizeof r1;
  ASSERT_EQ(tofu_world_get_report(world_, &r1), TOFU_OK);
  EXPECT_EQ(r1.tick, first);
  // The device was started by the runner and is stopped again.
  ASSERT_EQ(tofu_device_start(dev_), TOFU_OK);
  ASSERT_EQ(tofu_device_stop(dev_), TOFU_OK);

  ASSERT_EQ(tofu_runner_start(runner_), TOFU_OK) << tofu_last_error();
  ASSERT_TRUE(wait_for([&] { return stats().ticks >= 10; }));
  ASSERT_EQ(tofu_runner_stop(runner_), TOFU_OK);
  const uint64_t second = stats().ticks;  // stats restart with each start
  EXPECT_GE(second, min_ticks);
  tofu_step_report r2{};
  r2.struct_size = sizeof r2;
  ASSERT_EQ(tofu_world_get_report(world_, &r2), TOFU_OK);
  EXPECT_EQ(r2.tick, first + second);  // the world goes on where it stopped
}

TEST_F(Runner, DestroyingARunningRunnerStopsItCleanly) {
  ASSERT_EQ(tofu_runner_start(runner_), TOFU_OK) << tofu_last_error();
  ASSERT_TRUE(wait_for([&] { return stats().ticks >= 10; }));
  tofu_runner_destroy(runner_);
  runner_ = nullptr;
  tofu_device_stats ds{};
  ds.struct_size = sizeof ds;
  ASSERT_EQ(tofu_device_get_stats(dev_, &ds), TOFU_OK);
  EXPECT_EQ(ds.last_force_sent[0], 0.0);  // zero force left on the device
  EXPECT_EQ(ds.last_force_sent[1], 0.0);
  EXPECT_EQ(tofu_device_start(dev_), TOFU_OK);  // it was stopped
}

// A device that stalls 2.5 ms every 40th read: each stall overruns, and the
// runner must skip the missed deadlines, never run ticks back to back. Both
// hold on any machine: a stall of 2.5 ms always spans two deadlines, and a
// runner that skips starts its next-but-one tick at least one period after
// a tick ends (the echo device checks that at every read), where one that
// caught up would run the ticks after a stall back to back.
TEST_F(Runner, OverrunsSkipDeadlinesAndNeverBurst) {
  tofu_device* slow = nullptr;
  ASSERT_EQ(tofu_device_open("echo", R"({"position_offset": [0, 0.1, 0], "stall_every": 40,
                                         "stall_us": 2500, "burst_period": 0.000999})",
                             &slow),
            TOFU_OK)
      << tofu_last_error();
  tofu_runner* r = nullptr;
  ASSERT_EQ(tofu_runner_create(world_, slow, nullptr, &r), TOFU_OK) << tofu_last_error();
  ASSERT_EQ(tofu_runner_start(r), TOFU_OK);
  tofu_runner_stats s{};
  s.struct_size = sizeof s;
  EXPECT_TRUE(wait_for([&] {
    tofu_runner_get_stats(r, &s);
    return s.ticks >= 400;
  })) << "the runner made no progress";
  tofu_runner_destroy(r);  // stops it, and the device it started

  // The echo device's count of reads that came too soon, in velocity[2].
  ASSERT_EQ(tofu_device_start(slow), TOFU_OK);
  tofu_device_state st{};
  st.struct_size = sizeof st;
  ASSERT_EQ(tofu_device_read_state(slow, &st), TOFU_OK) << tofu_last_error();
  tofu_device_close(slow);

  const uint64_t stalls = s.ticks / 40;  // every 40th read stalls
  EXPECT_GE(stalls, 10u);
  EXPECT_GE(s.overruns, stalls);            // (the machine may add its own)
  EXPECT_GE(s.missed_periods, 2 * stalls);  // a 2.5 ms tick skips 2 deadlines
  EXPECT_GE(s.missed_periods, s.overruns);
  EXPECT_EQ(s.device_errors, 0u);
  EXPECT_EQ(st.velocity[2], 0.0) << "ticks ran back to back after stalls";
}

// A device that starts sending NaN poses: counted, the last good pose kept.
TEST_F(Runner, RejectedPosesAreCountedAndTheToolStaysPut) {
  tofu_device* bad = nullptr;
  ASSERT_EQ(tofu_device_open("echo", R"({"position_offset": [0, 0.1, 0], "nan_pose_after": 20})", &bad),
            TOFU_OK);
  tofu_runner* r = nullptr;
  ASSERT_EQ(tofu_runner_create(world_, bad, nullptr, &r), TOFU_OK) << tofu_last_error();
  ASSERT_EQ(tofu_runner_start(r), TOFU_OK);
  tofu_runner_stats s{};
  s.struct_size = sizeof s;
  EXPECT_TRUE(wait_for([&] {
    tofu_runner_get_stats(r, &s);
    return s.ticks >= 40;
  }));
  tofu_snapshot snap = tofu_snapshot_default();
  ASSERT_EQ(tofu_runner_snapshot(r, &snap), TOFU_OK);
  char message[512];
  ASSERT_EQ(tofu_runner_last_error(r, message, sizeof message), TOFU_OK);
  tofu_runner_destroy(r);
  tofu_device_close(bad);
  EXPECT_GT(s.device_errors, 0u);
  EXPECT_EQ(s.world_errors, 0u);
  EXPECT_TRUE(device_test::contains(message, "non-finite pose")) << message;
  EXPECT_DOUBLE_EQ(snap.tool_position[1], 0.1);
  double tool[3];
  ASSERT_EQ(tofu_world_get_tool_pose(world_, tool, nullptr), TOFU_OK);
  EXPECT_DOUBLE_EQ(tool[1], 0.1);
}

// A device whose read_state blocks (here: while a file exists). The
// watchdog counts the stall and sends zero force while the call is still
// blocked; stop returns while it still blocks (without the watchdog it
// would wait for the call: the helper thread releases it after a minute,
// and the test checks stop came back before that); the device is busy
// until the call returns and usable again after.
TEST_F(Runner, AHungDeviceIsCaughtByTheWatchdogAndStopReturns) {
  const std::string dir = device_test::scratch_dir("hung_device");
  const std::string flag = dir + "/block";
  tofu_device* hung = nullptr;
  const std::string config = R"({"position_offset": [0, 0.1, 0], "block_while_file": ")" + flag + "\"}";
  ASSERT_EQ(tofu_device_open("echo", config.c_str(), &hung), TOFU_OK) << tofu_last_error();
  tofu_runner* r = nullptr;
  ASSERT_EQ(tofu_runner_create(world_, hung, nullptr, &r), TOFU_OK) << tofu_last_error();
  ASSERT_EQ(tofu_runner_start(r), TOFU_OK);
  tofu_runner_stats s{};
  s.struct_size = sizeof s;
  ASSERT_TRUE(wait_for([&] {
    tofu_runner_get_stats(r, &s);
    return s.ticks >= 20;
  }));
  { std::ofstream(flag) << "block\n"; }  // the next read blocks
  EXPECT_TRUE(wait_for([&] {
    tofu_runner_get_stats(r, &s);
    return s.stalls >= 1;
  })) << "the watchdog did not see the stall";
  EXPECT_EQ(s.running, 1);
  EXPECT_EQ(s.stalls, 1u);
  tofu_device_stats ds{};
  ds.struct_size = sizeof ds;
  ASSERT_EQ(tofu_device_get_stats(hung, &ds), TOFU_OK);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(ds.last_force_sent[i], 0.0);  // zero sent while blocked

  std::atomic<bool> stop_returned{false}, released_late{false};
  std::thread fallback([&] {
    for (int i = 0; i < 600 && !stop_returned.load(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!stop_returned.load()) {
      released_late = true;
      std::remove(flag.c_str());
    }
  });
  EXPECT_EQ(tofu_runner_stop(r), TOFU_E_DEVICE);
  stop_returned = true;
  const bool late = released_late.load();
  fallback.join();
  EXPECT_FALSE(late) << "tofu_runner_stop waited for the blocked device call";
  EXPECT_TRUE(device_test::contains(tofu_last_error(), "has not returned")) << tofu_last_error();
  ASSERT_EQ(tofu_runner_get_stats(r, &s), TOFU_OK);
  EXPECT_EQ(s.running, 0);
  EXPECT_EQ(s.stalls, 1u);
  char message[512];
  ASSERT_EQ(tofu_runner_last_error(r, message, sizeof message), TOFU_OK);
  EXPECT_TRUE(device_test::contains(message, "watchdog")) << message;
  const uint64_t world_tick = s.ticks;

  // Busy while the call blocks: refused, not raced.
  tofu_device_state st{};
  st.struct_size = sizeof st;
  if (!late) {
    EXPECT_EQ(tofu_device_read_state(hung, &st), TOFU_E_STATE);
    EXPECT_TRUE(device_test::contains(tofu_last_error(), "still blocked")) << tofu_last_error();
    EXPECT_EQ(tofu_runner_start(r), TOFU_E_STATE);
  }
  std::remove(flag.c_str());
  EXPECT_TRUE(wait_for([&] { return tofu_device_read_state(hung, &st) != TOFU_E_STATE; }));
  // The servo ended when the call returned, without ticking the world again.
  tofu_step_report report{};
  report.struct_size = sizeof report;
  ASSERT_EQ(tofu_world_get_report(world_, &report), TOFU_OK);
  EXPECT_EQ(report.tick, world_tick);
  tofu_runner_destroy(r);
  tofu_device_close(hung);
}

// Closing a device whose call is still blocked: the call closes it when it
// returns (no use after free, nothing leaked: run it under ASan).
TEST_F(Runner, ClosingAHungDeviceIsDoneWhenItsCallReturns) {
  const std::string dir = device_test::scratch_dir("hung_close");
  const std::string flag = dir + "/block";
  { std::ofstream(flag) << "block\n"; }
  tofu_device* hung = nullptr;
  const std::string gone = dir + "/destroyed";
  const std::string config = R"({"block_while_file": ")" + flag + R"(", "destroyed_file": ")" + gone + "\"}";
  ASSERT_EQ(tofu_device_open("echo", config.c_str(), &hung), TOFU_OK) << tofu_last_error();
  tofu_runner* r = nullptr;
  ASSERT_EQ(tofu_runner_create(world_, hung, nullptr, &r), TOFU_OK) << tofu_last_error();
  ASSERT_EQ(tofu_runner_start(r), TOFU_OK);
  tofu_runner_stats s{};
  s.struct_size = sizeof s;
  EXPECT_TRUE(wait_for([&] {
    tofu_runner_get_stats(r, &s);
    return s.stalls >= 1;
  })) << "the watchdog did not see the stall";
  EXPECT_EQ(tofu_runner_stop(r), TOFU_E_DEVICE);
  tofu_runner_destroy(r);
  tofu_device_close(hung);  // deferred
  struct stat st;
  EXPECT_NE(stat(gone.c_str(), &st), 0) << "closed while its call was blocked";
  std::remove(flag.c_str());
  EXPECT_TRUE(wait_for([&] { return stat(gone.c_str(), &st) == 0; })) << "never closed";
}

TEST_F(Runner, SnapshotBuffersMustBeLargeEnough) {
  tofu_snapshot snap = tofu_snapshot_default();
  ASSERT_EQ(tofu_runner_snapshot(runner_, &snap), TOFU_OK);  // no arrays: sizes only
  EXPECT_EQ(snap.node_count, tofu_world_node_count(world_));
  EXPECT_GT(snap.spring_count, 0u);
  EXPECT_EQ(snap.runner_tick, 0u);  // nothing published yet
  std::vector<double> small(3);
  snap.positions = small.data();
  snap.node_capacity = 1;
  EXPECT_EQ(tofu_runner_snapshot(runner_, &snap), TOFU_E_INVALID_ARGUMENT);
  snap.struct_size = 2;  // no room even for struct_size
  EXPECT_EQ(tofu_runner_snapshot(runner_, &snap), TOFU_E_INVALID_ARGUMENT);
}

TEST_F(Runner, BadDefinitionsAreRefused) {
  tofu_runner* r = nullptr;
  tofu_runner_def d = tofu_runner_def_default();
  d.period = -1;
  EXPECT_EQ(tofu_runner_create(world_, dev_, &d, &r), TOFU_E_INVALID_ARGUMENT);
  d = tofu_runner_def_default();
  d.force_scale = NAN;
  EXPECT_EQ(tofu_runner_create(world_, dev_, &d, &r), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_runner_create(nullptr, dev_, nullptr, &r), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(r, nullptr);
}

TEST_F(Runner, PrefetchLeadOutsideHalfAPeriodIsRefused) {
  for (double lead : {-0.1, 0.51, double(NAN), double(INFINITY)}) {
    tofu_runner* r = nullptr;
    tofu_runner_def d = tofu_runner_def_default();
    d.prefetch_lead = lead;
    EXPECT_EQ(tofu_runner_create(world_, dev_, &d, &r), TOFU_E_INVALID_ARGUMENT) << lead;
    EXPECT_NE(std::string(tofu_last_error()).find("prefetch_lead must be in [0, 0.5] periods"),
              std::string::npos)
        << tofu_last_error();
    EXPECT_EQ(r, nullptr);
  }
}

// Waking early to read the world into the caches changes no result: a
// runner without it and one with half a period of it tick the world alike.
TEST_F(Runner, EveryPrefetchLeadServesTheWorld) {
  for (double lead : {0.0, 0.5}) {
    tofu_runner* r = nullptr;
    tofu_runner_def d = tofu_runner_def_default();
    d.prefetch_lead = lead;
    ASSERT_EQ(tofu_runner_create(world_, dev_, &d, &r), TOFU_OK) << tofu_last_error();
    tofu_step_report before{};
    before.struct_size = sizeof before;
    ASSERT_EQ(tofu_world_get_report(world_, &before), TOFU_OK);
    ASSERT_EQ(tofu_runner_start(r), TOFU_OK) << tofu_last_error();
    tofu_runner_stats s{};
    s.struct_size = sizeof s;
    EXPECT_TRUE(wait_for([&] {
      tofu_runner_get_stats(r, &s);
      return s.ticks >= 20;
    })) << "no progress with prefetch_lead " << lead;
    ASSERT_EQ(tofu_runner_stop(r), TOFU_OK);
    tofu_runner_get_stats(r, &s);
    tofu_step_report after{};
    after.struct_size = sizeof after;
    ASSERT_EQ(tofu_world_get_report(world_, &after), TOFU_OK);
    EXPECT_EQ(after.tick, before.tick + s.ticks);
    EXPECT_EQ(s.world_errors, 0u);
    // The work per tick's quantiles: ordered, and within the largest tick's bin.
    EXPECT_GT(s.tick_p50_us, 0.0);
    EXPECT_LE(s.tick_p50_us, s.tick_p99_us);
    EXPECT_LE(s.tick_p99_us, std::floor(s.tick_max_us) + 0.5);
    tofu_runner_destroy(r);
  }
}

}  // namespace
