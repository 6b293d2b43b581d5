#include "sim/tool_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/abi.h"
#include "core/error.h"

namespace tofu {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Time t >= 0 at which a + t d leaves the slab lo < s < hi (a inside it).
double slab_exit(double a, double d, double lo, double hi) {
  if (d > 0) return (hi - a) / d;
  if (d < 0) return (lo - a) / d;
  return kInf;
}

// Time t >= 0 at which |a + t d| (2D) reaches r, a inside the disc.
double disc_exit(double ax, double az, double dx, double dz, double r) {
  const double qa = dx * dx + dz * dz;
  if (qa == 0) return kInf;
  const double qb = 2 * (ax * dx + az * dz);
  const double qc = ax * ax + az * az - r * r;  // < 0 inside
  const double disc = std::max(0.0, qb * qb - 4 * qa * qc);
  return (-qb + std::sqrt(disc)) / (2 * qa);
}

Eigen::Vector3d along(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t) {
  return a + std::clamp(t, 0.0, 1.0) * (b - a);
}

class Cylinder final : public ToolShape {
 public:
  Cylinder(double radius, double length) : r_(radius), l_(length) {
    bounds_min = {-r_, 0, -r_};
    bounds_max = {r_, l_, r_};
  }
  bool contains(const Eigen::Vector3d& q) const override {
    return q.y() > 0 && q.y() < l_ && q.x() * q.x() + q.z() * q.z() < r_ * r_;
  }
  SurfacePoint nearest_surface(const Eigen::Vector3d& q) const override {
    const double rho = std::hypot(q.x(), q.z());
    const double to_side = r_ - rho, to_bottom = q.y(), to_top = l_ - q.y();
    if (to_side <= to_bottom && to_side <= to_top) {
      const Eigen::Vector3d radial =
          rho > 0 ? Eigen::Vector3d(q.x() / rho, 0, q.z() / rho) : Eigen::Vector3d(1, 0, 0);
      return {Eigen::Vector3d(radial.x() * r_, q.y(), radial.z() * r_), radial};
    }
    if (to_bottom <= to_top) return {Eigen::Vector3d(q.x(), 0, q.z()), Eigen::Vector3d(0, -1, 0)};
    return {Eigen::Vector3d(q.x(), l_, q.z()), Eigen::Vector3d(0, 1, 0)};
  }
  Eigen::Vector3d exit_point(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    const Eigen::Vector3d d = b - a;
    const double t = std::min(disc_exit(a.x(), a.z(), d.x(), d.z(), r_), slab_exit(a.y(), d.y(), 0, l_));
    return along(a, b, t);
  }

 private:
  double r_, l_;
};

class Box final : public ToolShape {
 public:
  Box(double width, double depth, double length) : hx_(width / 2), hz_(depth / 2), l_(length) {
    bounds_min = {-hx_, 0, -hz_};
    bounds_max = {hx_, l_, hz_};
  }
  bool contains(const Eigen::Vector3d& q) const override {
    return std::abs(q.x()) < hx_ && std::abs(q.z()) < hz_ && q.y() > 0 && q.y() < l_;
  }
  SurfacePoint nearest_surface(const Eigen::Vector3d& q) const override {
    // Distances to the six faces: -x, +x, bottom, top, -z, +z.
    const double dist[6] = {q.x() + hx_, hx_ - q.x(), q.y(), l_ - q.y(), q.z() + hz_, hz_ - q.z()};
    const int face = int(std::min_element(dist, dist + 6) - dist);
    Eigen::Vector3d p = q, n = Eigen::Vector3d::Zero();
    switch (face) {
      case 0: p.x() = -hx_; n.x() = -1; break;
      case 1: p.x() = hx_; n.x() = 1; break;
      case 2: p.y() = 0; n.y() = -1; break;
      case 3: p.y() = l_; n.y() = 1; break;
      case 4: p.z() = -hz_; n.z() = -1; break;
      default: p.z() = hz_; n.z() = 1; break;
    }
    return {p, n};
  }
  Eigen::Vector3d exit_point(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    const Eigen::Vector3d d = b - a;
    const double t = std::min({slab_exit(a.x(), d.x(), -hx_, hx_), slab_exit(a.y(), d.y(), 0, l_),
                               slab_exit(a.z(), d.z(), -hz_, hz_)});
    return along(a, b, t);
  }

