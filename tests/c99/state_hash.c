/* Prints a hash of the cube press state after 3000 ticks: tests/check_simd.cmake
   runs it with and without TOFU_NO_SIMD=1 and requires the same bits.
   state_hash: the paper's model; state_hash solid: the solid model;
   state_hash substeps: the paper's model at 3 substeps a tick, whose later
   substeps run the spring and node passes as one sweep (sim/wavefront_pass.h). */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "tofu/tofu.h"

static uint64_t fnv1a(uint64_t h, const void* data, size_t bytes) {
  const unsigned char* p = (const unsigned char*)data;
  size_t i;
  for (i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

int main(int argc, char** argv) {
  tofu_mesh_def mdef = tofu_mesh_def_default();
  tofu_world_def wdef = argc > 1 && strcmp(argv[1], "solid") == 0 ? tofu_world_def_default() : tofu_world_def_paper();
  if (argc > 1 && strcmp(argv[1], "substeps") == 0) wdef.substeps = 3;
  tofu_tool_def stick = tofu_tool_round_stick();
  tofu_mesh* mesh = NULL;
  tofu_world* world = NULL;
  tofu_mesh_info info;
  tofu_step_report r;
  double pos[3] = {0.0003, 0.031, -0.0002};
  uint64_t h = 1469598103934665603ull;
  int t;
  if (tofu_mesh_build(&mdef, &mesh) || tofu_world_create(mesh, &wdef, &world) || tofu_world_set_tool(world, &stick)) {
    fprintf(stderr, "%s\n", tofu_last_error());
    return 1;
  }
  for (t = 0; t < 3000; ++t) { /* 9 mm deep at 3 mm/s: springs are cut */
    pos[1] = 0.031 - 3e-6 * t;
    tofu_world_set_tool_pose(world, pos, NULL);
    if (tofu_world_step(world, 1)) {
      fprintf(stderr, "%s\n", tofu_last_error());
      return 1;
    }
  }
  info.struct_size = sizeof info;  /* outputs are written to at most struct_size bytes */
  r.struct_size = sizeof r;
  tofu_mesh_get_info(mesh, &info);
  tofu_world_get_report(world, &r);
  h = fnv1a(h, tofu_world_positions(world), 3 * info.node_count * sizeof(double));
  h = fnv1a(h, tofu_world_velocities(world), 3 * info.node_count * sizeof(double));
  h = fnv1a(h, tofu_world_spring_alive(world), info.spring_count);
  h = fnv1a(h, r.tool_force, sizeof r.tool_force);
  h = fnv1a(h, &r.potential_energy, sizeof r.potential_energy);
  printf("%016llx %zu\n", (unsigned long long)h, r.springs_alive);
  tofu_world_destroy(world);
  tofu_mesh_destroy(mesh);
  return 0;
}
