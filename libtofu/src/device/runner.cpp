// tofu_runner: one world and one device on a real-time servo thread.
//
// Each period: read the device, set the tool's target, tick the world once,
// write the filtered reaction force, publish a snapshot. Deadlines are
// absolute on CLOCK_MONOTONIC; on an overrun the missed deadlines are
// skipped (see tofu_device.h), never made up in a burst.
//
// The watchdog (docs/devices.md): a second thread that finds the servo
// blocked in a device call for longer than the stall limit, counts the
// stall and sends zero force; tofu_runner_stop gives up on a servo blocked
// that long and returns (the thread is left to end when the call returns,
// touching nothing of the runner or the world then).
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <thread>

#include "core/abi.h"
#include "core/error.h"
#include "device/device.h"
#include "device/snapshot_buffer.h"
#include "device/timing_stats.h"
#include "sim/warm_up.h"
#include "tofu/tofu_device.h"

namespace {

int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void sleep_until_ns(int64_t t) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(t / 1000000000);
  ts.tv_nsec = static_cast<long>(t % 1000000000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// The checksum of tofu_snapshot_checksum, over raw arrays.
uint64_t checksum_of(uint64_t tick, const double* positions, size_t node_count,
                     const uint8_t* alive, size_t spring_count) {
  const uint64_t prime = 0x100000001b3ull;
  uint64_t h = 0xcbf29ce484222325ull ^ tick;
  for (size_t i = 0; i < 3 * node_count; ++i) {
    uint64_t w;
    std::memcpy(&w, &positions[i], sizeof w);
    h = (h ^ w) * prime;
  }
  for (size_t i = 0; i < spring_count; i += 8) {
    uint64_t w = 0;
    std::memcpy(&w, alive + i, std::min<size_t>(8, spring_count - i));
    h = (h ^ w) * prime;
  }
  return h;
}

// What the servo thread shares with stop and the watchdog, and keeps alive
// after an abandoned runner is destroyed. `call` is the start (ns) of the
// device call the servo is in, 0 outside one, or one of the marks below.
struct ServoShared {
  static constexpr int64_t kStalled = -1;    // the watchdog sent zero during this call
  static constexpr int64_t kAbandoned = -2;  // stop gave up: on return, touch nothing, end
  std::atomic<int64_t> call{0};
  std::mutex zero_mutex;  // held while a zero is sent from outside the servo
  std::atomic<bool> exited{false};
};

}  // namespace

struct tofu_runner {
  tofu_world* world = nullptr;
  tofu_device* device = nullptr;
  tofu_runner_def def{};
  int64_t period_ns = 0;
  int64_t prefetch_lead_ns = 0;
  int64_t stall_limit_ns = 0;  // max(kStallLimitMin, kStallPeriods periods)
  size_t node_count = 0, spring_count = 0;

  std::thread thread;
  std::shared_ptr<ServoShared> shared;
  std::thread watchdog_thread;
  std::mutex watchdog_mutex;
  std::condition_variable watchdog_cv;
  bool watchdog_stop = false;
  std::atomic<uint64_t> stalls{0};   // written by the watchdog, then by stop
  std::atomic<bool> running{false};  // the servo loops while set
  bool started_device = false;       // runner start started the device
  std::atomic<int> realtime{0};

  tofu::TimingStats stats;
  tofu::SnapshotBuffer snapshots;
  std::mutex reader_mutex;           // readers only; the servo never takes it
  uint64_t runner_tick = 0;          // servo thread's

  std::mutex error_mutex;            // try_lock on the servo side
  char last_error[512] = "";

  void note_error(std::atomic<uint64_t>& counter) {
    tofu::TimingStats::bump(counter);
    if (error_mutex.try_lock()) {  // never wait: a message may be lost, not a tick
      std::snprintf(last_error, sizeof last_error, "%s", tofu_last_error());
      error_mutex.unlock();
    }
  }

