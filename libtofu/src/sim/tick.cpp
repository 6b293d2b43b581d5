// One fixed tick of tau (paper section 2.6; docs/architecture.md "One tick, step by step"):
//   1. the tool moves to its target pose            (contact.cpp)
//   2. nodes are held on the tool and the ground    (contact.cpp)
//   3. s substeps of the integrator                 (integrate_substep below: spring_pass.cpp
//                                                    + integrate_exponential.cpp, or _symplectic,
//                                                    _implicit, _xpbd; the solid model:
//                                                    solid.cpp's element pass + symplectic Euler)
//   4. over-stretched springs are cut, eq 8         (spring_pass.cpp, one pass with the
//                                                    elastic energy and the next tick's eq 5;
//                                                    the solid model: cut_solid, then its
//                                                    element pass at the final positions)
//   5. the reaction force on the tool, eqs 6-7      (reaction.cpp)
// A tick that goes non-finite, flies apart (check_flying_off below, every
// integrator), or gains energy nothing put in (check_energy) is rejected and
// rolled back whole: TOFU_E_UNSTABLE.
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "sim/spring_pass.h"

namespace tofu {
namespace {

void save(const tofu_world& w, Snapshot& s) {
  s.positions = w.positions;  // same sizes every tick: no allocation after the first
  s.velocities = w.velocities;
  s.spring_alive = w.spring_alive;
  s.contacts = w.contacts;
  s.hold = w.hold;
}

void restore(tofu_world& w, const Snapshot& s, const Pose& tool_from) {
  w.positions = s.positions;
  w.velocities = s.velocities;
  w.spring_alive = s.spring_alive;
  w.contacts = s.contacts;
  w.hold = s.hold;
  w.tool.pose = tool_from;
  w.spring_forces_ready = false;
}

// Eq 5 for an explicit substep: the first substep of a tick starts from the
// forces the last tick's closing pass left, mended where bodies moved nodes.
void spring_forces_for_substep(tofu_world& w) {
  if (w.spring_forces_ready) {
    patch_spring_forces(w);
    w.spring_forces_ready = false;
  } else {
    compute_spring_forces(w);
  }
}

// Step 3 once, with h = tau / substeps, by the world's integrator.
tofu_status integrate_substep(tofu_world& w) {
  if (w.solid) {  // the solid model: its elements' forces, then symplectic Euler
    compute_solid_substep_forces(w);
    integrate_solid(w);
    return TOFU_OK;
  }
  switch (w.def.integrator) {
    case TOFU_INTEGRATOR_EXPONENTIAL:
      spring_forces_for_substep(w);
      integrate_exponential(w);
      return TOFU_OK;
    case TOFU_INTEGRATOR_SYMPLECTIC_EULER:
      spring_forces_for_substep(w);
      integrate_symplectic_euler(w);
      return TOFU_OK;
    case TOFU_INTEGRATOR_IMPLICIT_EULER:
      return integrate_implicit_euler(w);
    case TOFU_INTEGRATOR_XPBD:
      integrate_xpbd(w);
      return TOFU_OK;
  }
  return TOFU_OK;
}

// Index of the first non-finite state value, or -1.
long first_non_finite(const std::vector<double>& a) {
  double sum = 0;
  for (double v : a) sum += v * 0.0;  // NaN iff some value is NaN or inf
  if (std::isfinite(sum)) return -1;
  for (size_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(a[i])) return long(i);
  return -1;
}

// The guard's kinematic test, for every integrator and with or without
// TOFU_FEATURE_ENERGY: the free nodes' velocities, spread over a box whose
// diagonal times tau exceeds the object's size, would move parts of it apart
// by more than its whole size in one tick. No contact, spring or element of
// the model throws material so fast (the paper's stick at 10 m/s spreads
// them over about 20 m/s; the bound is 52 m/s for the 3 cm cube at 1 ms),
// but an integrator that runs away does while every value is still finite,
// and XPBD's energy may grow with what a contact puts in (check_energy
// cannot hold it to a budget). Held nodes move with their body and do not
// count; the spread, not the speed, so that falling or being carried is
// never refused.
tofu_status check_flying_off(const tofu_world& w, uint64_t tick) {
  const size_t n = w.hold.size();
  const double* v = w.velocities.data();
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  size_t lo_at[3] = {0, 0, 0}, hi_at[3] = {0, 0, 0};
  bool any = false;
  for (size_t i = 0; i < n; ++i) {
    if (w.hold[i] != kFree) continue;
    for (int d = 0; d < 3; ++d) {
      const double c = v[3 * i + d];
      if (!any || c < lo[d]) lo[d] = c, lo_at[d] = i;
      if (!any || c > hi[d]) hi[d] = c, hi_at[d] = i;
    }
    any = true;
  }
  const double spread = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
  if (spread * w.def.time_step <= w.object_size) return TOFU_OK;
  int axis = 0;
  for (int d = 1; d < 3; ++d)
    if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
  return fail(TOFU_E_UNSTABLE, "tick %llu rejected and rolled back: the state flies apart: the free nodes' velocities "
              "spread over %g m/s (node %zu at %g m/s and node %zu at %g m/s along %c), which would move parts of "
              "the object apart by %g m in one tick of %g s, more than its size %g m: the integration ran away "
              "(shorten time_step, soften the material or add damping)",
              (unsigned long long)tick, spread, hi_at[axis], hi[axis], lo_at[axis], lo[axis], "XYZ"[axis],
              spread * w.def.time_step, w.def.time_step, w.object_size);
}

// The guard's energy test. A stable tick loses energy to damping, friction
// and cuts, and gains only what the tool and the ground put in and what
// gravity releases; an unstable one multiplies it. Two limits:
//  - in one tick, no gain above twice the energy in play (XPBD's single
//    sweep on stiff springs may add some; a fast blow-up passes any factor);
//  - kinetic + elastic energy never above four times the budget: the
//    energy at creation (or set_state) plus everything put in since, which
//    catches a slow blow-up that grows a few percent a tick. Not for XPBD,
//    whose projections turn a contact's push into motion without regard
//    for energy (it is unconditionally stable: the other tests hold).
// Gains below energy_floor (a millionth of the object's energy scale) never
// count, so a network at rest is not refused for its round-off. Symplectic
// Euler is exempt (its true energy swings by a factor (1 + w h/2)/(1 - w h/2)
// in a stable run); instead tofu_world_create refuses it past its stable
// step. The non-finite test holds for all.
tofu_status check_energy(tofu_world& w, const tofu_step_report& before, double elastic_before) {
  if (w.def.integrator == TOFU_INTEGRATOR_SYMPLECTIC_EULER) return TOFU_OK;
  const double start = before.kinetic_energy + before.potential_energy;
  const double end = w.report.kinetic_energy + w.report.potential_energy;
  const double gravity_release = (before.potential_energy - elastic_before) - (w.report.potential_energy - w.elastic_energy);
  const double in_play = before.kinetic_energy + elastic_before + std::abs(w.energy_from_bodies) + std::abs(gravity_release);
  const double gained = end - start - w.energy_from_bodies;
  const double budget = w.energy_budget + std::max(0.0, w.energy_from_bodies + gravity_release);
  const double moving = w.report.kinetic_energy + w.elastic_energy;
  const bool within_budget = w.def.integrator == TOFU_INTEGRATOR_XPBD || moving <= 4.0 * budget + w.energy_floor;
  if (gained <= 2.0 * in_play + w.energy_floor && within_budget) {
    w.energy_budget = budget;
    return TOFU_OK;
  }
  return fail(TOFU_E_UNSTABLE, "tick %llu rejected and rolled back: the energy grew by %g J to %g J of motion and "
              "stretch, beyond the %g J the tool, the ground and gravity put in: the integration is unstable at "
              "time step %g s (see tofu_world_stable_time_step)",
              (unsigned long long)(before.tick + 1), gained, moving, budget, w.def.time_step);
}

}  // namespace

namespace {

// Seconds since the last lap, for the report's stage times.
class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

tofu_status tick(tofu_world& w) {
  Stopwatch clock;
  save(w, w.before_tick);
  const tofu_step_report report_before = w.report;
  double guard_time = clock.lap();

  w.energy_from_bodies = 0;
  const double elastic_before = w.elastic_energy;
  Pose tool_from;
  move_tool(w, &tool_from);
  w.moved_nodes.clear();
  // The solid's contacts decide on the forces of the state the tick starts
  // from (the last closing pass made them, unless set_state or a load since).
  if (w.solid && !w.spring_forces_ready) {
    refresh_residual_springs(w);
    compute_solid_forces(w, false);
  }
  update_contacts(w, tool_from);  // lists the nodes it moves in w.moved_nodes
  const double contacts_time = clock.lap();

  bool any_sliding = false;
  for (const Contact& c : w.contacts) any_sliding |= c.hold == kSliding;
  for (uint32_t k = 0; k < w.def.substeps; ++k) {
    if (tofu_status s = integrate_substep(w); s != TOFU_OK) {
      restore(w, w.before_tick, tool_from);
      w.report = report_before;
      return s;
    }
    if (any_sliding) project_sliding_contacts(w);
  }

  const double substeps_time = clock.lap();

  // Step 4 and the energy in one pass over the springs, which for the
  // explicit integrators also leaves the next tick's eq 5.
  const bool energy = w.def.features & TOFU_FEATURE_ENERGY;
  const bool cutting = w.def.features & TOFU_FEATURE_CUTTING;
  const bool explicit_forces = w.def.integrator == TOFU_INTEGRATOR_EXPONENTIAL ||
                               w.def.integrator == TOFU_INTEGRATOR_SYMPLECTIC_EULER;
  double elastic = -1.0;
  size_t cut = 0;
  if (w.solid) {  // the breaks, then the forces and energy of the final state
    if (cutting) cut = cut_solid(w);
    compute_solid_forces(w, energy);
    w.spring_forces_ready = true;
    if (energy) elastic = w.solid->elastic_energy;
  } else if (cutting || energy) {
    SpringPassOptions closing;
    closing.cut = cutting, closing.energy = energy, closing.forces = explicit_forces;
    const SpringPassResult r = spring_pass(w, closing);
    cut = r.cut;
    if (energy) elastic = r.elastic;
    w.spring_forces_ready = explicit_forces && carry_spring_forces();
  }

  // With the energy on, its sums touch every position and velocity, and a
  // non-finite one makes them non-finite: the arrays are scanned only then.
  if (energy) update_energy(w, elastic);
  const double closing_time = clock.lap();
  if (!energy || !std::isfinite(w.report.kinetic_energy + w.report.potential_energy)) {
    const long bad_x = first_non_finite(w.positions), bad_v = first_non_finite(w.velocities);
    if (bad_x >= 0 || bad_v >= 0) {
      const long at = bad_x >= 0 ? bad_x : bad_v;
      restore(w, w.before_tick, tool_from);
      w.report = report_before;
      w.elastic_energy = elastic_before;
      return fail(TOFU_E_UNSTABLE, "tick %llu rejected and rolled back: node %ld's %s became non-finite "
                  "(time step %g s too large for this stiffness and mass?)",
                  (unsigned long long)(report_before.tick + 1), at / 3, bad_x >= 0 ? "position" : "velocity",
                  w.def.time_step);
    }
  }
  tofu_status guard = check_flying_off(w, report_before.tick + 1);
  if (guard == TOFU_OK && energy) guard = check_energy(w, report_before, elastic_before);
  if (guard != TOFU_OK) {
    restore(w, w.before_tick, tool_from);
    w.report = report_before;
    w.elastic_energy = elastic_before;
    return guard;
  }

  guard_time += clock.lap();
  tofu_step_report& r = w.report;
  update_reaction_force(w, w.solid || ((cutting || energy) && explicit_forces));
  r.ground_contact_count = 0;
  for (const Contact& c : w.contacts) r.ground_contact_count += c.body == kGround && c.hold != kFree;
  r.springs_cut_last_tick = cut;
  r.springs_alive -= cut;
  r.tick += 1;
  r.time = double(r.tick) * w.def.time_step;
  r.time_contacts = contacts_time + clock.lap();  // the reaction force is the contacts' too
  r.time_substeps = substeps_time;
  r.time_closing_pass = closing_time;
  r.time_guard = guard_time;
  return TOFU_OK;
}

}  // namespace tofu
