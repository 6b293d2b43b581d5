// tofu_scene_parse on any text (the parse entry point of tofu_scene.h; the
// scene is not run). On success the info is read and the scripted motion
// sampled: every pose it gives is finite.
#include <string>

#include "fuzz_common.h"
#include "tofu/tofu_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  tofu_scene* scene = nullptr;
  const tofu_status s = tofu_scene_parse(text.c_str(), fuzz::scratch_dir().c_str(), &scene);
  fuzz::check_status(s);
  if (s != TOFU_OK) {
    FUZZ_CHECK(scene == nullptr, "a failed parse returned a scene");
    return 0;
  }
  const tofu::Scene owner(scene);
  tofu_scene_info info{};
  info.struct_size = sizeof info;
  FUZZ_CHECK(tofu_scene_get_info(scene, &info) == TOFU_OK, "get_info failed");
  FUZZ_CHECK(std::isfinite(info.duration) && info.duration >= 0, "duration");
  FUZZ_CHECK(info.world.time_step > 0, "time_step");
  const double times[] = {0, 0.5 * info.duration, info.duration, 2 * info.duration + 1};
  for (double t : times) {
    double p[3], q[4];
    const tofu_status ps = tofu_scene_tool_pose(scene, t, p, q);
    fuzz::check_status(ps);
    if (ps == TOFU_OK) {
      FUZZ_CHECK(fuzz::finite_n(p, 3), "non-finite scripted position");
      FUZZ_CHECK(fuzz::finite_n(q, 4), "non-finite scripted orientation");
    }
  }
  return 0;
}
