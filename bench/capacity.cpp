// tofu_bench_capacity: the largest box that holds 1 kHz with one substep
// (docs/performance.md). Boxes at the paper's 3.4 mm spacing and density grow by about
// 1.26x in springs per step; each is pressed by the round stick at the
// centre of its top face (3 to 5 mm deep, 1 mm/s) with the features of a
// haptic scene (cutting, friction, ground; no energies, no render geometry),
// one tofu_world_set_tool_pose + tofu_world_step(1) per tick as a servo loop
// does. Rates are per second of this thread's CPU time (the machine may be
// shared), wall-clock rates beside them.
//
// Output: one JSON object per line ({"edge":..,"springs":..,"ticks_per_s":..}),
// then {"largest_springs":..}. Options: --start EDGE (m, 0.03: the cube),
// --max EDGE (m, 0.25), --rate HZ (1000), --threads N (tofu_world_def.threads,
// 1; with more than one the sweep goes by wall-clock rates, since the CPU
// time of one thread no longer measures the tick), --model paper|solid (the
// paper's model, the default, or the solid model of docs/material.md with
// its own automatic substeps), --past N (boxes tried after the first one
// below the rate, 2).
//
// The sweep keeps going for N boxes past the first one below the rate, and
// the largest box reported is the largest that held, wherever it lies: one
// noisy batch on a shared machine does not end the sweep.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "scenes.h"

using namespace tofu_bench;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Ticks per second of this thread's CPU time (what one core does when the
// machine is shared, as tofu_bench reports) and of wall-clock time: the
// median over 3 batches of at least 0.2 s of CPU and 20 ticks each.
void ticks_per_second(Press& p, double* cpu_rate, double* wall_rate) {
  std::vector<double> cpu, wall;
  for (int b = 0; b < 3; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_seconds();
    int ticks = 0;
    while (ticks < 20 || thread_cpu_seconds() - c0 < 0.2) {
      p.tick();
      ++ticks;
    }
    cpu.push_back(ticks / (thread_cpu_seconds() - c0));
    wall.push_back(ticks / seconds_since(t0));
  }
  std::sort(cpu.begin(), cpu.end());
  std::sort(wall.begin(), wall.end());
  *cpu_rate = cpu[1];
  *wall_rate = wall[1];
}

}  // namespace

int main(int argc, char** argv) {
  double edge = 0.03, max_edge = 0.25, rate = 1000;
  uint32_t threads = 1;
  int past = 2;
  bool solid = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--start")) edge = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--max")) max_edge = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--rate")) rate = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) threads = uint32_t(std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--past")) past = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--model") && !std::strcmp(argv[i + 1], "solid")) solid = true;
    else if (!std::strcmp(argv[i], "--model") && !std::strcmp(argv[i + 1], "paper")) solid = false;
    else {
      std::fprintf(stderr,
                   "usage: %s [--start EDGE_M] [--max EDGE_M] [--rate HZ] [--threads N] [--model paper|solid] "
                   "[--past N]\n",
                   argv[0]);
      return 2;
    }
  }
  size_t largest = 0, last_springs = 0;
  double largest_rate = 0;
  int below = 0;  // boxes below the rate so far
  for (; edge <= max_edge * 1.0001; edge *= 1.08) {
    const tofu::Mesh mesh = build_box(edge);
    if (!mesh) return 1;
    const tofu_mesh_info mi = mesh.info();
    if (mi.spring_count == last_springs) continue;  // the lattice gave the same box
    last_springs = mi.spring_count;
    Press p;
    tofu_world_def def = world_def(mesh.get(), kHapticFeatures);
    if (solid) {
      def = tofu_world_def_default();
      def.features = kHapticFeatures;
    }
    def.threads = threads;
    if (!make_press(mesh, def, 0.003, 0, 20, &p)) return 1;
    double tps = 0, wall = 0;
    ticks_per_second(p, &tps, &wall);
    if (threads > 1) tps = wall;
    const tofu_step_report r = p.world.report();
    const tofu_world_def got = p.world.def();
    std::printf("{\"edge\": %.4f, \"nodes\": %zu, \"springs\": %zu, \"ticks_per_s\": %.1f, \"wall_ticks_per_s\": %.1f, "
                "\"ns_per_spring\": %.3f, \"contacts\": %zu, \"world_bytes\": %zu, \"threads\": %u, "
                "\"model\": \"%s\", \"substeps\": %u, \"holds\": %s}\n",
                edge, mi.node_count, mi.spring_count, tps, wall, 1e9 / (tps * double(mi.spring_count)),
                r.contact_count, p.world.memory_bytes(), threads, solid ? "solid" : "paper",
                got.substeps, tps >= rate ? "true" : "false");
    std::fflush(stdout);
    if (tps < rate) {
      if (++below > past) break;
      continue;
    }
    largest = mi.spring_count;
    largest_rate = tps;
  }
  std::printf("{\"rate_hz\": %.0f, \"largest_springs\": %zu, \"largest_ticks_per_s\": %.1f, \"fell_below\": %s, "
              "\"boxes_below\": %d, \"threads\": %u, \"model\": \"%s\"}\n",
              rate, largest, largest_rate, below > 0 ? "true" : "false", below, threads, solid ? "solid" : "paper");
  return 0;
}
