// A servo loop sleeps between ticks; meanwhile other work on the core
// evicts the world from its caches, and the next tick pays the misses on
// its deadline. Reading the arrays a little before the deadline moves that
// cost off the tick. The arrays are those of the state list
// (sim/world_state.h), so a new entry is warmed as soon as it is listed.
#include "sim/warm_up.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

#include "sim/solid.h"
#include "sim/world_state.h"

namespace tofu {
namespace {

constexpr size_t kLine = 64;
constexpr size_t kStretch = 64 * 1024;  // bytes read between two looks at the clock

class Warmer {
 public:
  explicit Warmer(std::chrono::nanoseconds budget)
      : stop_(budget == std::chrono::nanoseconds::max() ? Clock::time_point::max() : Clock::now() + budget) {}

  // One load per cache line; the sum keeps the loads from being dropped.
  template <class T>
  void touch(const T&) {}  // a scalar member: it lives in the world's struct, warmed with its neighbours
  template <class T, class A>
  void touch(const std::vector<T, A>& v) {
    const auto* p = reinterpret_cast<const uint8_t*>(v.data());
    const size_t bytes = v.size() * sizeof(T);
    for (size_t start = 0; start < bytes && !done_; start += kStretch) {
      const size_t end = std::min(bytes, start + kStretch);
      for (size_t b = start; b < end; b += kLine) sum_ = uint8_t(sum_ + p[b]);
      done_ = Clock::now() >= stop_;
    }
  }
  void touch(const ForceCache&) {}  // a few bytes a node, read by the contacts only

  bool out_of_time() const { return done_; }
  // The sum is used, so the loads stay (no memory written: any number of
  // threads may warm their worlds at once).
  ~Warmer() { asm volatile("" : : "r"(sum_)); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point stop_;
  uint8_t sum_ = 0;
  bool done_ = false;
};

}  // namespace

bool warm_working_set(const tofu_world& w, std::chrono::nanoseconds budget) {
  Warmer warm(budget);
#define TOFU_WARM_STATE(id, path, member, width, since, tick, set) \
  warm.touch(w.member);                                             \
  warm.touch(w.guard.before->id);
  TOFU_WORLD_STATE(TOFU_WARM_STATE)
#undef TOFU_WARM_STATE
#define TOFU_WARM_MEMBER(member) warm.touch(w.member);
  TOFU_WORLD_DERIVED(TOFU_WARM_MEMBER)
  TOFU_WORLD_CONSTANT(TOFU_WARM_MEMBER)
#undef TOFU_WARM_MEMBER
  if (w.solid) {
#define TOFU_WARM_SOLID(member) warm.touch(w.solid->member);
    TOFU_SOLID_DERIVED(TOFU_WARM_SOLID)
    TOFU_SOLID_CONSTANT(TOFU_WARM_SOLID)
#undef TOFU_WARM_SOLID
  }
  const tofu_mesh& m = *w.mesh;
  for (const auto* v : {&m.springs, &m.node_spring_offset, &m.node_spring_slot}) warm.touch(*v);
  for (const auto* v : {&m.rest_lengths, &m.rest_positions, &m.mass_fraction}) warm.touch(*v);
  if (w.solid) {  // the paper model's tick reads no tets
    warm.touch(m.tets);
    warm.touch(m.tet_springs);
  }
  warm.touch(m.surface_flags);
  return !warm.out_of_time();
}

}  // namespace tofu
