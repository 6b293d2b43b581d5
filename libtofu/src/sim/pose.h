// A rigid pose (position + unit quaternion) and the maps between world and
// the body's local frame.
#pragma once

#include <Eigen/Geometry>

namespace tofu {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  Eigen::Vector3d to_world(const Eigen::Vector3d& local) const {
    return position + orientation * local;
  }
  Eigen::Vector3d to_local(const Eigen::Vector3d& world) const {
    return orientation.conjugate() * (world - position);
  }
  Eigen::Vector3d direction_to_world(const Eigen::Vector3d& local) const {
    return orientation * local;
  }
};

}  // namespace tofu
