#include "coupled_hand.h"

#include <algorithm>
#include <cmath>

namespace tofu_sim {

CoupledHand::CoupledHand(const CoupledParams& p) : p_(p) {
  for (int i = 0; i < 3; ++i) {
    x_[i] = p.start[i];
    v_[i] = p.target_velocity[i];
  }
}

void CoupledHand::user_force(double t, double out[3]) const {
  for (int i = 0; i < 3; ++i) out[i] = 0;
  const std::vector<ForceKey>& k = p_.user_force;
  if (k.empty()) return;
  const ForceKey* hold = nullptr;
  if (t <= k.front().t) hold = &k.front();
  if (t >= k.back().t) hold = &k.back();
  if (hold != nullptr) {
    for (int i = 0; i < 3; ++i) out[i] = hold->force[i];
    return;
  }
  auto it = std::upper_bound(k.begin(), k.end(), t, [](double v, const ForceKey& f) { return v < f.t; });
  const ForceKey &b = *it, &a = *(it - 1);
  const double u = (t - a.t) / (b.t - a.t);
  for (int i = 0; i < 3; ++i) out[i] = a.force[i] + u * (b.force[i] - a.force[i]);
}

void CoupledHand::acceleration(double t, const double* x, const double* v, const double* f_host,
                               double* a) const {
  double fu[3];
  user_force(t, fu);
  for (int i = 0; i < 3; ++i) {
    const double target = p_.target[i] + p_.target_velocity[i] * t;
    const double f = p_.stiffness * (target - x[i]) - p_.damping * (v[i] - p_.target_velocity[i]) +
                     fu[i] + f_host[i];
    a[i] = f / p_.mass;
  }
}

void CoupledHand::advance_to(double t, const double host_force[3]) {
  const double span = t - time_;
  if (!(span > 0)) return;
  const int steps = std::max(1, static_cast<int>(std::ceil(span / 1e-4)));
  const double h = span / steps;
  for (int s = 0; s < steps; ++s) {
    const double t0 = time_ + s * h;
    double k1x[3], k1v[3], k2x[3], k2v[3], k3x[3], k3v[3], k4x[3], k4v[3], x[3], v[3];
    for (int i = 0; i < 3; ++i) k1x[i] = v_[i];
    acceleration(t0, x_, v_, host_force, k1v);
    for (int i = 0; i < 3; ++i) {
      x[i] = x_[i] + 0.5 * h * k1x[i];
      v[i] = v_[i] + 0.5 * h * k1v[i];
      k2x[i] = v[i];
    }
    acceleration(t0 + 0.5 * h, x, v, host_force, k2v);
    for (int i = 0; i < 3; ++i) {
      x[i] = x_[i] + 0.5 * h * k2x[i];
      v[i] = v_[i] + 0.5 * h * k2v[i];
      k3x[i] = v[i];
    }
    acceleration(t0 + 0.5 * h, x, v, host_force, k3v);
    for (int i = 0; i < 3; ++i) {
      x[i] = x_[i] + h * k3x[i];
      v[i] = v_[i] + h * k3v[i];
      k4x[i] = v[i];
    }
    acceleration(t0 + h, x, v, host_force, k4v);
    for (int i = 0; i < 3; ++i) {
      x_[i] += h / 6 * (k1x[i] + 2 * k2x[i] + 2 * k3x[i] + k4x[i]);
      v_[i] += h / 6 * (k1v[i] + 2 * k2v[i] + 2 * k3v[i] + k4v[i]);
    }
  }
  time_ = t;
}

}  // namespace tofu_sim
