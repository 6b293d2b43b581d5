// A tool path through timed waypoints: the "script" and "replay" modes.
#pragma once

#include <vector>

namespace tofu_sim {

struct Waypoint {
  double t = 0;                          // s, device clock
  double position[3] = {0, 0, 0};        // m
  double orientation[4] = {1, 0, 0, 0};  // w, x, y, z
};

enum class Interpolation {
  kLinear,  // constant velocity on each segment
  kSmooth,  // minimum-jerk on each segment: starts and stops at rest at every waypoint
};

class Trajectory {
 public:
  // Waypoints in increasing time (checked by the caller); at least one.
  Trajectory(std::vector<Waypoint> points, Interpolation interpolation);

  // Pose and linear velocity at time t; before the first waypoint the tool
  // waits there, after the last it stays there.
  void sample(double t, double position[3], double orientation[4], double velocity[3]) const;

  double duration() const { return points_.back().t - points_.front().t; }

 private:
  std::vector<Waypoint> points_;
  Interpolation interpolation_;
};

}  // namespace tofu_sim
