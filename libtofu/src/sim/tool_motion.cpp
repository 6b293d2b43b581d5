// Step 1 of a tick: the tool moves from its last pose to its target.
#include "sim/world.h"

namespace tofu {

void move_tool(tofu_world& w, Pose* from) {
  *from = w.tool.pose;
  if (w.tool.placed) w.tool.pose = w.tool.target;
}

}  // namespace tofu
