#include "scenes.h"

#include <cstdio>
#include <utility>

namespace tofu_bench {

tofu::Mesh build_box(double edge) {
  try {
    return tofu::Mesh::box({edge, edge, edge});
  } catch (const tofu::Error& e) {
    std::fprintf(stderr, "tofu_mesh_build(box %g m) failed: %s\n", edge, e.what());
    return {};
  }
}

tofu_mesh_info info(const tofu_mesh* mesh) {
  tofu_mesh_info i{};
  i.struct_size = sizeof i;
  tofu_mesh_get_info(mesh, &i);
  return i;
}

tofu_world_def world_def(const tofu_mesh* mesh, uint32_t features, uint32_t substeps) {
  tofu_world_def d = tofu_world_def_paper();
  d.material.total_mass = kDensity * info(mesh).volume;
  d.features = features;
  d.substeps = substeps;
  return d;
}

namespace {
// Depth of the stick tip below the top face at tick t: from `depth` down to
// depth + 2 mm and back, at 1 um per tick (1 mm/s), so it stays in contact
// and the scene is the same however many iterations the harness runs.
double depth_at(double depth, uint64_t t) {
  const uint64_t period = 4000, u = t % period;
  const uint64_t down = u < period / 2 ? u : period - u;
  return depth + 1e-6 * double(down);
}
}  // namespace

void Press::tick() {
  const double pos[3] = {0, top - depth_at(depth, t++), 0};
  tofu_world_set_tool_pose(world.get(), pos, nullptr);
  tofu_world_step(world.get(), 1);
}

bool make_press(const tofu::Mesh& mesh, const tofu_world_def& def, double depth, double approach,
                uint32_t settle, Press* out) {
  Press p;
  try {
    p.world = tofu::World(mesh, def);
    p.world.set_tool(tofu::tools::round_stick());
  } catch (const tofu::Error& e) {
    std::fprintf(stderr, "the press's world failed: %s\n", e.what());
    return false;
  }
  // Bounds of the rest shape: the top face and its centre.
  const size_t n = mesh.node_count();
  const double* x = tofu_mesh_rest_positions(mesh.get());
  double top = x[1];
  for (size_t i = 0; i < n; ++i) top = x[3 * i + 1] > top ? x[3 * i + 1] : top;
  p.top = top;
  p.depth = depth;
  // The first pose after set_tool places the stick without a sweep.
  const double start[3] = {0, top + (approach > 0 ? 0.001 : -depth), 0};
  tofu_world_set_tool_pose(p.world.get(), start, nullptr);
  tofu_world_step(p.world.get(), 1);
  if (approach > 0) {
    for (double d = -0.001 + approach; d < depth; d += approach) {
      const double pos[3] = {0, top - d, 0};
      tofu_world_set_tool_pose(p.world.get(), pos, nullptr);
      tofu_world_step(p.world.get(), 1);
    }
  }
  for (uint32_t i = 0; i < settle; ++i) p.tick();
  *out = std::move(p);
  return true;
}

}  // namespace tofu_bench
