// The world's working set brought into the caches before a tick
// (tofu_world_prefetch; docs/performance.md, "The servo loop's tail").
#pragma once

#include "sim/world.h"

namespace tofu {

// Reads one word of every cache line of the arrays a tick reads or writes:
// the state and the guard's snapshot of it, what is derived from it, what
// was made at creation, the solid model's, and the mesh's. Changes nothing.
void warm_working_set(const tofu_world& w);

}  // namespace tofu
