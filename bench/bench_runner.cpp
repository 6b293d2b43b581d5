// tofu_bench_runner: the real-time runner's timing (Google Benchmark).
//
//   runner/cube_press/<ms>/prefetch:<0|1>   the paper's cube press (the simulated device's
//                            scripted press, 1 mm/s) on the runner's servo
//                            thread at the world's 1 ms tick, for <ms> of
//                            wall time per iteration, with a renderer-like
//                            reader taking snapshots every 300 us
//
//   servo/cube_press/<ms>    the same world and press driven by a plain servo
//                            loop on this thread (sleep to the next 1 ms
//                            deadline, set the stick's pose, step one tick),
//                            each tick timed: its p50/p99/max
//   servo/cube_press/<ms>/prefetch:1  the same, waking 100 us before each
//                            deadline to read the world into the caches
//                            (tofu_world_prefetch), then sleeping to it
//                            (prefetch:0 is the plain loop above)
//   servo/busy_loop/<ms>     the machine's own tail: a busy loop as long as
//                            the hot tick under the same sleep (no memory)
//
// Both then run the same world hot (ticks back to back, caches warm):
// hot_tick_mean_us, and the servo loop's tick as a multiple of it
// ("tick x hot" and "p99 x hot" for the runner's tick, which also reads and
// writes the device and publishes a snapshot, its p99 the worst iteration's;
// "p99 x hot" and "mean x hot" for the servo loop). The gap is what sleeping between ticks costs: cold caches,
// a core woken up.
//
// Counters: achieved_rate_hz, jitter_p50_us / _p99_us / _max_us (|period -
// nominal|), tick_mean_us / tick_max_us (work per tick), overruns and
// missed_periods per second, snapshots taken, realtime (1 if SCHED_FIFO was
// granted). The targets, on a quiet machine: achieved_rate_hz > 990, jitter
// p99 < 1000 us, no overrun; they are reported here, never asserted by the
// test suite (tests/device/test_runner.cpp checks only what holds on any
// machine), because a loaded machine misses them without any fault of the
// library. The benchmark says so in its label when one is missed.
//
// Run: build/bench/tofu_bench_runner   (bench/run_all.sh runs it too)
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "scenes.h"
#include "tofu/tofu.h"
#include "tofu/tofu_device.h"
#include "tofu/tofu.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double us_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

// The world's tick run hot: the stick held where it is, ticks back to back;
// the fastest of 5 batches of 200 ticks (after 50 to warm), in us a tick.
double hot_tick_mean_us(tofu_world* world) {
  double pos[3], rot[4];
  tofu_world_get_tool_pose(world, pos, rot);
  auto tick = [&] {
    tofu_world_set_tool_pose(world, pos, rot);
    tofu_world_step(world, 1);
  };
  for (int i = 0; i < 50; ++i) tick();
  double best = 1e30;
  for (int b = 0; b < 5; ++b) {
    const auto t0 = Clock::now();
    for (int i = 0; i < 200; ++i) tick();
    best = std::min(best, us_between(t0, Clock::now()) / 200);
  }
  return best;
}

// SCHED_FIFO for this thread while in scope, as the runner's servo thread
// asks for it (priority 80), so that the neighbours' jobs do not preempt
// the loop; the old policy back at the end. granted() says if it was.
class RealtimeScope {
 public:
  RealtimeScope() {
    pthread_getschedparam(pthread_self(), &policy_, &old_);
    sched_param p{};
    p.sched_priority = 80;
    granted_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
  }
  ~RealtimeScope() {
    if (granted_) pthread_setschedparam(pthread_self(), policy_, &old_);
  }
  RealtimeScope(const RealtimeScope&) = delete;
  RealtimeScope& operator=(const RealtimeScope&) = delete;
  bool granted() const { return granted_; }