  // Sets a message from a thread other than the servo's.
  void note_message(const char* text) {
    std::lock_guard<std::mutex> lock(error_mutex);
    std::snprintf(last_error, sizeof last_error, "%s", text);
  }
  // Marks the call the servo is blocked in, if it is past the stall limit
  // (or already marked, when abandoning); counts it and sends zero the first
  // time. Returns true if the call was marked abandoned.
  bool catch_stall(bool abandon);
  void watchdog();

  bool tick(int64_t wake, ServoShared& sh);  // false: abandoned, touch nothing
  void warm_up(int64_t deadline);            // the world and the snapshot slot into the caches
  bool device_call_done(ServoShared& sh);    // the same
  void servo(const std::shared_ptr<ServoShared>& sh);
};

namespace {
constexpr int64_t kStallLimitMin = 50000000;  // 50 ms
constexpr int64_t kStallPeriods = 5;
}  // namespace

bool tofu_runner::catch_stall(bool abandon) {
  ServoShared& sh = *shared;
  std::lock_guard<std::mutex> lock(sh.zero_mutex);
  int64_t v = sh.call.load(std::memory_order_acquire);
  const bool past_limit = v > 0 && now_ns() - v > stall_limit_ns;
  if (!past_limit && !(abandon && v == ServoShared::kStalled)) return false;
  if (!sh.call.compare_exchange_strong(v, abandon ? ServoShared::kAbandoned : ServoShared::kStalled,
                                       std::memory_order_acq_rel))
    return false;  // the call returned meanwhile
  if (v > 0) {
    stalls.store(stalls.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    tofu::send_zero_force_from_watchdog(device);
    char text[512];
    std::snprintf(text, sizeof text,
                  "device '%s' has not returned from a call for over %.0f ms: zero force sent (watchdog)",
                  device->plugin.table.name, static_cast<double>(stall_limit_ns) * 1e-6);
    note_message(text);
  }
  return abandon;
}

void tofu_runner::watchdog() {
  std::unique_lock<std::mutex> lock(watchdog_mutex);
  const auto every = std::chrono::nanoseconds(stall_limit_ns / 4);
  while (!watchdog_stop) {
    watchdog_cv.wait_for(lock, every);
    if (!watchdog_stop) catch_stall(false);
  }
}

bool tofu_runner::device_call_done(ServoShared& sh) {
  const int64_t v = sh.call.exchange(0, std::memory_order_acq_rel);
  if (v == ServoShared::kAbandoned) return false;
  if (v == ServoShared::kStalled) {
    // Wait for the watchdog's zero to be sent, then ramp up again from it.
    std::lock_guard<std::mutex> lock(sh.zero_mutex);
    tofu::forget_last_force(device);
  }
  return true;
}

bool tofu_runner::tick(int64_t wake, ServoShared& sh) {
  // Read before each call is marked (release): once stop gives up on a
  // blocked call (acquire), the runner may be freed, and nothing of it is
  // read after the mark.
  tofu_device* const dev = device;
  tofu_device_state state{};
  state.struct_size = sizeof state;
  sh.call.store(std::max<int64_t>(1, now_ns()), std::memory_order_release);
  tofu_status s = tofu_device_read_state(dev, &state);
  if (!device_call_done(sh)) return false;
  if (s != TOFU_OK) note_error(stats.device_errors);
  // Before the first good sample there is no pose to follow: leave the tool.
  if (device->have_good) {
    if (tofu_world_set_tool_pose(world, state.position, state.orientation) != TOFU_OK)
      note_error(stats.world_errors);
  }
  if (tofu_world_step(world, 1) != TOFU_OK) note_error(stats.world_errors);
  tofu_step_report report{};
  report.struct_size = sizeof report;
  tofu_world_get_report(world, &report);
  // eq 7: the object's force on the tool is what the hand must feel.
  double force[3];
  for (int i = 0; i < 3; ++i) force[i] = def.force_scale * report.tool_force_filtered[i];
  sh.call.store(std::max<int64_t>(1, now_ns()), std::memory_order_release);
  s = tofu_device_write_force(dev, force);
  if (!device_call_done(sh)) return false;
  if (s != TOFU_OK) note_error(stats.device_errors);

  ++runner_tick;
  tofu::SnapshotSlot& slot = snapshots.back();
  slot.tick = report.tick;
  slot.runner_tick = runner_tick;
  std::memcpy(slot.positions.data(), tofu_world_positions(world), 3 * node_count * sizeof(double));
  if (spring_count > 0)
    std::memcpy(slot.spring_alive.data(), tofu_world_spring_alive(world), spring_count);
  std::memcpy(slot.tool_position, state.position, sizeof slot.tool_position);
  std::memcpy(slot.tool_orientation, state.orientation, sizeof slot.tool_orientation);
  slot.buttons = state.buttons;
  for (int i = 0; i < 3; ++i) slot.force_sent[i] = device->last_force[i];
  slot.report = report;
  slot.checksum = checksum_of(slot.tick, slot.positions.data(), node_count,
                              slot.spring_alive.data(), spring_count);
  snapshots.publish();

  tofu::TimingStats::bump(stats.ticks);
  if (stats.first_ns.load(std::memory_order_relaxed) == 0)
    stats.first_ns.store(static_cast<uint64_t>(wake), std::memory_order_relaxed);
  stats.last_ns.store(static_cast<uint64_t>(wake), std::memory_order_relaxed);
  return true;
}

void tofu_runner::warm_up(int64_t deadline) {
  // Never past the deadline: a world too large for the lead is read in part.
  const int64_t left = deadline - now_ns();
  if (left <= 0 || !tofu::warm_working_set(*world, std::chrono::nanoseconds(left))) return;
  // The slot the next tick fills (the servo's own until it publishes).
  const tofu::SnapshotSlot& slot = snapshots.back();
  uint8_t sum = 0;
  const auto* x = reinterpret_cast<const uint8_t*>(slot.positions.data());
  for (size_t b = 0; b < slot.positions.size() * sizeof(double); b += 64) sum = uint8_t(sum + x[b]);
  for (size_t b = 0; b < slot.spring_alive.size(); b += 64) sum = uint8_t(sum + slot.spring_alive[b]);
  asm volatile("" : : "r"(sum));  // the loads stay
}

void tofu_runner::servo(const std::shared_ptr<ServoShared>& sh) {
  if (def.realtime_priority > 0) {
    sched_param p{};
    p.sched_priority = def.realtime_priority;
    // Silently stay at normal priority without the right (EPERM).
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0)
      realtime.store(1, std::memory_order_relaxed);
  }
  int64_t deadline = now_ns();
  int64_t last_wake = 0, last_deadline = 0;
  while (running.load(std::memory_order_acquire)) {
    if (prefetch_lead_ns > 0) {
      // Other work on the core evicted the world while the servo slept: read
      // it back before the deadline, so the tick does not pay the misses.
      sleep_until_ns(deadline - prefetch_lead_ns);
      warm_up(deadline);
    }
    sleep_until_ns(deadline);
    const int64_t wake = now_ns();
    if (last_wake != 0) {
      // Period jitter: the measured period minus the nominal one (a whole
      // number of periods after a skip).
      stats.add_jitter((wake - last_wake) - (deadline - last_deadline));
    }
    last_wake = wake;
    last_deadline = deadline;

    if (!tick(wake, *sh)) return;  // abandoned: the runner may be gone

    const int64_t end = now_ns();
    stats.add_work(end - wake);
    deadline += period_ns;
    if (end > deadline) {
      // Overrun: skip to the first deadline still ahead, on the same grid.
      const int64_t missed = (end - deadline) / period_ns + 1;
      deadline += missed * period_ns;
      tofu::TimingStats::bump(stats.overruns);
      stats.missed_periods.store(stats.missed_periods.load(std::memory_order_relaxed) +
                                     static_cast<uint64_t>(missed),
                                 std::memory_order_relaxed);
    }
  }
  sh->exited.store(true, std::memory_order_release);
}

extern "C" tofu_runner_def tofu_runner_def_default(void) {
  tofu_runner_def d{};
  d.struct_size = sizeof d;
  d.period = 0.0;
  d.realtime_priority = 80;
  d.force_scale = 1.0;
  d.start_device = 1;
  d.prefetch_lead = 0.1;
  return d;
}

extern "C" tofu_snapshot tofu_snapshot_default(void) {
  tofu_snapshot s{};
  s.struct_size = sizeof s;
  s.tool_orientation[0] = 1.0;
  s.report.struct_size = sizeof s.report;
  return s;
}

extern "C" tofu_status tofu_runner_create(tofu_world* world, tofu_device* device,
                                          const tofu_runner_def* def, tofu_runner** out) {
  TOFU_GUARD_BEGIN
  if (world == nullptr || device == nullptr || out == nullptr)
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "world, device or out is NULL");
  tofu_runner_def d;  // the defaults, then the caller's fields (core/abi.h)
  if (tofu_status s = tofu::read_def(def, tofu_runner_def_default(), "tofu_runner_def", &d); s != TOFU_OK)
    return s;
  if (d.period == 0.0) {
    tofu_world_def wd{};
    wd.struct_size = sizeof wd;
    tofu_status s = tofu_world_get_def(world, &wd);
    if (s != TOFU_OK) return s;
    d.period = wd.time_step;
  }
  if (!(std::isfinite(d.period) && d.period >= 1e-5 && d.period <= 1.0))
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "runner period must be in [10 us, 1 s], got %g s",
                      d.period);
  if (!std::isfinite(d.force_scale))
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "force_scale must be finite, got %g", d.force_scale);
  if (!(std::isfinite(d.prefetch_lead) && d.prefetch_lead >= 0.0 && d.prefetch_lead <= 0.5))
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "prefetch_lead must be in [0, 0.5] periods, got %g",
                      d.prefetch_lead);
  if (d.realtime_priority < 0 || d.realtime_priority > 99)
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "realtime_priority must be in [0, 99], got %d",
                      d.realtime_priority);
  tofu_mesh_info mi{};
  mi.struct_size = sizeof mi;
  tofu_status s = tofu_mesh_get_info(tofu_world_mesh(world), &mi);
  if (s != TOFU_OK) return s;

  auto r = std::make_unique<tofu_runner>();
  r->world = world;
  r->device = device;
  r->def = d;
  r->period_ns = static_cast<int64_t>(std::llround(d.period * 1e9));
  r->prefetch_lead_ns = static_cast<int64_t>(std::llround(d.prefetch_lead * d.period * 1e9));
  r->stall_limit_ns = std::max(kStallLimitMin, kStallPeriods * r->period_ns);
  r->node_count = tofu_world_node_count(world);
  r->spring_count = mi.spring_count;
  r->snapshots.resize(r->node_count, r->spring_count);
  *out = r.release();
  return TOFU_OK;
  TOFU_GUARD_END
}

