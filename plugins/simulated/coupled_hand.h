// The "coupled" mode: a virtual hand. A handle of mass m is pulled toward
// the hand's target by a spring-damper (k, c) and pushed by a user force
// profile and by the force the host writes (the object's reaction):
//
//   m x'' = k (target(t) - x) - c (x' - target'(t)) + F_user(t) + F_host
//
// so closed-loop haptic stability can be tried without hardware.
#pragma once

#include <vector>

namespace tofu_sim {

struct ForceKey {
  double t = 0;
  double force[3] = {0, 0, 0};
};

struct CoupledParams {
  double mass = 0.1;        // kg
  double stiffness = 100;   // N/m
  double damping = 2;       // N s/m
  double start[3] = {0, 0, 0};
  double target[3] = {0, 0, 0};
  double target_velocity[3] = {0, 0, 0};  // the hand moves at this speed
  std::vector<ForceKey> user_force;       // piecewise linear in t; empty: none
};

class CoupledHand {
 public:
  explicit CoupledHand(const CoupledParams& p);

  // Advances from the current time to t with the host force held constant
  // (RK4 in substeps of at most 0.1 ms: the system is linear and smooth).
  void advance_to(double t, const double host_force[3]);

  const double* position() const { return x_; }
  const double* velocity() const { return v_; }

 private:
  void user_force(double t, double out[3]) const;
  void acceleration(double t, const double* x, const double* v, const double* f_host,
                    double* a) const;

  CoupledParams p_;
  double time_ = 0;
  double x_[3], v_[3];
};

}  // namespace tofu_sim
