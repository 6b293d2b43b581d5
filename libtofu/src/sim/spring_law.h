// The paper model's spring, written once: eq 5's force, the elastic
// energy, the length that eq 8 judges, and the stiffness that the implicit
// integrator and the stable step use. The force and the energy are
// templates over the number type of sim/wide.h (double, or four springs in
// a Wide4), so the scalar and the AVX2 spring pass run the same source.
// Every user comes here: the spring pass (sim/spring_kernel.h), the force
// at one node (spring_force_at), the contacts' local energy, the energy,
// the implicit integrator's matrix, XPBD's constraint and
// tofu_world_stable_time_step.
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "sim/wide.h"

namespace tofu {

// A spring shorter than this has no direction: the floor keeps the scale
// finite, and d = 0 then makes it push nowhere. Branch-free.
constexpr double kMinLength = 1e-200;

namespace {

// One spring (or a pack) at d = x_b - x_a: |d| and |d| - l0.
template <class T>
struct Spring {
  T length, stretch;
};

// From |d|^2, summed in Pack<T>::squared_norms's order.
template <class T>
inline Spring<T> spring_at(T length2, T rest) {
  const T length = sqrt_of(length2);
  return {length, length - rest};
}

// Eq 5: F_e = scale d on the first end, -F_e on the second. alive is 0 or
// 1: a cut spring pulls with 0.
template <class T>
inline T spring_scale(const Spring<T>& s, T k, T alive) {
  return k * alive * s.stretch / max_of(s.length, T(kMinLength));
}

// k (|d| - l0)^2 / 2, with half_k = k / 2.
template <class T>
inline T spring_energy(const Spring<T>& s, T half_k) {
  return half_k * s.stretch * s.stretch;
}

// One spring from d (either sign: only |d| counts), outside the pass.
inline Spring<double> spring_of(double dx, double dy, double dz, double rest) {
  const Triple d{dx, dy, dz};
  return spring_at(Pack<double>::squared_norms(&d), rest);
}

// The stiffness -dF/dx of a live spring with its geometric term clamped at
// zero, so that it stays positive semi-definite (Choi and Ko 2002):
//   K = k (u u^T + g (I - u u^T)),  u = d/|d|,  g = max(0, 1 - l0/|d|),
// at rest the plain k u u^T. The implicit integrator assembles it
// (stiffness_block); the stable step's power iteration applies it
// (stiffness_times) to find the fastest mode, which bounds the explicit
// integrators' step.
struct SpringStiffness {
  Eigen::Vector3d u;
  double geometric;
};

// False for d = 0: no direction, the spring adds nothing.
inline bool spring_stiffness(const Eigen::Vector3d& d, double rest, SpringStiffness& out) {
  const double length = spring_of(d[0], d[1], d[2], rest).length;
  if (length == 0) return false;
  out.u = d / length;
  out.geometric = std::max(0.0, 1.0 - rest / length);
  return true;
}

inline Eigen::Matrix3d stiffness_block(double k, const SpringStiffness& s) {
  const Eigen::Matrix3d uu = s.u * s.u.transpose();
  return k * (uu + s.geometric * (Eigen::Matrix3d::Identity() - uu));
}

inline Eigen::Vector3d stiffness_times(double k, const SpringStiffness& s, const Eigen::Vector3d& r) {
  const double along = s.u.dot(r);
  return k * (s.u * along + s.geometric * (r - s.u * along));
}

}  // namespace
}  // namespace tofu
