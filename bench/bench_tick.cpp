// tofu_bench: the throughput suites of docs/performance.md (Google Benchmark).
//
//   press/cube/<features>        the paper's cube press: round stick in
//                                contact (3 to 5 mm deep, 1 mm/s), cutting on
//   free/<mesh>/<features>       no tool: the block on the ground (all) or
//                                falling freely (none, cutting)
//   reference/<mesh>             the plain reference loop (reference_loop.h)
//                                on the same mesh: compare with free/<mesh>/cutting
//   bullet/<mesh>                btSoftBody with the same nodes, masses and
//                                links (bullet_peer.h): compare with free/<mesh>/none
// <mesh> is cube (the paper's 3 cm cube) or box10k, box100k, box1M (cubes at
// the same 3.4 mm spacing with about that many springs). The groups run mesh
// by mesh so the runs being compared are close in time. Every run reports
// ticks/s and ns/spring (per spring per substep), and the world's bytes.
//
// Every tick run also reports "x floor": its time per tick over the floor's
// (floor_kernel.h: the least memory traffic of a substep on that mesh, times
// the tick's substeps), the floor measured in the same run right after the
// ticks, by the same clock. The paper model's floor reads the springs' ends,
// the solid model's (press/cube/solid/*) the tets' corners.
//
// Before any timing, the reference loop and libtofu are stepped 100 ticks
// side by side on a free block with matching features (gravity and cutting,
// no ground, no tool); the run stops if positions differ by more than 1e-9 m.
//
// Run: build/bench/tofu_bench   (bench/run_all.sh prints the whole table)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "floor_kernel.h"
#include "reference_loop.h"
#include "scenes.h"
#include "tofu/tofu.h"
#ifdef TOFU_BENCH_HAVE_BULLET
#include "bullet_peer.h"
#endif

