// Step 4, eq 8: a spring longer than l_p l0 is cut; a cut spring exerts no
// force afterwards (spring_forces.cpp skips it).
#include "sim/world.h"

namespace tofu {

size_t cut_overstretched_springs(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t s = mesh.spring_count();
  const double* x = w.positions.data();
  const uint32_t* ends = mesh.springs.data();
  const double* limit2 = w.cut_length_squared.data();
  uint8_t* alive = w.spring_alive.data();
  size_t cut = 0;
  for (size_t e = 0; e < s; ++e) {
    if (!alive[e]) continue;
    const size_t a = 3 * size_t(ends[2 * e]), b = 3 * size_t(ends[2 * e + 1]);
    const double dx = x[b] - x[a], dy = x[b + 1] - x[a + 1], dz = x[b + 2] - x[a + 2];
    if (dx * dx + dy * dy + dz * dz > limit2[e]) {
      alive[e] = 0;
      ++cut;
    }
  }
  return cut;
}

}  // namespace tofu