extern "C" tofu_status tofu_runner_start(tofu_runner* r) {
  TOFU_GUARD_BEGIN
  if (r == nullptr) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "runner is NULL");
  if (r->running.load()) return tofu::fail(TOFU_E_STATE, "runner is already running");
  if (tofu::device_busy(r->device))
    return tofu::fail(TOFU_E_STATE, "device '%s' is still blocked in a call from the last run",
                      r->device->plugin.table.name);
  if (r->def.start_device && !r->device->started) {
    tofu_status s = tofu_device_start(r->device);
    if (s != TOFU_OK) return s;
    r->started_device = true;
  } else if (!r->device->started) {
    return tofu::fail(TOFU_E_STATE, "device is not started and start_device is 0");
  }
  // The ramp from the real write interval, the period (docs/devices.md).
  tofu::bound_force_step_by_interval(r->device, r->def.period);
  r->stats.reset();
  r->realtime.store(0);
  r->runner_tick = 0;
  r->stalls.store(0);
  r->shared = std::make_shared<ServoShared>();
  r->watchdog_stop = false;
  r->running.store(true, std::memory_order_release);
  try {
    std::shared_ptr<ServoShared> sh = r->shared;
    r->thread = std::thread([r, sh] { r->servo(sh); });
    try {
      r->watchdog_thread = std::thread([r] { r->watchdog(); });
    } catch (const std::system_error&) {
      r->running.store(false);
      r->thread.join();
      throw;
    }
  } catch (const std::system_error& e) {
    r->running.store(false);
    if (r->started_device) {
      tofu_device_stop(r->device);
      r->started_device = false;
    }
    return tofu::fail(TOFU_E_STATE, "cannot start the servo thread: %s", e.what());
  }
  return TOFU_OK;
  TOFU_GUARD_END
}

