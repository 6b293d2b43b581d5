// The small world the checkpoint fuzzer loads into and the seed generator
// saves from: a 1 cm cube at 3.4 mm spacing, Table 1's def, the round
// stick resting on top. Both build it the same way, so a seed checkpoint
// passes the mesh, def and tool checks and the fuzzer reaches the state.
#pragma once

#include "tofu.hpp"
#include "tofu/tofu.h"

namespace fuzz {

// Empty on failure (tofu_last_error() says why).
inline tofu::Mesh make_small_mesh() {
  tofu_mesh_def d = tofu_mesh_def_default();
  d.size[0] = d.size[1] = d.size[2] = 0.01;
  tofu_mesh* m = nullptr;
  if (tofu_mesh_build(&d, &m) != TOFU_OK) return {};
  return tofu::Mesh(m);
}

inline tofu::World make_small_world(const tofu_mesh* m) {
  tofu_world_def d = tofu_world_def_paper();
  tofu_world* raw = nullptr;
  if (tofu_world_create(m, &d, &raw) != TOFU_OK) return {};
  tofu::World w(raw);
  const tofu_tool_def stick = tofu_tool_round_stick();
  const double top[3] = {0, 0.0101, 0};
  if (tofu_world_set_tool(raw, &stick) != TOFU_OK || tofu_world_set_tool_pose(raw, top, nullptr) != TOFU_OK) return {};
  return w;
}

}  // namespace fuzz
