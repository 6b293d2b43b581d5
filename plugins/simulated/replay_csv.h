// Reading a recorded trajectory for the "replay" mode.
#pragma once

#include <string>
#include <vector>

#include "trajectory.h"

namespace tofu_sim {

// CSV rows t,x,y,z[,qw,qx,qy,qz] (s, m); blank lines, lines starting with
// '#' and a first header line that is not numeric are skipped. Times must
// not decrease. The times are rebased to start at 0 and divided by `speed`
// (2 plays twice as fast). Throws ConfigError: TOFU_E_IO for a missing
// file, TOFU_E_PARSE (with the line number) for a bad row.
std::vector<Waypoint> read_replay_csv(const std::string& path, double speed);

}  // namespace tofu_sim
