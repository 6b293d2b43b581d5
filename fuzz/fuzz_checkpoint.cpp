// tofu_world_load on any bytes written to a file, into a fresh small world
// (fuzz_world.h). A failed load must leave the world exactly as it was
// (positions, velocities, alive springs, report and tool pose compared bit
// for bit with a world that never saw a load); a successful one must give
// a world that ticks to finite state or refuses the tick.
#include <cstring>
#include <vector>

#include "fuzz_common.h"
#include "fuzz_world.h"
#include "tofu/tofu_io.h"

namespace {

const tofu_mesh* g_mesh = nullptr;

std::vector<unsigned char> snapshot(const tofu_world* w) {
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

std::vector<unsigned char> g_pristine;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_mesh = fuzz::make_small_mesh();
  if (!g_mesh) fuzz::violated("cannot build the small mesh", tofu_last_error());
  tofu_world* w = fuzz::make_small_world(g_mesh);
  if (!w) fuzz::violated("cannot make the small world", tofu_last_error());
  g_pristine = snapshot(w);
  tofu_world_destroy(w);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = fuzz::write_input("checkpoint.h5", data, size);
  tofu_world* w = fuzz::make_small_world(g_mesh);
  FUZZ_CHECK(w != nullptr, "make_small_world");
  const tofu_status s = tofu_world_load(w, path.c_str());
  fuzz::check_status(s);
  if (s != TOFU_OK) {
    FUZZ_CHECK(snapshot(w) == g_pristine, "a failed tofu_world_load changed the world");
  } else {
    for (int i = 0; i < 3; ++i) {
      const tofu_status t = tofu_world_step(w, 1);
      fuzz::check_status(t);
      fuzz::check_report(w);
      if (t != TOFU_OK) break;
    }
  }
  tofu_world_destroy(w);
  return 0;
}
