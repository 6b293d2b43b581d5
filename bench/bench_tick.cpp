// Ticks per second of the paper's cube press (stick in contact, cutting on)
// and of a free block, beside the paper's 350 Hz (2.9 ms per tick for 8,000
// springs on a 2005 dual Xeon). Run: build/bench/tofu_bench
#include <benchmark/benchmark.h>

#include <cstdio>

#include "tofu/tofu.h"

namespace {

constexpr double kPaperTicksPerSecond = 350.0;

struct Scene {
  tofu_mesh* mesh = nullptr;
  tofu_world* world = nullptr;
  ~Scene() {
    tofu_world_destroy(world);
    tofu_mesh_destroy(mesh);
  }
};

bool make_cube(Scene& s, uint32_t features, bool with_tool) {
  const tofu_mesh_def mdef = tofu_mesh_def_default();
  tofu_world_def wdef = tofu_world_def_default();
  wdef.features = features;
  if (tofu_mesh_build(&mdef, &s.mesh) != TOFU_OK || tofu_world_create(s.mesh, &wdef, &s.world) != TOFU_OK) {
    std::fprintf(stderr, "setup failed: %s\n", tofu_last_error());
    return false;
  }
  if (with_tool) {
    const tofu_tool_def stick = tofu_tool_round_stick();
    tofu_world_set_tool(s.world, &stick);
  }
  return true;
}

void set_counters(benchmark::State& state, const Scene& s) {
  tofu_mesh_info info{};
  tofu_mesh_get_info(s.mesh, &info);
  state.SetItemsProcessed(state.iterations());
  state.counters["ticks/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["x paper"] =
      benchmark::Counter(double(state.iterations()) / kPaperTicksPerSecond, benchmark::Counter::kIsRate);
  state.counters["ns/spring"] = benchmark::Counter(double(state.iterations()) * double(info.spring_count),
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["springs"] = double(info.spring_count);
}

// The stick already 4 mm deep and still sinking at 1 mm/s.
void BM_CubePress(benchmark::State& state) {
  Scene s;
  if (!make_cube(s, TOFU_FEATURE_ALL, true)) return state.SkipWithError("setup failed");
  double pos[3] = {0, 0.031, 0};
  uint32_t t = 0;
  auto advance = [&] {
    pos[1] = 0.031 - 1e-6 * (t++ % 25000);
    tofu_world_set_tool_pose(s.world, pos, nullptr);
    tofu_world_step(s.world, 1);
  };
  for (int i = 0; i < 5000; ++i) advance();
  for (auto _ : state) advance();
  set_counters(state, s);
}
BENCHMARK(BM_CubePress)->Unit(benchmark::kMicrosecond);

// The cube settling on the ground, no tool.
void BM_FreeBlock(benchmark::State& state) {
  Scene s;
  if (!make_cube(s, uint32_t(state.range(0)), false)) return state.SkipWithError("setup failed");
  for (auto _ : state) tofu_world_step(s.world, 1);
  set_counters(state, s);
}
BENCHMARK(BM_FreeBlock)->Arg(TOFU_FEATURE_ALL)->Arg(0)->ArgName("features")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
