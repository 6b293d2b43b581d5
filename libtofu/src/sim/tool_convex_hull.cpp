// A tool that is the convex hull of given points, queried through libccd's
// support-function algorithms (GJK for inside tests, EPA for the way out).
#include "sim/tool_shape.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "core/error.h"

#if defined(TOFU_HAVE_CCD)
#include <ccd/ccd.h>
#include <ccd/vec3.h>
#endif

namespace tofu {

#if defined(TOFU_HAVE_CCD)
namespace {

struct HullObject {
  const std::vector<Eigen::Vector3d>* points;
};

// A query point as a tiny ball: EPA needs an object with volume.
struct BallObject {
  Eigen::Vector3d centre;
  double radius;
};

constexpr double kQueryBallRadius = 1e-10;  // m: far below any mesh spacing

void hull_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto& pts = *static_cast<const HullObject*>(obj)->points;
  const Eigen::Vector3d d(ccdVec3X(dir), ccdVec3Y(dir), ccdVec3Z(dir));
  size_t best = 0;
  double best_dot = pts[0].dot(d);
  for (size_t i = 1; i < pts.size(); ++i) {
    const double v = pts[i].dot(d);
    if (v > best_dot) best_dot = v, best = i;
  }
  ccdVec3Set(out, pts[best].x(), pts[best].y(), pts[best].z());
}

void ball_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* b = static_cast<const BallObject*>(obj);
  Eigen::Vector3d d(ccdVec3X(dir), ccdVec3Y(dir), ccdVec3Z(dir));
  const double len = d.norm();
  const Eigen::Vector3d p = len > 0 ? Eigen::Vector3d(b->centre + b->radius * d / len) : b->centre;
  ccdVec3Set(out, p.x(), p.y(), p.z());
}

class ConvexHull final : public ToolShape {
 public:
  explicit ConvexHull(std::vector<Eigen::Vector3d> points) : points_(std::move(points)) {
    bounds_min = bounds_max = points_[0];
    for (const auto& p : points_) {
      bounds_min = bounds_min.cwiseMin(p);
      bounds_max = bounds_max.cwiseMax(p);
    }
    CCD_INIT(&ccd_);
    ccd_.support1 = hull_support;
    ccd_.support2 = ball_support;
    ccd_.max_iterations = 500;
    ccd_.epa_tolerance = 1e-12;
    ccd_.mpr_tolerance = 1e-12;
    ccd_.dist_tolerance = 1e-14;
  }
  bool contains(const Eigen::Vector3d& q) const override {
    if ((q.array() < bounds_min.array()).any() || (q.array() > bounds_max.array()).any()) return false;
    HullObject hull{&points_};
    BallObject ball{q, kQueryBallRadius};
    return ccdGJKIntersect(&hull, &ball, &ccd_) != 0;
  }
  SurfacePoint nearest_surface(const Eigen::Vector3d& q) const override {
    HullObject hull{&points_};
    BallObject ball{q, kQueryBallRadius};
    ccd_real_t depth = 0;
    ccd_vec3_t dir, pos;
    if (ccdGJKPenetration(&hull, &ball, &ccd_, &depth, &dir, &pos) != 0) {
      // Not inside (on or just off the surface): the point is its own answer,
      // with the normal from the nearest support direction.
      return {q, (q - centre()).normalized()};
    }
    const Eigen::Vector3d n(ccdVec3X(&dir), ccdVec3Y(&dir), ccdVec3Z(&dir));
    return {q + (depth - kQueryBallRadius) * n, n};
  }
  Eigen::Vector3d normal_at(const Eigen::Vector3d& p) const override {
    // Step a hair inside along the direction to the centre and look out.
    const Eigen::Vector3d c = centre();
    const Eigen::Vector3d probe = p + 1e-7 * (c - p).normalized();
    return nearest_surface(probe).normal;
  }

 private:
  Eigen::Vector3d centre() const { return 0.5 * (bounds_min + bounds_max); }
  std::vector<Eigen::Vector3d> points_;
  ccd_t ccd_;
};

}  // namespace

tofu_status make_convex_hull_shape(const double* points, size_t count,
                                   std::unique_ptr<ToolShape>* out) {
  if (!points) return fail(TOFU_E_INVALID_ARGUMENT, "tool.points is NULL for a convex hull tool");
  if (count < 4) return fail(TOFU_E_INVALID_ARGUMENT, "tool.point_count must be >= 4 for a convex hull, got %zu", count);
  std::vector<Eigen::Vector3d> pts(count);
  for (size_t i = 0; i < count; ++i) {
    if (!finite3(points + 3 * i)) return fail(TOFU_E_INVALID_ARGUMENT, "tool.points[%zu] is not finite", i);
    pts[i] = Eigen::Vector3d(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
  }
  // Refuse a flat hull: it has no inside to push nodes out of.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= double(count);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  if (!(ev[0] > 1e-12 * ev[2]) || ev[2] <= 0)
    return fail(TOFU_E_INVALID_ARGUMENT, "tool.points span no volume: the convex hull is flat");
  *out = std::make_unique<ConvexHull>(std::move(pts));
  return TOFU_OK;
}

#else

tofu_status make_convex_hull_shape(const double*, size_t, std::unique_ptr<ToolShape>*) {
  return fail(TOFU_E_UNSUPPORTED, "convex hull tools need libccd: rebuild with TOFU_WITH_CCD=ON and libccd-dev installed");
}

#endif

}  // namespace tofu
