/*
 * libtofu pictures: an off-screen renderer (OSMesa) that draws a world's
 * visible surface (outer faces and fracture faces, tofu_world_surface), the
 * tool and the ground with lighting, at a chosen size and camera, to RGBA
 * in memory and to PNG (libpng).
 *
 * Optional part: built with OSMesa and libpng (TOFU_WITH_OSMESA); without
 * it every call returns TOFU_E_UNSUPPORTED. One renderer per thread.
 */
#ifndef TOFU_TOFU_RENDER_H
#define TOFU_TOFU_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "tofu.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tofu_renderer tofu_renderer;

typedef struct tofu_camera {
  double eye[3];        /* m, world frame                              */
  double target[3];     /* m, the point looked at                      */
  double up[3];         /* (0, 1, 0)                                   */
  double fov_y;         /* degrees, vertical field of view (30)        */
} tofu_camera;

typedef struct tofu_render_def {
  uint32_t struct_size;
  uint32_t width, height;      /* pixels (640 x 480), 1..8192            */
  tofu_camera camera;          /* default: front, above, on the 3 cm cube */
  float object_color[3];       /* outer faces, linear RGB 0..1 (tofu)    */
  float fracture_color[3];     /* fracture faces                         */
  float tool_color[3];
  float ground_color[3];
  float background[3];
  int draw_tool;               /* 1 */
  int draw_ground;             /* 1 */
} tofu_render_def;

TOFU_API tofu_render_def tofu_render_def_default(void);
TOFU_API tofu_status tofu_renderer_create(const tofu_render_def* def, tofu_renderer** out);
TOFU_API void tofu_renderer_destroy(tofu_renderer* renderer);
TOFU_API tofu_status tofu_renderer_set_camera(tofu_renderer* renderer, const tofu_camera* camera);
/* Draws the world (which needs TOFU_FEATURE_RENDER_GEOMETRY). `tool` gives
   the shape to draw at the world's tool pose (NULL: no tool drawn). *rgba
   (may be NULL) points to width*height*4 bytes, top row first, owned by the
   renderer until the next draw. */
TOFU_API tofu_status tofu_renderer_draw(tofu_renderer* renderer, tofu_world* world,
                                        const tofu_tool_def* tool, const uint8_t** rgba);
/* Writes the last drawn image as a PNG. */
TOFU_API tofu_status tofu_renderer_write_png(const tofu_renderer* renderer, const char* path);
/* Any RGBA image (top row first) as a PNG. */
TOFU_API tofu_status tofu_write_png(const char* path, const uint8_t* rgba, uint32_t width,
                                    uint32_t height);

#ifdef __cplusplus
}
#endif

#endif /* TOFU_TOFU_RENDER_H */
