/* The public header from plain C99: defaults, errors, a short press. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tofu/tofu.h"

static int failures = 0;
#define CHECK(cond)                                                   \
  do {                                                                \
    if (!(cond)) {                                                    \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                     \
    }                                                                 \
  } while (0)

int main(void) {
  tofu_mesh_def mdef = tofu_mesh_def_default();
  tofu_world_def wdef = tofu_world_def_paper();
  tofu_mesh* mesh = NULL;
  tofu_world* world = NULL;
  tofu_tool_def stick = tofu_tool_round_stick();
  tofu_step_report report;
  double pose[3] = {0.0, 0.0305, 0.0};
  size_t i, n;
  uint32_t t;

  CHECK(tofu_version() == TOFU_VERSION);
  /* Enum-valued fields are int32_t (their enum named in a comment): 4 bytes whatever the compiler. */
  CHECK(sizeof(((tofu_mesh_def*)0)->shape) == 4 && sizeof(((tofu_tool_def*)0)->shape) == 4);
  CHECK(sizeof(((tofu_world_def*)0)->integrator) == 4);
  CHECK(tofu_version() == TOFU_VERSION_MAJOR * 10000 + TOFU_VERSION_MINOR * 100 + TOFU_VERSION_PATCH);
  CHECK(strcmp(tofu_status_string(TOFU_E_UNSTABLE), "TOFU_E_UNSTABLE") == 0);
  CHECK(strcmp(tofu_status_string(TOFU_OK), "TOFU_OK") == 0);

  /* Table 1. */
  CHECK(wdef.material.total_mass == 0.030 && wdef.material.spring_k == 30.0);
  CHECK(wdef.material.damping_alpha == 30.0 && wdef.material.stretch_limit == 1.3);
  CHECK(wdef.material.friction_static == 3.0 && wdef.material.friction_dynamic == 1.5);
  CHECK(wdef.time_step == 0.001 && wdef.substeps == 1 && wdef.force_filter_window == 5);
  CHECK(wdef.integrator == TOFU_INTEGRATOR_EXPONENTIAL && wdef.gravity[1] == -9.81);
  CHECK(mdef.spacing == 0.0034 && mdef.size[0] == 0.03);

  /* A bad field: named status, a sentence, nothing created. */
  mdef.spacing = -1.0;
  CHECK(tofu_mesh_build(&mdef, &mesh) == TOFU_E_INVALID_ARGUMENT);
  CHECK(mesh == NULL);
  CHECK(strstr(tofu_last_error(), "spacing") != NULL);
  mdef.spacing = 0.0034;
  CHECK(tofu_mesh_build(NULL, &mesh) == TOFU_E_INVALID_ARGUMENT);
  tofu_mesh_destroy(NULL);
  tofu_world_destroy(NULL);

  CHECK(tofu_mesh_build(&mdef, &mesh) == TOFU_OK);
  if (!mesh) return 1;
  wdef.material.spring_k = NAN;
  CHECK(tofu_world_create(mesh, &wdef, &world) == TOFU_E_INVALID_ARGUMENT);
  CHECK(world == NULL && strstr(tofu_last_error(), "spring_k") != NULL);
  wdef.material.spring_k = 30.0;
  CHECK(tofu_world_create(mesh, &wdef, &world) == TOFU_OK);
  if (!world) return 1;

  /* Press the stick 3 mm into the top at 1 mm/s. */
  CHECK(tofu_world_set_tool(world, &stick) == TOFU_OK);
  for (t = 0; t < 3500; ++t) {
    pose[1] = 0.0305 - 0.001 * 0.001 * t;
    CHECK(tofu_world_set_tool_pose(world, pose, NULL) == TOFU_OK);
    if (tofu_world_step(world, 1) != TOFU_OK) {
      fprintf(stderr, "step: %s\n", tofu_last_error());
      ++failures;
      break;
    }
  }
  report.struct_size = sizeof report; /* an output is written to at most struct_size bytes */
  CHECK(tofu_world_get_report(world, &report) == TOFU_OK);
  CHECK(report.tick == 3500);
  CHECK(report.contact_count > 0);
  CHECK(report.tool_force_filtered[1] > 0); /* the object pushes the stick up */
  n = tofu_world_node_count(world);
  for (i = 0; i < 3 * n; ++i) CHECK(isfinite(tofu_world_positions(world)[i]));

  tofu_world_destroy(world);
  tofu_mesh_destroy(mesh);
  if (failures) fprintf(stderr, "%d checks failed\n", failures);
  else printf("c99 API test: all checks passed\n");
  return failures ? 1 : 0;
}