namespace {

using namespace tofu_bench;

struct MeshEntry {
  const char* name;
  double edge;
  tofu::Mesh mesh;
};
MeshEntry g_meshes[] = {{"cube", kEdgeCube, {}}, {"box10k", kEdge10k, {}}, {"box100k", kEdge100k, {}},
                        {"box1M", kEdge1M, {}}};

// Meshes are built once, on first use, and shared by every run (empty if
// the build failed).
const tofu::Mesh& mesh_of(int which) {
  MeshEntry& e = g_meshes[which];
  if (!e.mesh) e.mesh = build_box(e.edge);
  return e.mesh;
}

// The world of `def` on `mesh`, or empty with the run skipped.
tofu::World world_or_skip(benchmark::State& state, const tofu::Mesh& mesh, const tofu_world_def& def) {
  try {
    return tofu::World(mesh, def);
  } catch (const tofu::Error& e) {
    state.SkipWithError(e.what());
    return {};
  }
}

void set_counters(benchmark::State& state, const tofu_mesh* mesh, uint32_t substeps, size_t world_bytes) {
  const tofu_mesh_info mi = info(mesh);
  const double it = double(state.iterations());
  state.counters["ticks/s"] = benchmark::Counter(it, benchmark::Counter::kIsRate);
  state.counters["x paper"] = benchmark::Counter(it / kPaperTicksPerSecond, benchmark::Counter::kIsRate);
  state.counters["ns/spring"] = benchmark::Counter(it * double(mi.spring_count) * substeps * 1e-9,
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["springs"] = double(mi.spring_count);
  state.counters["nodes"] = double(mi.node_count);
  state.counters["substeps"] = double(substeps);
  if (world_bytes) state.counters["world_bytes"] = double(world_bytes);
}

// The floor of one tick on mesh `which`, measured now: "x floor" is the
// run's time per tick (`loop_seconds` over its iterations, by the same
// clock) over it, "floor_us" the floor itself.
void set_floor_counters(benchmark::State& state, int which, FloorKernel::Elements elements, uint32_t substeps,
                        bool wall, double loop_seconds) {
  FloorKernel floor(mesh_of(which).get(), elements);
  const double per_tick = floor.seconds_per_pass(wall) * substeps;
  const double iterations = double(state.iterations() ? state.iterations() : 1);
  state.counters["x floor"] = loop_seconds / iterations / per_tick;
  state.counters["floor_us"] = per_tick * 1e6;
  state.counters["floor_bytes"] = double(floor.bytes_per_pass());
}

void fill_report_counters(benchmark::State& state, const tofu_world* w, double contacts_sum, size_t cut_before) {
  tofu_step_report r{};
  r.struct_size = sizeof r;
  tofu_world_get_report(w, &r);
  state.counters["contacts"] = contacts_sum / double(state.iterations() ? state.iterations() : 1);
  state.counters["cut"] = double(cut_before - r.springs_alive);
}

// The cube press: the stick down to 3 mm at 10 mm/s (this setup runs again
// for each of the harness's calibration rounds), then 200 ticks of the
// 1 mm/s press, then the measured ticks.
void press_with(benchmark::State& state, const tofu_world_def& def, FloorKernel::Elements elements) {
  const tofu::Mesh& mesh = mesh_of(0);
  if (!mesh) return state.SkipWithError("mesh build failed");
  Press p;
  if (!make_press(mesh, def, 0.003, 1e-5, 200, &p)) return state.SkipWithError("setup failed");
  const tofu_world_def got = p.world.def();  // the substeps the world took (the solid model's are automatic)
  tofu_step_report r{};
  r.struct_size = sizeof r;
  tofu_world_get_report(p.world.get(), &r);
  const size_t alive_before = r.springs_alive;
  double contacts = 0;
  const double t0 = seconds_now(false);
  for (auto _ : state) {
    p.tick();
    tofu_world_get_report(p.world.get(), &r);
    contacts += double(r.contact_count);
  }
  const double loop_seconds = seconds_now(false) - t0;
  set_counters(state, mesh.get(), got.substeps, p.world.memory_bytes());
  fill_report_counters(state, p.world.get(), contacts, alive_before);
  set_floor_counters(state, 0, elements, got.substeps, false, loop_seconds);
}

// The paper's cube press on the paper's model.
void press(benchmark::State& state, uint32_t features, uint32_t substeps) {
  const tofu::Mesh& mesh = mesh_of(0);
  if (!mesh) return state.SkipWithError("mesh build failed");
  press_with(state, world_def(mesh.get(), features, substeps), FloorKernel::Elements::springs);
}

// The same press on the solid model (docs/material.md): its own density and
// automatic substeps; its ns/spring (per substep) compares a substep of it
// with one of the paper's model (press/cube/all/substeps:10). With a fixed
// substep count (0: automatic) the two models' marginal cost of a substep is
// the difference of two counts' ticks over the difference of the counts
// (substeps:20 against substeps:10), with the closing pass left out.
void press_solid(benchmark::State& state, uint32_t features, uint32_t substeps) {
  tofu_world_def def = tofu_world_def_default();
  def.features = features;
  def.substeps = substeps;
  press_with(state, def, FloorKernel::Elements::tets);
}

// A block without a tool.
void free_block(benchmark::State& state, int which, uint32_t features, uint32_t threads) {
  const tofu::Mesh& mesh = mesh_of(which);
  if (!mesh) return state.SkipWithError("mesh build failed");
  tofu_world_def def = world_def(mesh.get(), features);
  def.threads = threads;
  tofu::World w = world_or_skip(state, mesh, def);
  if (!w) return;
  const bool wall = threads > 1;  // then timed by the wall clock, as the harness does
  const double t0 = seconds_now(wall);
  for (auto _ : state) tofu_world_step(w.get(), 1);
  const double loop_seconds = seconds_now(wall) - t0;
  set_counters(state, mesh.get(), 1, w.memory_bytes());
  set_floor_counters(state, which, FloorKernel::Elements::springs, 1, wall, loop_seconds);
}

void reference(benchmark::State& state, int which) {
  const tofu::Mesh& mesh = mesh_of(which);
  if (!mesh) return state.SkipWithError("mesh build failed");
  tofu::World w = world_or_skip(state, mesh, world_def(mesh.get(), kReferenceFeatures));
  if (!w) return;
  ReferenceLoop ref(mesh.get(), w.get());
  const double t0 = seconds_now(false);
  for (auto _ : state) ref.step();
  const double loop_seconds = seconds_now(false) - t0;
  set_counters(state, mesh.get(), 1, 0);
  set_floor_counters(state, which, FloorKernel::Elements::springs, 1, false, loop_seconds);
}

#ifdef TOFU_BENCH_HAVE_BULLET
void bullet(benchmark::State& state, int which) {
  const tofu::Mesh& mesh = mesh_of(which);
  if (!mesh) return state.SkipWithError("mesh build failed");
  tofu::World w = world_or_skip(state, mesh, world_def(mesh.get(), 0));
  if (!w) return;
  BulletPeer peer(mesh.get(), w.get());
  for (auto _ : state) peer.step();
  set_counters(state, mesh.get(), 1, 0);
}
#endif

// Same positions to 1e-9 m after 100 ticks, or the comparison is not fair.
bool check_reference(int which) {
  const tofu::Mesh& mesh = mesh_of(which);
  if (!mesh) return false;
  tofu::World w;
  try {
    w = tofu::World(mesh, world_def(mesh.get(), kReferenceFeatures));
  } catch (const tofu::Error& e) {
    std::fprintf(stderr, "reference check: %s\n", e.what());
    return false;
  }
  ReferenceLoop ref(mesh.get(), w.get());
  for (int t = 0; t < 100; ++t) {
    if (tofu_world_step(w.get(), 1) != TOFU_OK) {
      std::fprintf(stderr, "reference check: tick %d failed: %s\n", t, tofu_last_error());
      return false;
    }
    ref.step();
  }
  tofu_step_report r{};
  r.struct_size = sizeof r;
  tofu_world_get_report(w.get(), &r);
  const double diff = ref.max_position_difference(tofu_world_positions(w.get()));
  const bool ok = diff <= 1e-9 && r.springs_alive == ref.alive_count();
  std::printf("reference check (%s, %zu springs, 100 ticks, gravity + cutting): max |x_ref - x_tofu| = %.3g m, "
              "springs alive %zu vs %zu: %s\n",
              g_meshes[which].name, ref.spring_count(), diff, ref.alive_count(), r.springs_alive,
              ok ? "ok" : "MISMATCH");
  return ok;
}

std::string feature_name(uint32_t f) {
  if (f == TOFU_FEATURE_ALL) return "all";
  if (f == 0) return "none";
  if (f == kReferenceFeatures) return "cutting";
  if (f == kHapticFeatures) return "haptic";
  char b[16];
  std::snprintf(b, sizeof b, "0x%x", f);
  return b;
}

// The machine itself: a plain arithmetic loop on 1 and on 2 threads at
// once. On dedicated cores the two take the same wall time; what they take
// more says how much a second thread of libtofu can give at best.
void machine_spin(benchmark::State& state) {
  double x = 0;
  for (auto _ : state) {
    for (int i = 0; i < 1000000; ++i) x += double(i) * 1e-9;
    benchmark::DoNotOptimize(x);
  }
}

void register_all() {
  using benchmark::RegisterBenchmark;
  // The cube press: all on, all off, ten substeps, haptic features.
  const struct {
    uint32_t features, substeps;
  } presses[] = {{TOFU_FEATURE_ALL, 1}, {0, 1}, {kHapticFeatures, 1}, {TOFU_FEATURE_ALL, 10}, {TOFU_FEATURE_ALL, 20}};
  for (const auto& p : presses) {
    std::string name = "press/cube/" + feature_name(p.features);
    if (p.substeps > 1) name += "/substeps:" + std::to_string(p.substeps);
    RegisterBenchmark(name.c_str(), press, p.features, p.substeps)->Unit(benchmark::kMicrosecond)->MinTime(0.3);
  }
  const struct {
    uint32_t features, substeps;  // substeps 0: automatic
  } solid_presses[] = {{TOFU_FEATURE_ALL, 0}, {kHapticFeatures, 0}, {TOFU_FEATURE_ALL, 10}, {TOFU_FEATURE_ALL, 20}};
  for (const auto& p : solid_presses) {
    std::string name = "press/cube/solid/" + feature_name(p.features);
    if (p.substeps > 0) name += "/substeps:" + std::to_string(p.substeps);
    RegisterBenchmark(name.c_str(), press_solid, p.features, p.substeps)->Unit(benchmark::kMicrosecond)->MinTime(0.3);
  }
  RegisterBenchmark("machine/spin", machine_spin)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
  for (int which = 0; which < 4; ++which) {
    const std::string m = g_meshes[which].name;
    const double min_time = which == 3 ? 1.0 : 0.3;
    const benchmark::TimeUnit unit = which >= 2 ? benchmark::kMillisecond : benchmark::kMicrosecond;
    for (uint32_t f : {uint32_t(TOFU_FEATURE_ALL), uint32_t(0), kReferenceFeatures})
      RegisterBenchmark(("free/" + m + "/" + feature_name(f)).c_str(), free_block, which, f, 1u)
          ->Unit(unit)->MinTime(min_time);
    // Two threads (tofu_world_def.threads): timed by the wall clock, since
    // the process's CPU time then counts both.
    if (which >= 2)
      RegisterBenchmark(("free/" + m + "/none/threads:2").c_str(), free_block, which, 0u, 2u)
          ->Unit(unit)->MinTime(min_time)->UseRealTime();
    RegisterBenchmark(("reference/" + m).c_str(), reference, which)->Unit(unit)->MinTime(min_time);
#ifdef TOFU_BENCH_HAVE_BULLET
    RegisterBenchmark(("bullet/" + m).c_str(), bullet, which)->Unit(unit)->MinTime(min_time);
#endif
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::printf("libtofu %u\n", tofu_version());
#ifdef TOFU_BENCH_HAVE_BULLET
  std::printf("peer: Bullet %s soft body\n", tofu_bench::BulletPeer::version());
#else
  std::printf("peer: Bullet not found at configure time (install libbullet-dev): bullet/* runs skipped\n");
#endif
  if (!check_reference(0) || !check_reference(1)) {
    std::fprintf(stderr, "the reference loop and libtofu disagree: the ratios would compare different work\n");
    return 1;
  }
  std::fflush(stdout);
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (MeshEntry& e : g_meshes) e.mesh = tofu::Mesh();
  return 0;
}
