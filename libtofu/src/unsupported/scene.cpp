// Scene files when libtofu is built without nlohmann-json (TOFU_WITH_SCENE
// off or not found): each entry point says so.
#include "core/error.h"
#include "tofu/tofu_scene.h"

namespace {
tofu_status unsupported() {
  return tofu::fail(TOFU_E_UNSUPPORTED, "scene files are not built into this libtofu: install "
                                        "nlohmann-json3-dev and build with -DTOFU_WITH_SCENE=ON");
}
// An entry point that makes something: *out = NULL, then the sentence.
template <class T>
tofu_status makes_nothing(T** out) {
  if (out) *out = nullptr;
  return unsupported();
}
}  // namespace

extern "C" tofu_status tofu_scene_load(const char*, tofu_scene** out) { return makes_nothing(out); }
extern "C" tofu_status tofu_scene_parse(const char*, const char*, tofu_scene** out) {
  return makes_nothing(out);
}
extern "C" tofu_status tofu_scene_load_with(const char*, const char* const*, size_t, tofu_scene** out) {
  return makes_nothing(out);
}
extern "C" tofu_status tofu_scene_parse_with(const char*, const char*, const char* const*, size_t, tofu_scene** out) {
  return makes_nothing(out);
}
extern "C" void tofu_scene_destroy(tofu_scene*) {}
extern "C" const char* tofu_scene_default_json(void) { return ""; }
extern "C" tofu_status tofu_scene_get_info(const tofu_scene*, tofu_scene_info*) { return unsupported(); }
extern "C" tofu_status tofu_scene_tool_pose(const tofu_scene*, double, double*, double*) { return unsupported(); }
extern "C" tofu_scene_run_def tofu_scene_run_def_default(void) {
  tofu_scene_run_def d{};
  d.struct_size = sizeof d;
  d.progress_interval = 0.1;
  return d;
}
extern "C" tofu_status tofu_scene_run(const tofu_scene*, const tofu_scene_run_def*, tofu_scene_summary*) {
  return unsupported();
}
extern "C" tofu_status tofu_scene_build_mesh(const tofu_scene*, tofu_mesh** out) {
  return makes_nothing(out);
}
extern "C" tofu_status tofu_scene_create_world(const tofu_scene*, const tofu_mesh*, tofu_world** out) {
  return makes_nothing(out);
}
