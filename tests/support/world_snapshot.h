// Every byte of a world's state that a tick or a checkpoint may change:
// positions, velocities, live springs, the report and the tool pose, in one
// buffer to compare with memcmp. Shared by tests/bad_inputs (a failed call
// changes nothing) and fuzz/fuzz_checkpoint.cpp (a refused load neither).
#pragma once

#include <cstring>
#include <vector>

#include "tofu/tofu.h"

namespace tofu_test {

inline std::vector<unsigned char> world_snapshot(const tofu_world* w) {
  std::vector<unsigned char> b;
  const auto add = [&b](const void* p, size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    b.insert(b.end(), c, c + n);
  };
  const size_t n = tofu_world_node_count(w);
  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  tofu_mesh_get_info(tofu_world_mesh(w), &info);
  add(tofu_world_positions(w), 3 * n * sizeof(double));
  add(tofu_world_velocities(w), 3 * n * sizeof(double));
  add(tofu_world_spring_alive(w), info.spring_count);
  tofu_step_report r;
  std::memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  tofu_world_get_report(w, &r);
  add(&r, sizeof r);
  double p[3], q[4];
  tofu_world_get_tool_pose(w, p, q);
  add(p, sizeof p);
  add(q, sizeof q);
  return b;
}

}  // namespace tofu_test
