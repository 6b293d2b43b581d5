/* The paper's experiment (section 3.2): a 3 cm, 30 g tofu cube with Table 1
 * parameters, pressed to the bottom by the 8 mm round stick at 1 mm/s.
 * Prints the mesh, the downward reaction force against depth (figure 10)
 * and a summary. Usage: paper_cube_press [force.csv]                       */
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "tofu/tofu.h"

static double now_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char** argv) {
  const double start_height = 0.031; /* 1 mm above the top face */
  const double speed = 0.001;        /* m/s, downward */
  tofu_mesh_def mdef = tofu_mesh_def_default();
  tofu_world_def wdef = tofu_world_def_paper();
  tofu_tool_def stick = tofu_tool_round_stick();
  tofu_mesh* mesh = NULL;
  tofu_world* world = NULL;
  tofu_mesh_info info;
  tofu_step_report r;
  FILE* csv = NULL;
  double pose[3] = {0.0, start_height, 0.0};
  double peak = 0.0, t0, elapsed, first_cut_depth = -1.0;
  uint32_t ticks, t;
  size_t total_cut = 0;

  if (tofu_mesh_build(&mdef, &mesh) != TOFU_OK || tofu_world_create(mesh, &wdef, &world) != TOFU_OK ||
      tofu_world_set_tool(world, &stick) != TOFU_OK) {
    fprintf(stderr, "setup failed: %s\n", tofu_last_error());
    return 1;
  }
  info.struct_size = sizeof info; /* an output is written to at most struct_size bytes */
  r.struct_size = sizeof r;
  tofu_mesh_get_info(mesh, &info);
  printf("libtofu %u: the paper's cube press\n", tofu_version());
  printf("mesh: %zu nodes (%zu surface, %zu inner), %zu springs, %zu tets, volume %.3f cm^3\n",
         info.node_count, info.surface_node_count, info.node_count - info.surface_node_count,
         info.spring_count, info.tet_count, info.volume * 1e6);
  printf("      paper: 600 nodes (306 surface, 294 inner), 6994 springs\n");
  if (argc > 1) {
    csv = fopen(argv[1], "w");
    if (csv) fprintf(csv, "time_s,depth_m,force_x_N,force_y_N,force_z_N,filtered_y_N,springs_alive\n");
  }

  ticks = (uint32_t)(start_height / speed / wdef.time_step + 0.5);
  printf("\n  depth(mm)  F_b,y(N)  springs cut\n");
  t0 = now_seconds();
  for (t = 1; t <= ticks; ++t) {
    pose[1] = start_height - speed * wdef.time_step * t;
    if (pose[1] < 0) pose[1] = 0;
    tofu_world_set_tool_pose(world, pose, NULL);
    if (tofu_world_step(world, 1) != TOFU_OK) {
      fprintf(stderr, "tick %u failed: %s\n", t, tofu_last_error());
      return 1;
    }
    tofu_world_get_report(world, &r);
    total_cut += r.springs_cut_last_tick;
    if (r.springs_cut_last_tick && first_cut_depth < 0) first_cut_depth = 0.03 - pose[1];
    if (r.tool_force_filtered[1] > peak) peak = r.tool_force_filtered[1];
    if (csv && t % 10 == 0)
      fprintf(csv, "%.4f,%.6f,%.6g,%.6g,%.6g,%.6g,%zu\n", r.time, 0.03 - pose[1], r.tool_force[0],
              r.tool_force[1], r.tool_force[2], r.tool_force_filtered[1], r.springs_alive);
    if (t % 3000 == 0)
      printf("  %8.1f  %8.4f  %11zu\n", (0.03 - pose[1]) * 1e3, r.tool_force_filtered[1], total_cut);
  }
  elapsed = now_seconds() - t0;
  printf("\nsummary: %u ticks (%.1f s simulated) in %.2f s: %.0f ticks/s (paper: 350)\n", ticks,
         ticks * wdef.time_step, elapsed, ticks / elapsed);
  printf("         springs cut %zu of %zu; first cut at %.2f mm depth\n", total_cut, info.spring_count,
         first_cut_depth * 1e3);
  printf("         peak F_b,y %.4f N, final F_b,y %.4f N, stick tip at y = %.4f m\n", peak,
         r.tool_force_filtered[1], pose[1]);
  if (csv) fclose(csv);
  tofu_world_destroy(world);
  tofu_mesh_destroy(mesh);
  return 0;
}