 private:
  double hx_, hz_, l_;
};

class Sphere final : public ToolShape {
 public:
  explicit Sphere(double radius) : r_(radius), c_(0, radius, 0) {
    bounds_min = {-r_, 0, -r_};
    bounds_max = {r_, 2 * r_, r_};
  }
  bool contains(const Eigen::Vector3d& q) const override { return (q - c_).squaredNorm() < r_ * r_; }
  SurfacePoint nearest_surface(const Eigen::Vector3d& q) const override {
    const Eigen::Vector3d off = q - c_;
    const double len = off.norm();
    const Eigen::Vector3d n = len > 0 ? Eigen::Vector3d(off / len) : Eigen::Vector3d(0, 1, 0);
    return {c_ + r_ * n, n};
  }
  Eigen::Vector3d exit_point(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    const Eigen::Vector3d d = b - a, o = a - c_;
    const double qa = d.squaredNorm();
    if (qa == 0) return a;
    const double qb = 2 * o.dot(d), qc = o.squaredNorm() - r_ * r_;
    const double t = (-qb + std::sqrt(std::max(0.0, qb * qb - 4 * qa * qc))) / (2 * qa);
    return along(a, b, t);
  }

 private:
  double r_;
  Eigen::Vector3d c_;
};

bool positive_finite(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

Eigen::Vector3d ToolShape::exit_point(const Eigen::Vector3d& inside,
                                      const Eigen::Vector3d& outside) const {
  Eigen::Vector3d in = inside, out = outside;
  for (int i = 0; i < 60; ++i) {  // 2^-60 of the path: far below a nanometre
    const Eigen::Vector3d mid = 0.5 * (in + out);
    (contains(mid) ? in : out) = mid;
  }
  return out;
}

tofu_status make_tool_shape(const tofu_tool_def* caller_def, std::unique_ptr<ToolShape>* out) {
  if (!caller_def) return fail(TOFU_E_INVALID_ARGUMENT, "tool def is NULL");
  tofu_tool_def used{};  // an older caller's smaller def: the round stick's fields past its struct_size
  if (tofu_status s = read_def(caller_def, tofu_tool_round_stick(), "tofu_tool_def", &used); s != TOFU_OK) return s;
  const tofu_tool_def* def = &used;
  switch (def->shape) {
    case TOFU_TOOL_CYLINDER:
      if (!positive_finite(def->radius)) return fail(TOFU_E_INVALID_ARGUMENT, "tool.radius must be > 0, got %g", def->radius);
      if (!positive_finite(def->length)) return fail(TOFU_E_INVALID_ARGUMENT, "tool.length must be > 0, got %g", def->length);
      *out = std::make_unique<Cylinder>(def->radius, def->length);
      return TOFU_OK;
    case TOFU_TOOL_BOX:
      if (!positive_finite(def->width)) return fail(TOFU_E_INVALID_ARGUMENT, "tool.width must be > 0, got %g", def->width);
      if (!positive_finite(def->depth)) return fail(TOFU_E_INVALID_ARGUMENT, "tool.depth must be > 0, got %g", def->depth);
      if (!positive_finite(def->length)) return fail(TOFU_E_INVALID_ARGUMENT, "tool.length must be > 0, got %g", def->length);
      *out = std::make_unique<Box>(def->width, def->depth, def->length);
      return TOFU_OK;
    case TOFU_TOOL_SPHERE:
      if (!positive_finite(def->radius)) return fail(TOFU_E_INVALID_ARGUMENT, "tool.radius must be > 0, got %g", def->radius);
      *out = std::make_unique<Sphere>(def->radius);
      return TOFU_OK;
    case TOFU_TOOL_CONVEX_HULL:
      return make_convex_hull_shape(def->points, def->point_count, out);
  }
  return fail(TOFU_E_INVALID_ARGUMENT, "tool.shape %d is not a tofu_tool_shape", def->shape);
}

}  // namespace tofu

namespace {
tofu_tool_def blank_tool(tofu_tool_shape shape) {
  tofu_tool_def d{};
  d.struct_size = sizeof d;
  d.shape = shape;
  d.length = 0.05;  // every stick of the paper is 5 cm long
  return d;
}
}  // namespace

extern "C" tofu_tool_def tofu_tool_round_stick(void) {
  tofu_tool_def d = blank_tool(TOFU_TOOL_CYLINDER);
  d.radius = 0.004;
  return d;
}

extern "C" tofu_tool_def tofu_tool_square_stick(void) {
  tofu_tool_def d = blank_tool(TOFU_TOOL_BOX);
  d.width = d.depth = 0.006;
  return d;
}

extern "C" tofu_tool_def tofu_tool_diagonal_stick(void) {
  tofu_tool_def d = blank_tool(TOFU_TOOL_BOX);
  d.width = 0.003;
  d.depth = 0.010;
  return d;
}
