// The world's working set brought into the caches before a tick
// (tofu_world_prefetch; docs/performance.md, "The servo loop's tail").
#pragma once

#include <chrono>

#include "sim/world.h"

namespace tofu {

// Reads one word of every cache line of the arrays a tick reads or writes:
// the state and the guard's snapshot of it, what is derived from it, what
// was made at creation, the solid model's, and the mesh's, in that order.
// Changes nothing. Stops once `budget` has passed (a world larger than the
// time to the deadline allows is warmed in part, never at the tick's
// cost); returns true if it read everything.
bool warm_working_set(const tofu_world& w, std::chrono::nanoseconds budget);

}  // namespace tofu
