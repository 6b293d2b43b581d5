// The renderer's entry points when libtofu is built without OSMesa/libpng
// (TOFU_WITH_OSMESA off or not found): each says so.
#include "core/error.h"
#include "tofu/tofu_render.h"

namespace {
tofu_status unsupported() {
  return tofu::fail(TOFU_E_UNSUPPORTED, "pictures are not built into this libtofu: install OSMesa and libpng "
                                        "(libosmesa6-dev libpng-dev) and build with -DTOFU_WITH_OSMESA=ON");
}
}  // namespace

extern "C" tofu_status tofu_renderer_create(const tofu_render_def*, tofu_renderer** out) {
  if (out) *out = nullptr;
  return unsupported();
}
extern "C" void tofu_renderer_destroy(tofu_renderer*) {}
extern "C" tofu_status tofu_renderer_set_camera(tofu_renderer*, const tofu_camera*) { return unsupported(); }
extern "C" tofu_status tofu_renderer_draw(tofu_renderer*, tofu_world*, const tofu_tool_def*, const uint8_t** rgba) {
  if (rgba) *rgba = nullptr;
  return unsupported();
}
extern "C" tofu_status tofu_renderer_write_png(const tofu_renderer*, const char*) { return unsupported(); }
extern "C" tofu_status tofu_write_png(const char*, const uint8_t*, uint32_t, uint32_t) { return unsupported(); }