namespace {
bool is_zero(const double f[3]) { return f[0] == 0 && f[1] == 0 && f[2] == 0; }
}  // namespace

extern "C" tofu_status tofu_runner_stop(tofu_runner* r) {
  if (r == nullptr) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "runner is NULL");
  if (!r->thread.joinable()) return TOFU_OK;
  r->running.store(false, std::memory_order_release);
  {
    std::lock_guard<std::mutex> lock(r->watchdog_mutex);
    r->watchdog_stop = true;
  }
  r->watchdog_cv.notify_all();
  r->watchdog_thread.join();
  // The servo ends within a period plus the tick in progress, unless it is
  // blocked in a device call: past the stall limit it is given up on.
  while (!r->shared->exited.load(std::memory_order_acquire)) {
    if (r->catch_stall(true)) {
      r->thread.detach();
      r->started_device = false;  // left to tofu_device_close, which stops it
      return tofu::fail(TOFU_E_DEVICE,
                        "runner stopped, but device '%s' has not returned from a call for over "
                        "%.0f ms: zero force sent, the device is busy until the call returns",
                        r->device->plugin.table.name, static_cast<double>(r->stall_limit_ns) * 1e-6);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  r->thread.join();
  tofu_status s = TOFU_OK;
  if (r->device->started) {
    // Ramp the force down at the servo's period (docs/devices.md), as
    // after a cut, instead of dropping it; at most 100 ms, then zero at once.
    const double zero[3] = {0, 0, 0};
    const auto period = std::chrono::nanoseconds(r->period_ns);
    const int most = int(std::max<int64_t>(1, 100000000 / r->period_ns));
    for (int i = 0; i < most && !is_zero(r->device->last_force); ++i) {
      tofu_device_write_force(r->device, zero);
      std::this_thread::sleep_for(period);
    }
    if (!is_zero(r->device->last_force)) tofu::send_zero_force_now(r->device);
  }
  if (r->started_device) {
    s = tofu_device_stop(r->device);
    r->started_device = false;
  }
  return s;
}

extern "C" void tofu_runner_destroy(tofu_runner* r) {
  if (r == nullptr) return;
  tofu_runner_stop(r);
  delete r;
}

extern "C" tofu_status tofu_runner_get_stats(const tofu_runner* r, tofu_runner_stats* out) {
  if (r == nullptr || out == nullptr)
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "runner or out is NULL");
  const tofu::TimingStats& t = r->stats;
  tofu_runner_stats s{};
  s.struct_size = sizeof s;
  s.ticks = t.ticks.load(std::memory_order_relaxed);
  s.overruns = t.overruns.load(std::memory_order_relaxed);
  s.missed_periods = t.missed_periods.load(std::memory_order_relaxed);
  s.device_errors = t.device_errors.load(std::memory_order_relaxed);
  s.world_errors = t.world_errors.load(std::memory_order_relaxed);
  const uint64_t first = t.first_ns.load(std::memory_order_relaxed);
  const uint64_t last = t.last_ns.load(std::memory_order_relaxed);
  if (s.ticks > 1 && last > first)
    s.achieved_rate = static_cast<double>(s.ticks - 1) / (static_cast<double>(last - first) * 1e-9);
  s.jitter_p50_us = t.jitter_quantile_us(0.50);
  s.jitter_p99_us = t.jitter_quantile_us(0.99);
  s.jitter_max_us = static_cast<double>(t.jitter_max_ns.load(std::memory_order_relaxed)) * 1e-3;
  if (s.ticks > 0)
    s.tick_mean_us = static_cast<double>(t.work_sum_ns.load(std::memory_order_relaxed)) * 1e-3 /
                     static_cast<double>(s.ticks);
  s.tick_max_us = static_cast<double>(t.work_max_ns.load(std::memory_order_relaxed)) * 1e-3;
  s.tick_p50_us = t.work_quantile_us(0.50);
  s.tick_p99_us = t.work_quantile_us(0.99);
  s.realtime = r->realtime.load(std::memory_order_relaxed);
  s.running = r->running.load(std::memory_order_relaxed) ? 1 : 0;
  s.stalls = r->stalls.load(std::memory_order_relaxed);
  return tofu::write_out(s, "tofu_runner_stats", out);
}

