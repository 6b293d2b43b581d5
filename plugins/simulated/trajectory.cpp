#include "trajectory.h"

#include <algorithm>
#include <cmath>

namespace tofu_sim {

namespace {

// Shortest-arc spherical interpolation of unit quaternions.
void slerp(const double* a, const double* b, double s, double* out) {
  double bb[4] = {b[0], b[1], b[2], b[3]};
  double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (dot < 0) {
    dot = -dot;
    for (double& c : bb) c = -c;
  }
  double wa = 1 - s, wb = s;
  if (dot < 0.9995) {  // else nearly equal: linear is exact enough
    double theta = std::acos(dot);
    wa = std::sin((1 - s) * theta) / std::sin(theta);
    wb = std::sin(s * theta) / std::sin(theta);
  }
  double n = 0;
  for (int i = 0; i < 4; ++i) {
    out[i] = wa * a[i] + wb * bb[i];
    n += out[i] * out[i];
  }
  n = std::sqrt(n);
  for (int i = 0; i < 4; ++i) out[i] /= n;
}

void normalise(double* q) {
  double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) q[i] /= n;
}

}  // namespace

Trajectory::Trajectory(std::vector<Waypoint> points, Interpolation interpolation)
    : points_(std::move(points)), interpolation_(interpolation) {
  for (Waypoint& w : points_) normalise(w.orientation);
}

void Trajectory::sample(double t, double position[3], double orientation[4],
                        double velocity[3]) const {
  for (int i = 0; i < 3; ++i) velocity[i] = 0;
  const Waypoint* hold = nullptr;
  if (t <= points_.front().t) hold = &points_.front();
  if (t >= points_.back().t) hold = &points_.back();
  if (hold != nullptr) {
    std::copy(hold->position, hold->position + 3, position);
    std::copy(hold->orientation, hold->orientation + 4, orientation);
    return;
  }
  // The segment [a, b] holding t.
  auto it = std::upper_bound(points_.begin(), points_.end(), t,
                             [](double v, const Waypoint& w) { return v < w.t; });
  const Waypoint& b = *it;
  const Waypoint& a = *(it - 1);
  const double span = b.t - a.t;
  const double u = (t - a.t) / span;
  double s = u, ds = 1;
  if (interpolation_ == Interpolation::kSmooth) {
    s = u * u * u * (10 - 15 * u + 6 * u * u);
    ds = 30 * u * u * (1 - 2 * u + u * u);
  }
  for (int i = 0; i < 3; ++i) {
    position[i] = a.position[i] + s * (b.position[i] - a.position[i]);
    velocity[i] = ds * (b.position[i] - a.position[i]) / span;
  }
  slerp(a.orientation, b.orientation, s, orientation);
}

}  // namespace tofu_sim
