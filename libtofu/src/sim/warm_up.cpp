// A servo loop sleeps between ticks; meanwhile other work on the core
// evicts the world from its caches, and the next tick pays the misses on
// its deadline. Reading the arrays a little before the deadline moves that
// cost off the tick. The arrays are those of the state list
// (sim/world_state.h), so a new entry is warmed as soon as it is listed.
#include "sim/warm_up.h"

#include <cstdint>
#include <vector>

#include "sim/solid.h"
#include "sim/world_state.h"

namespace tofu {
namespace {

constexpr size_t kLine = 64;

// One load per cache line; the sum keeps the loads from being dropped.
template <class T>
uint8_t touch(const T&) {
  return 0;  // a scalar member: it lives in the world's struct, warmed with its neighbours
}
template <class T, class A>
uint8_t touch(const std::vector<T, A>& v) {
  const auto* p = reinterpret_cast<const uint8_t*>(v.data());
  const size_t bytes = v.size() * sizeof(T);
  uint8_t sum = 0;
  for (size_t b = 0; b < bytes; b += kLine) sum = uint8_t(sum + p[b]);
  return sum;
}
uint8_t touch(const ForceCache&) { return 0; }  // a few bytes a node, read by the contacts only

}  // namespace

void warm_working_set(const tofu_world& w) {
  uint8_t sum = 0;
#define TOFU_WARM_STATE(id, path, member, width, since, tick, set) \
  sum = uint8_t(sum + touch(w.member) + touch(w.guard.before->id));
  TOFU_WORLD_STATE(TOFU_WARM_STATE)
#undef TOFU_WARM_STATE
#define TOFU_WARM_MEMBER(member) sum = uint8_t(sum + touch(w.member));
  TOFU_WORLD_DERIVED(TOFU_WARM_MEMBER)
  TOFU_WORLD_CONSTANT(TOFU_WARM_MEMBER)
#undef TOFU_WARM_MEMBER
  if (w.solid) {
#define TOFU_WARM_SOLID(member) sum = uint8_t(sum + touch(w.solid->member));
    TOFU_SOLID_DERIVED(TOFU_WARM_SOLID)
    TOFU_SOLID_CONSTANT(TOFU_WARM_SOLID)
#undef TOFU_WARM_SOLID
  }
  const tofu_mesh& m = *w.mesh;
  for (const auto* v : {&m.rest_positions, &m.rest_lengths, &m.mass_fraction}) sum = uint8_t(sum + touch(*v));
  for (const auto* v : {&m.springs, &m.tets, &m.tet_springs, &m.node_spring_offset, &m.node_spring_slot})
    sum = uint8_t(sum + touch(*v));
  sum = uint8_t(sum + touch(m.surface_flags));
  // The sum is used, so the loads above stay (no memory written: any number
  // of threads may warm their worlds at once).
  asm volatile("" : : "r"(sum));
}

}  // namespace tofu
