// tofu_render_def_default: built with or without OSMesa, so a scene can be
// read (and its pictures configured) by a library without the renderer.
#include "tofu/tofu_render.h"

extern "C" tofu_render_def tofu_render_def_default(void) {
  tofu_render_def d{};
  d.struct_size = sizeof d;
  d.width = 640;
  d.height = 480;
  // Front, right and above the paper's 3 cm cube (bottom on y = 0).
  d.camera.eye[0] = 0.055;
  d.camera.eye[1] = 0.065;
  d.camera.eye[2] = 0.095;
  d.camera.target[0] = 0.0;
  d.camera.target[1] = 0.012;
  d.camera.target[2] = 0.0;
  d.camera.up[1] = 1.0;
  d.camera.fov_y = 30.0;
  const float object[3] = {0.93f, 0.90f, 0.78f};   // tofu
  const float fracture[3] = {0.95f, 0.62f, 0.30f}; // broken faces stand out
  const float tool[3] = {0.45f, 0.50f, 0.62f};
  const float ground[3] = {0.35f, 0.42f, 0.35f};
  const float background[3] = {0.12f, 0.13f, 0.16f};
  for (int k = 0; k < 3; ++k) {
    d.object_color[k] = object[k];
    d.fracture_color[k] = fracture[k];
    d.tool_color[k] = tool[k];
    d.ground_color[k] = ground[k];
    d.background[k] = background[k];
  }
  d.draw_tool = 1;
  d.draw_ground = 1;
  return d;
}
