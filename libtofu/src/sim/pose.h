// A rigid pose (position + unit quaternion) and the maps between world and
// the body's local frame.
#pragma once

#include <Eigen/Geometry>

namespace tofu {

// Every unit must see tofu_world (which holds a Pose) with one layout, the
// vector units built with -mavx2 or -mavx512f too: the library's
// EIGEN_MAX_STATIC_ALIGN_BYTES=16 keeps Eigen from aligning to 32 B there.
static_assert(alignof(Eigen::Quaterniond) <= 16, "build libtofu with EIGEN_MAX_STATIC_ALIGN_BYTES=16 (libtofu/CMakeLists.txt)");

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