 private:
  int policy_ = SCHED_OTHER;
  sched_param old_{};
  bool granted_ = false;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

const char* kPress =
    R"({"mode": "script", "press": {"start": [0, 0.031, 0], "speed": 0.001, "depth": 0.031}})";

void BM_RunnerCubePress(benchmark::State& state) {
  const int ms = static_cast<int>(state.range(0));
  const bool prefetch = state.range(1) != 0;
  const tofu::Mesh mesh = tofu_bench::build_box(tofu_bench::kEdgeCube);
  if (!mesh) return state.SkipWithError("mesh build failed");
  tofu_runner_stats sum{};
  double p50 = 0, p99 = 0, jmax = 0, tmax = 0, tmean = 0, tp99 = 0, seconds = 0, hot = 0;
  int snapshots = 0, realtime = 0;
  for (auto _ : state) {
    tofu::World world;
    tofu::Device dev;
    tofu::Runner runner;
    try {
      world = tofu::World(mesh, tofu_world_def_paper());
      world.set_tool(tofu::tools::round_stick());
      dev = tofu::Device::open("simulated", kPress);
      tofu_runner_def rdef = tofu_runner_def_default();
      if (!prefetch) rdef.prefetch_lead = 0;
      runner = tofu::Runner(world, dev, rdef);
    } catch (const tofu::Error& e) {
      state.SkipWithError(e.what());
      break;
    }
    std::atomic<bool> done{false};
    std::atomic<int> taken{0};
    std::thread reader([&] {
      std::vector<double> positions(3 * world.node_count());
      tofu_snapshot snap = tofu_snapshot_default();
      snap.positions = positions.data();
      snap.node_capacity = world.node_count();
      while (!done.load()) {
        if (tofu_runner_snapshot(runner.get(), &snap) == TOFU_OK && snap.runner_tick > 0) ++taken;
        std::this_thread::sleep_for(std::chrono::microseconds(300));
      }
    });
    tofu_runner_start(runner.get());
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    tofu_runner_stats s{};
    s.struct_size = sizeof s;
    tofu_runner_get_stats(runner.get(), &s);
    tofu_runner_stop(runner.get());
    done = true;
    reader.join();
    runner = tofu::Runner();  // the runner goes before its device and world
    dev = tofu::Device();
    {
      const RealtimeScope realtime_hot;  // as the servo thread ran
      hot += hot_tick_mean_us(world.get());  // the same world, where the press left it
    }

    sum.ticks += s.ticks;
    sum.overruns += s.overruns;
    sum.missed_periods += s.missed_periods;
    p50 = std::max(p50, s.jitter_p50_us);  // the worst iteration's
    p99 = std::max(p99, s.jitter_p99_us);
    jmax = std::max(jmax, s.jitter_max_us);
    tmax = std::max(tmax, s.tick_max_us);
    tp99 = std::max(tp99, s.tick_p99_us);
    tmean += s.tick_mean_us * static_cast<double>(s.ticks);
    seconds += s.achieved_rate > 0 ? static_cast<double>(s.ticks - 1) / s.achieved_rate : 0;
    snapshots += taken.load();
    realtime = s.realtime;
  }
  const double iterations = static_cast<double>(state.iterations());
  if (iterations == 0 || sum.ticks == 0) return;
  const double rate = seconds > 0 ? static_cast<double>(sum.ticks - static_cast<uint64_t>(iterations)) / seconds : 0;
  state.counters["achieved_rate_hz"] = rate;
  state.counters["jitter_p50_us"] = p50;
  state.counters["jitter_p99_us"] = p99;
  state.counters["jitter_max_us"] = jmax;
  state.counters["tick_mean_us"] = tmean / static_cast<double>(sum.ticks);
  state.counters["tick_max_us"] = tmax;
  state.counters["hot_tick_mean_us"] = hot / iterations;
  state.counters["tick x hot"] = tmean / static_cast<double>(sum.ticks) / (hot / iterations);
  state.counters["tick_p99_us"] = tp99;
  state.counters["p99 x hot"] = tp99 / (hot / iterations);
  state.counters["overruns_per_s"] = seconds > 0 ? static_cast<double>(sum.overruns) / seconds : 0;
  state.counters["missed_periods_per_s"] = seconds > 0 ? static_cast<double>(sum.missed_periods) / seconds : 0;
  state.counters["snapshots"] = snapshots / iterations;
  state.counters["realtime"] = realtime;
  const bool met = rate > 990.0 && p99 < 1000.0 && sum.overruns == 0;
  state.SetLabel(met ? "targets met" : "targets missed (rate > 990 Hz, jitter p99 < 1 ms, no overrun)");
}
BENCHMARK(BM_RunnerCubePress)
    ->Name("runner/cube_press")
    ->ArgNames({"", "prefetch"})
    ->Args({2000, 1})
    ->Args({2000, 0})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The p50/p99/max of the ticks and their ratios to the hot-loop mean.
void servo_counters(benchmark::State& state, const std::vector<double>& ticks_us, double hot) {
  double mean = 0;
  for (double t : ticks_us) mean += t;
  mean /= static_cast<double>(ticks_us.size());
  const double p99 = percentile(ticks_us, 0.99);
  state.counters["tick_mean_us"] = mean;
  state.counters["tick_p50_us"] = percentile(ticks_us, 0.50);
  state.counters["tick_p99_us"] = p99;
  state.counters["tick_max_us"] = percentile(ticks_us, 1.0);
  state.counters["hot_tick_mean_us"] = hot;
  state.counters["mean x hot"] = mean / hot;
  state.counters["p99 x hot"] = p99 / hot;
}

// The servo benchmarks' frame: each iteration makes the paper's cube press
// anew (the stick going 3 to 5 mm deep at 1 mm/s) and hands it to
// run(press, ticks_us), which appends each tick's time and returns the hot
// tick's mean to compare them with. SCHED_FIFO where permitted, as the
// runner (the counter `realtime`).
template <class Run>
void servo_benchmark(benchmark::State& state, Run run) {
  const tofu::Mesh mesh = tofu_bench::build_box(tofu_bench::kEdgeCube);
  if (!mesh) return state.SkipWithError("mesh build failed");
  std::vector<double> ticks_us;
  double hot = 0;
  const RealtimeScope realtime;
  for (auto _ : state) {
    tofu_bench::Press p;
    if (!tofu_bench::make_press(mesh, tofu_world_def_paper(), 0.003, 0, 20, &p)) {
      state.SkipWithError("setup failed");
      break;
    }
    hot += run(p, ticks_us);
  }
  const double iterations = static_cast<double>(state.iterations());
  if (iterations == 0 || ticks_us.empty()) return;
  servo_counters(state, ticks_us, hot / iterations);
  state.counters["realtime"] = realtime.granted();
}

// `periods` deadlines 1 ms apart on this thread: before(deadline) first
// (it may use the time up to the deadline), then a sleep to the deadline,
// then tick(), timed into ticks_us.
template <class Before, class Tick>
void run_periods(int periods, Before before, Tick tick, std::vector<double>& ticks_us) {
  const auto period = std::chrono::milliseconds(1);
  auto deadline = Clock::now() + period;
  for (int i = 0; i < periods; ++i, deadline += period) {
    before(deadline);
    std::this_thread::sleep_until(deadline);
    const auto t0 = Clock::now();
    tick();
    ticks_us.push_back(us_between(t0, Clock::now()));
  }
}

// A plain servo loop on the cube press: this thread sleeps to each 1 ms
// deadline, then sets the stick's pose and steps one tick; each tick's work
// is timed. With prefetch it wakes 100 us early for tofu_world_prefetch.
void BM_ServoCubePress(benchmark::State& state) {
  const int ms = static_cast<int>(state.range(0));
  const bool prefetch = state.range(1) != 0;
  const auto lead = std::chrono::microseconds(100);
  servo_benchmark(state, [&](tofu_bench::Press& p, std::vector<double>& ticks_us) {
    run_periods(
        ms,
        [&](Clock::time_point deadline) {
          if (!prefetch) return;
          std::this_thread::sleep_until(deadline - lead);
          const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
          if (left > 0) tofu_world_prefetch(p.world.get(), left);
        },
        [&] { p.tick(); }, ticks_us);
    return hot_tick_mean_us(p.world.get());
  });
}
BENCHMARK(BM_ServoCubePress)
    ->Name("servo/cube_press")
    ->ArgNames({"", "prefetch"})
    ->Args({2000, 0})
    ->Args({2000, 1})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The machine under the same loop: a busy loop of arithmetic (no memory)
// as long as the cube press's hot tick, after the same 1 ms sleep. Its
// p99 x hot is what the host's scheduling and wake-ups alone make.
void BM_ServoBusyLoop(benchmark::State& state) {
  const int ms = static_cast<int>(state.range(0));
  servo_benchmark(state, [&](tofu_bench::Press& p, std::vector<double>& ticks_us) {
    const double length_us = hot_tick_mean_us(p.world.get());
    volatile double sink = 1.0;
    run_periods(
        ms, [](Clock::time_point) {},
        [&] {
          const auto t0 = Clock::now();
          double x = sink;
          while (us_between(t0, Clock::now()) < length_us)
            for (int k = 0; k < 64; ++k) x = x * 1.0000001 + 1e-9;
          sink = x;
        },
        ticks_us);
    return length_us;
  });
}
BENCHMARK(BM_ServoBusyLoop)
    ->Name("servo/busy_loop")
    ->Arg(2000)
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  // The build's plugins unless the caller set a path.
  setenv("TOFU_PLUGIN_PATH", TOFU_BENCH_PLUGIN_DIR, 0);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
