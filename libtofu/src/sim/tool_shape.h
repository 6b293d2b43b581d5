// The geometry of a convex rigid tool in its local frame (axis +Y, tip at
// the origin): inside test, nearest surface point, and where a straight
// path from inside to outside crosses the surface.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "tofu/tofu.h"

namespace tofu {

struct SurfacePoint {
  Eigen::Vector3d point;   // on the surface, local frame
  Eigen::Vector3d normal;  // unit outward normal there
};

class ToolShape {
 public:
  virtual ~ToolShape() = default;
  // Strictly inside the solid.
  virtual bool contains(const Eigen::Vector3d& q) const = 0;
  // Nearest surface point of a point inside (the shortest way out).
  virtual SurfacePoint nearest_surface(const Eigen::Vector3d& q) const = 0;
  // Outward normal at a surface point.
  virtual Eigen::Vector3d normal_at(const Eigen::Vector3d& surface_point) const {
    return nearest_surface(surface_point).normal;
  }
  // First surface crossing on the segment from `inside` (in the solid) to
  // `outside` (not in it). Default: bisection on contains().
  virtual Eigen::Vector3d exit_point(const Eigen::Vector3d& inside,
                                     const Eigen::Vector3d& outside) const;
  // Axis-aligned bounds in the local frame, for the broad phase.
  Eigen::Vector3d bounds_min, bounds_max;
};

// Checks the def and builds its shape; on failure sets the last error.
tofu_status make_tool_shape(const tofu_tool_def* def, std::unique_ptr<ToolShape>* out);

// Convex hull through libccd (tool_convex_hull.cpp); TOFU_E_UNSUPPORTED when
// the library was built without it.
tofu_status make_convex_hull_shape(const double* points, size_t count,
                                   std::unique_ptr<ToolShape>* out);

}  // namespace tofu
