// Two builds of libtofu timed in one process, their batches interleaved, so
// that a change of a few percent shows on a machine shared with other jobs:
// each build is loaded on its own (dlopen, RTLD_LOCAL), gets the same world
// (the paper's model on a box of the given edge at the default spacing),
// and the two step in turn, A B then B A, round after round. What counts is
// the median of the per-round ratios B/A: both builds of a round met the
// same load.
//
//   tofu_bench_ab A/libtofu.so B/libtofu.so [edge_m features substeps ticks rounds model]
//   (defaults: 0.03 m, no features, 1 substep, 50 ticks a batch, 150 rounds,
//   model "paper"; "solid": tofu_world_def_default(), substeps 0 its automatic ones)
//
// Copy each build's libtofu.so somewhere of its own first (a build tree is
// rewritten by the next build). CPU time of this thread, as tofu_bench.
#include <dlfcn.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tofu/tofu.h"

namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The few entry points a build is driven through, looked up in its own copy.
struct Build {
  tofu_mesh_def (*mesh_def_default)();
  tofu_status (*mesh_build)(const tofu_mesh_def*, tofu_mesh**);
  tofu_world_def (*world_def_paper)();
  tofu_world_def (*world_def_default)();
  tofu_status (*world_create)(const tofu_mesh*, const tofu_world_def*, tofu_world**);
  tofu_status (*world_step)(tofu_world*, uint32_t);
  const char* (*last_error)();
  tofu_world* world = nullptr;
};

template <class F>
void look_up(void* library, const char* name, F& out) {
  void* symbol = dlsym(library, name);
  if (!symbol) {
    std::fprintf(stderr, "tofu_bench_ab: %s not found: %s\n", name, dlerror());
    std::exit(1);
  }
  out = reinterpret_cast<F>(symbol);
}

Build load(const char* path, double edge, uint32_t features, uint32_t substeps, bool solid) {
  void* library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!library) {
    std::fprintf(stderr, "tofu_bench_ab: %s\n", dlerror());
    std::exit(1);
  }
  Build b{};
  look_up(library, "tofu_mesh_def_default", b.mesh_def_default);
  look_up(library, "tofu_mesh_build", b.mesh_build);
  look_up(library, "tofu_world_def_paper", b.world_def_paper);
  look_up(library, "tofu_world_def_default", b.world_def_default);
  look_up(library, "tofu_world_create", b.world_create);
  look_up(library, "tofu_world_step", b.world_step);
  look_up(library, "tofu_last_error", b.last_error);
  tofu_mesh_def mdef = b.mesh_def_default();
  mdef.size[0] = mdef.size[1] = mdef.size[2] = edge;
  tofu_world_def wdef = solid ? b.world_def_default() : b.world_def_paper();
  wdef.features = features;
  wdef.substeps = substeps;
  tofu_mesh* mesh = nullptr;
  if (b.mesh_build(&mdef, &mesh) || b.world_create(mesh, &wdef, &b.world) || b.world_step(b.world, 20)) {
    std::fprintf(stderr, "tofu_bench_ab: %s: %s\n", path, b.last_error());
    std::exit(1);
  }
  return b;  // the mesh lives as long as the process
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: tofu_bench_ab A/libtofu.so B/libtofu.so [edge_m features substeps ticks rounds model]\n");
    return 2;
  }
  const double edge = argc > 3 ? std::atof(argv[3]) : 0.03;
  const uint32_t features = argc > 4 ? uint32_t(std::atoi(argv[4])) : 0;
  const uint32_t substeps = argc > 5 ? uint32_t(std::atoi(argv[5])) : 1;
  const uint32_t ticks = argc > 6 ? uint32_t(std::atoi(argv[6])) : 50;
  const int rounds = argc > 7 ? std::atoi(argv[7]) : 150;
  const std::string model = argc > 8 ? argv[8] : "paper";
  if (model != "paper" && model != "solid") {
    std::fprintf(stderr, "tofu_bench_ab: model must be paper or solid\n");
    return 2;
  }
  if (!(edge > 0) || ticks == 0 || rounds <= 0) {
    std::fprintf(stderr, "tofu_bench_ab: edge, ticks and rounds must be > 0\n");
    return 2;
  }
  const bool solid = model == "solid";
  Build builds[2] = {load(argv[1], edge, features, substeps, solid), load(argv[2], edge, features, substeps, solid)};
  std::vector<double> time[2], ratio;
  for (int r = 0; r < rounds; ++r) {
    double t[2];
    for (int k = 0; k < 2; ++k) {
      const int j = (r & 1) ? 1 - k : k;  // A B, then B A
      const double t0 = cpu_seconds();
      if (builds[j].world_step(builds[j].world, ticks)) {
        std::fprintf(stderr, "tofu_bench_ab: %s\n", builds[j].last_error());
        return 1;
      }
      t[j] = (cpu_seconds() - t0) / ticks;
    }
    time[0].push_back(t[0]), time[1].push_back(t[1]), ratio.push_back(t[1] / t[0]);
  }
  std::printf("A %.2f us a tick (median), B %.2f us; B/A %.3f (median of %d rounds of %u ticks)\n",
              1e6 * median(time[0]), 1e6 * median(time[1]), median(ratio), rounds, ticks);
  return 0;
}