extern "C" tofu_status tofu_runner_last_error(const tofu_runner* r, char* buffer, size_t size) {
  if (r == nullptr || buffer == nullptr || size == 0)
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "runner or buffer is NULL, or size is 0");
  auto* mr = const_cast<tofu_runner*>(r);  // the mutex only guards the message
  std::lock_guard<std::mutex> lock(mr->error_mutex);
  std::snprintf(buffer, size, "%s", mr->last_error);
  return TOFU_OK;
}

extern "C" tofu_status tofu_runner_snapshot(tofu_runner* r, tofu_snapshot* io) {
  if (r == nullptr || io == nullptr)
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "runner or snapshot is NULL");
  // In and out (core/abi.h): the caller's buffers and capacities are read
  // from its prefix over the defaults; at most its struct_size bytes are
  // written back (the sizes even when a buffer is too small).
  tofu_snapshot snap;
  if (tofu_status s = tofu::read_def(io, tofu_snapshot_default(), "tofu_snapshot", &snap); s != TOFU_OK) return s;
  snap.node_count = r->node_count;
  snap.spring_count = r->spring_count;
  if (snap.positions != nullptr && snap.node_capacity < r->node_count) {
    tofu::write_out(snap, "tofu_snapshot", io);
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "positions buffer holds %zu nodes, need %zu",
                      snap.node_capacity, r->node_count);
  }
  if (snap.spring_alive != nullptr && snap.spring_capacity < r->spring_count) {
    tofu::write_out(snap, "tofu_snapshot", io);
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "spring_alive buffer holds %zu springs, need %zu",
                      snap.spring_capacity, r->spring_count);
  }
  std::lock_guard<std::mutex> lock(r->reader_mutex);
  const tofu::SnapshotSlot& slot = r->snapshots.take();
  snap.tick = slot.tick;
  snap.runner_tick = slot.runner_tick;
  if (snap.positions != nullptr)
    std::memcpy(snap.positions, slot.positions.data(), 3 * r->node_count * sizeof(double));
  if (snap.spring_alive != nullptr && r->spring_count > 0)
    std::memcpy(snap.spring_alive, slot.spring_alive.data(), r->spring_count);
  std::memcpy(snap.tool_position, slot.tool_position, sizeof snap.tool_position);
  std::memcpy(snap.tool_orientation, slot.tool_orientation, sizeof snap.tool_orientation);
  snap.buttons = slot.buttons;
  std::memcpy(snap.force_sent, slot.force_sent, sizeof snap.force_sent);
  snap.report = slot.report;
  snap.checksum = slot.checksum;
  return tofu::write_out(snap, "tofu_snapshot", io);
}

extern "C" uint64_t tofu_snapshot_checksum(const tofu_snapshot* s) {
  if (s == nullptr || s->positions == nullptr || s->spring_alive == nullptr) return 0;
  return checksum_of(s->tick, s->positions, s->node_count, s->spring_alive, s->spring_count);
}
