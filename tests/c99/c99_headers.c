/* tofu_scene.h, tofu_io.h and tofu_render.h from plain C99 (-pedantic). */
#include <stdio.h>
#include <string.h>

#include "tofu/tofu_io.h"
#include "tofu/tofu_render.h"
#include "tofu/tofu_scene.h"

static int failures = 0;
#define CHECK(cond)                                                              \
  do {                                                                           \
    if (!(cond)) {                                                               \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);    \
      ++failures;                                                                \
    }                                                                            \
  } while (0)

int main(void) {
  tofu_scene* scene = NULL;
  tofu_scene_info info;
  tofu_scene_run_def run = tofu_scene_run_def_default();
  tofu_render_def render = tofu_render_def_default();
  tofu_recording_def rec = tofu_recording_def_default();
  tofu_status s;

  CHECK(run.struct_size == sizeof run && run.progress == NULL);
  CHECK(sizeof(((tofu_scene_info*)0)->motion) == 4); /* an int32_t naming a tofu_scene_motion */
  CHECK(render.struct_size == sizeof render && render.width == 640 && render.height == 480);
  CHECK(rec.struct_size == sizeof rec && rec.rate == 100.0);
  s = tofu_scene_parse(tofu_scene_default_json(), NULL, &scene);
  if (s == TOFU_OK) {
    memset(&info, 0, sizeof info);
    CHECK(tofu_scene_get_info(scene, &info) == TOFU_OK);
    CHECK(info.ticks == 31000 && info.motion == TOFU_SCENE_MOTION_WAYPOINTS);
    CHECK(strcmp(info.output_directory, "tofu-out") == 0);
  } else {
    CHECK(s == TOFU_E_UNSUPPORTED);
  }
  tofu_scene_destroy(scene);
  s = tofu_scene_parse("{\"tool\": {\"radius\": -1}}", NULL, &scene);
  CHECK(s == TOFU_E_PARSE || s == TOFU_E_UNSUPPORTED);
  CHECK(scene == NULL);
  if (s == TOFU_E_PARSE) CHECK(strstr(tofu_last_error(), "tool.radius") != NULL);
  if (failures) return 1;
  puts("tofu_scene.h, tofu_io.h, tofu_render.h: C99 OK");
  return 0;
}
