// tofu_peak_memory: peak resident memory for the 1M-spring box (docs/performance.md).
// Builds the box (3.4 mm spacing, about 1M springs), creates a world with
// every feature on, runs 100 ticks, and prints as one JSON object the
// resident set after each stage (VmRSS), the peak (getrusage ru_maxrss and
// VmHWM), tofu_world_memory_bytes, and the mesh's public arrays computed
// from tofu_mesh_get_info counts. Option: the box edge in m (0.158).
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "scenes.h"

using namespace tofu_bench;

namespace {

// A field of /proc/self/status in kB (VmRSS, VmHWM), or -1.
long status_kb(const char* field) {
  FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  long kb = -1;
  const size_t n = std::strlen(field);
  while (std::fgets(line, sizeof line, f))
    if (!std::strncmp(line, field, n) && line[n] == ':') kb = std::atol(line + n + 1);
  std::fclose(f);
  return kb;
}

long maxrss_kb() {
  struct rusage u {};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;  // kB on Linux
}

}  // namespace

int main(int argc, char** argv) {
  const double edge = argc > 1 ? std::atof(argv[1]) : kEdge1M;
  const long rss_start = status_kb("VmRSS");
  const tofu::Mesh mesh = build_box(edge);
  if (!mesh) return 1;
  const long rss_mesh = status_kb("VmRSS"), peak_mesh = maxrss_kb();
  const tofu_mesh_info mi = mesh.info();
  tofu::World world;
  try {
    world = tofu::World(mesh, world_def(mesh.get(), TOFU_FEATURE_ALL));
  } catch (const tofu::Error& e) {
    std::fprintf(stderr, "tofu_world_create: %s\n", e.what());
    return 1;
  }
  const long rss_world = status_kb("VmRSS");
  if (tofu_world_step(world.get(), 100) != TOFU_OK) {
    std::fprintf(stderr, "tofu_world_step: %s\n", tofu_last_error());
    return 1;
  }
  const long rss_ticks = status_kb("VmRSS");
  // The mesh arrays the public API hands out: rest positions (3 doubles per
  // node), surface flags (1 byte per node), springs (2 uint32), rest lengths
  // (1 double), tets (4 uint32), tet springs (6 uint32). The mesh holds more
  // inside (node masses, adjacency): that shows in the resident set only.
  const size_t mesh_public = mi.node_count * (3 * sizeof(double) + 1) +
                             mi.spring_count * (2 * sizeof(uint32_t) + sizeof(double)) +
                             mi.tet_count * (4 + 6) * sizeof(uint32_t);
  const size_t world_bytes = world.memory_bytes();
  std::printf("{\"edge\": %.4f, \"nodes\": %zu, \"springs\": %zu, \"tets\": %zu, "
              "\"world_bytes\": %zu, \"mesh_public_bytes\": %zu, "
              "\"rss_start_kb\": %ld, \"rss_after_mesh_kb\": %ld, \"peak_after_mesh_kb\": %ld, "
              "\"rss_after_world_kb\": %ld, \"rss_after_100_ticks_kb\": %ld, "
              "\"ru_maxrss_kb\": %ld, \"vmhwm_kb\": %ld}\n",
              edge, mi.node_count, mi.spring_count, mi.tet_count, world_bytes, mesh_public, rss_start, rss_mesh,
              peak_mesh, rss_world, rss_ticks, maxrss_kb(), status_kb("VmHWM"));
  return 0;
}
