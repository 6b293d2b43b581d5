/* The paper's three objects (section 2.2 and 3.3) built as spring networks,
 * with their node and spring counts beside the paper's and the volume
 * error against the exact shape. The counts are compared, not forced: the
 * paper does not say exactly how its lattice was carved.
 * Usage: paper_meshes [spacing_m]   (default 0.0034, the paper's 3.4 mm)   */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "tofu/tofu.h"

#define PI 3.14159265358979323846

typedef struct paper_object {
  const char* name;
  tofu_mesh_def def;
  double exact_volume; /* m^3 */
  int paper_surface, paper_inner, paper_springs;
} paper_object;

/* Processor time: plain C99, and the build is single-threaded. */
static double now_seconds(void) { return (double)clock() / CLOCKS_PER_SEC; }

int main(int argc, char** argv) {
  const double spacing = argc > 1 ? atof(argv[1]) : 0.0034;
  paper_object objects[3];
  int i, failures = 0;

  objects[0].name = "3 cm cube";
  objects[0].def = tofu_mesh_def_default();
  objects[0].exact_volume = 0.03 * 0.03 * 0.03;
  objects[0].paper_surface = 306;
  objects[0].paper_inner = 294;
  objects[0].paper_springs = 6994;

  objects[1].name = "3x3x1 cm block";
  objects[1].def = tofu_mesh_def_default();
  objects[1].def.size[1] = 0.01; /* 1 cm high */
  objects[1].exact_volume = 0.03 * 0.01 * 0.03;
  objects[1].paper_surface = 382;
  objects[1].paper_inner = 314;
  objects[1].paper_springs = 7954;

  objects[2].name = "2 cm-radius sphere";
  objects[2].def = tofu_mesh_def_default();
  objects[2].def.shape = TOFU_SHAPE_SPHERE;
  objects[2].def.radius = 0.02;
  objects[2].exact_volume = 4.0 / 3.0 * PI * 0.02 * 0.02 * 0.02;
  objects[2].paper_surface = 370;
  objects[2].paper_inner = 305;
  objects[2].paper_springs = 8041;

  printf("spacing %.4g m, relaxation %u iterations per phase\n\n", spacing, objects[0].def.relax_iterations);
  printf("%-20s %17s %17s %17s %7s %9s %8s\n", "object", "surface (paper)", "inner (paper)", "springs (paper)",
         "tets", "vol err", "build");
  for (i = 0; i < 3; ++i) {
    paper_object* o = &objects[i];
    tofu_mesh* mesh = NULL;
    tofu_mesh_info info;
    tofu_status s;
    double t0;
    o->def.spacing = spacing;
    t0 = now_seconds();
    s = tofu_mesh_build(&o->def, &mesh);
    if (s != TOFU_OK) {
      fprintf(stderr, "%s: %s: %s\n", o->name, tofu_status_string(s), tofu_last_error());
      ++failures;
      continue;
    }
    t0 = now_seconds() - t0;
    info.struct_size = sizeof info;
    tofu_mesh_get_info(mesh, &info);
    printf("%-20s %8zu (%6d) %8zu (%6d) %8zu (%6d) %7zu %+8.2f%% %6.1f ms\n", o->name, info.surface_node_count,
           o->paper_surface, info.node_count - info.surface_node_count, o->paper_inner, info.spring_count,
           o->paper_springs, info.tet_count, 100.0 * (info.volume / o->exact_volume - 1.0), 1e3 * t0);
    tofu_mesh_destroy(mesh);
  }
  return failures ? 1 : 0;
}
