// tofu_world_load on any bytes written to a file, into a fresh small world
// (fuzz_world.h). A failed load must leave the world exactly as it was
// (positions, velocities, alive springs, report and tool pose compared bit
// for bit with a world that never saw a load); a successful one must give
// a world that ticks to finite state or refuses the tick.
#include "../tests/support/world_snapshot.h"
#include <cstring>
#include <vector>

#include "fuzz_common.h"
#include "fuzz_world.h"
#include "tofu/tofu_io.h"

namespace {

const tofu_mesh* g_mesh = nullptr;

std::vector<unsigned char> snapshot(const tofu_world* w) { return tofu_test::world_snapshot(w); }

std::vector<unsigned char> g_pristine;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_mesh = fuzz::make_small_mesh().release();  // for the whole process
  if (!g_mesh) fuzz::violated("cannot build the small mesh", tofu_last_error());
  const tofu::World w = fuzz::make_small_world(g_mesh);
  if (!w) fuzz::violated("cannot make the small world", tofu_last_error());
  g_pristine = snapshot(w.get());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = fuzz::write_input("checkpoint.h5", data, size);
  const tofu::World owner = fuzz::make_small_world(g_mesh);
  tofu_world* w = owner.get();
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
  return 0;
}
