// A haptics application's servo loop around tofu.hpp: every 1 ms (absolute
// deadlines on CLOCK_MONOTONIC, so the rate does not drift) read the device,
// pose the tool, tick the world once, send the filtered reaction force.
// Runs for the given seconds (0.4) and checks what does not depend on the
// machine's speed: the world ticked once per period, the force stayed
// finite, springs were cut, every force reached the device. (The rate it
// held is printed; bench/bench_runner.cpp measures it.)
// Without the simulated plugin it drives the tool along the same script by
// itself. Then it runs libtofu's own tofu::Runner for as long.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "tofu.hpp"

namespace {

double now() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void add_ns(timespec& t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
  while (t.tv_nsec < 0) {
    t.tv_nsec += 1000000000L;
    --t.tv_sec;
  }
}

int fail(const char* what) {
  std::fprintf(stderr, "FAIL: %s\n", what);
  return 1;
}

// The press: down from 21 mm (1 mm over the 2 cm cube) at 20 mm/s.
const char* kPress = "{\"mode\": \"script\", \"press\": {\"start\": [0, 0.021, 0], \"speed\": 0.02, \"depth\": 0.02}}";

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 0.4;
  try {
    tofu::Mesh mesh = tofu::Mesh::box({0.02, 0.02, 0.02}, 0.0034);
    tofu::World world(mesh);
    world.set_tool(tofu::tools::round_stick());

    tofu::Device device;
    try {
      device = tofu::Device::open("simulated", kPress);
      device.start();
    } catch (const tofu::Error& e) {
      std::printf("no simulated device (%s): scripting the tool here\n", e.what());
    }

    const long period_ns = 1000000;  // 1 kHz
    const int ticks = int(std::lround(seconds * 1000));
    int late = 0;
    size_t cut = 0;
    double max_force = 0;
    timespec deadline;
    clock_gettime(CLOCK_MONOTONIC, &deadline);
    const double t0 = now();
    for (int k = 0; k < ticks; ++k) {
      if (device) {
        const tofu_device_state s = device.read_state();
        world.set_tool_pose({s.position[0], s.position[1], s.position[2]},
                            {s.orientation[0], s.orientation[1], s.orientation[2], s.orientation[3]});
      } else {
        world.set_tool_pose({0.0, 0.021 - 0.02 * 1e-3 * k, 0.0});
      }
      world.step();
      const tofu_step_report r = world.report();
      cut += r.springs_cut_last_tick;
      const tofu::Vec3 f{r.tool_force_filtered[0], r.tool_force_filtered[1], r.tool_force_filtered[2]};
      for (double c : f)
        if (!std::isfinite(c)) return fail("non-finite force");
      max_force = std::max(max_force, std::fabs(f[1]));
      if (device) device.write_force(f);
      add_ns(deadline, period_ns);
      timespec t;
      clock_gettime(CLOCK_MONOTONIC, &t);
      if (t.tv_sec > deadline.tv_sec || (t.tv_sec == deadline.tv_sec && t.tv_nsec > deadline.tv_nsec)) ++late;
      // Wake 100 us early and read the world back into the caches, so the
      // tick does not start cold (docs/cpp.md); then sleep to the deadline.
      timespec early = deadline;
      add_ns(early, -100000);
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &early, nullptr);
      world.prefetch(90e-6);
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    }
    const double elapsed = now() - t0;
    const tofu_step_report r = world.report();
    std::printf("own loop: %d ticks in %.3f s (%.0f Hz), %d late, %zu springs cut, |F_y| max %.4f N\n",
                ticks, elapsed, ticks / elapsed, late, cut, max_force);
    if (r.tick != uint64_t(ticks)) return fail("the world did not tick once per period");
    if (cut == 0) return fail("no spring was cut");
    if (device) {
      if (device.stats().writes != uint64_t(ticks)) return fail("not every force reached the device");
      device.stop();

      // The same on libtofu's servo thread.
      tofu::World world2(mesh);
      world2.set_tool(tofu::tools::round_stick());
      tofu::Device device2 = tofu::Device::open("simulated", kPress);
      tofu_runner_def def = tofu_runner_def_default();
      def.realtime_priority = 0;
      tofu::Runner runner(world2, device2, def);
      runner.start();
      const uint64_t want = uint64_t(0.3 * seconds * 1000);
      for (int i = 0; i < 60000 && runner.stats().ticks < want; ++i)  // a minute: a hang
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      const tofu::Snapshot snap = runner.snapshot();
      runner.stop();
      const tofu_runner_stats st = runner.stats();
      std::printf("runner: %llu ticks at %.0f Hz, jitter p99 %.0f us, snapshot tick %llu\n",
                  (unsigned long long)st.ticks, st.achieved_rate, st.jitter_p99_us,
                  (unsigned long long)snap.snap.tick);
      if (st.ticks < want) return fail("the runner made no progress in a minute");
      if (snap.positions.size() != 3 * world2.node_count()) return fail("snapshot size");
      for (double x : snap.positions)
        if (!std::isfinite(x)) return fail("non-finite snapshot");
    }
    std::printf("ok\n");
    return 0;
  } catch (const tofu::Error& e) {
    std::fprintf(stderr, "%s: %s\n", e.status_name(), e.what());
    return 1;
  }
}
