// One fixed tick of tau (paper section 2.6; docs/architecture.md "One tick, step by step"):
//   1. the tool moves to its target pose            (contact.cpp)
//   2. nodes are held on the tool and the ground    (contact.cpp)
//   3. s substeps of the integrator                 (integrate_substep below: the world's row of
//                                                    integrators.cpp, after the spring pass when
//                                                    the row says so; the solid model: solid.cpp's
//                                                    element pass + symplectic Euler)
//   4. over-stretched springs are cut, eq 8         (spring_pass.cpp, one pass with the
//                                                    elastic energy and the next tick's eq 5;
//                                                    the solid model: cut_solid, then its
//                                                    element pass at the final positions)
//   5. the reaction force on the tool, eqs 6-7      (reaction.cpp)
// The guard (guard.cpp) keeps the state the tick starts from and tests the
// tick after step 4: a tick that goes non-finite, flies apart, or gains
// energy nothing put in is rolled back whole, TOFU_E_UNSTABLE, at the one
// failure exit of tick() below.
#include <chrono>

#include "sim/guard.h"
#include "sim/integrators.h"
#include "sim/solid.h"
#include "sim/spring_pass.h"
#include "sim/wavefront_pass.h"

namespace tofu {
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

struct StageTimes {
  double contacts = 0, substeps = 0, closing = 0, guard = 0;
};

// Eq 5 for a substep: the first substep of a tick starts from the forces
// the last tick's closing pass left, mended where bodies moved nodes; a
// full pass is left to the exponential node pass when it sweeps the springs
// itself (sim/wavefront_pass.h).
void spring_forces_for_substep(tofu_world& w) {
  if (w.force_cache.current() && carry_spring_forces())
    patch_spring_forces(w);
  else if (!wavefront_makes_spring_forces(w))
    compute_spring_forces(w);
}

// The solid's element forces for a substep: the first of a tick mends the
// closing pass's where bodies moved nodes; the later ones take their
// viscosity from the tets' change of shape since the last substep.
void solid_forces_for_substep(tofu_world& w, bool first) {
  if (first && w.force_cache.current() && carry_solid_forces())
    patch_solid_forces(w);
  else
    compute_solid_substep_forces(w, first);
}

// Step 3 once, with h = tau / substeps, by the world's integrator.
tofu_status integrate_substep(tofu_world& w, const Integrator& integrator, bool first) {
  tofu_status s = TOFU_OK;
  if (w.solid) {  // the solid model: its elements' forces, then symplectic Euler
    solid_forces_for_substep(w, first);
    integrate_solid(w);
  } else {
    if (integrator.spring_pass) spring_forces_for_substep(w);
    s = integrator.substep(w);
  }
  w.force_cache.invalidate();  // every node moved
  return s;
}

// Step 4 and the energy in one pass over the springs, which for the
// integrators of the spring pass also leaves the next tick's eq 5; returns
// how many springs were cut.
size_t closing_pass(tofu_world& w, const Integrator& integrator) {
  const bool energy = energy_wanted(w);
  const bool cutting = w.def.features & TOFU_FEATURE_CUTTING;
  double elastic = -1.0;
  size_t cut = 0;
  if (w.solid) {  // the breaks, then the forces and energy of the final state
    if (cutting) cut = cut_solid(w);
    compute_solid_forces(w, energy, cut == 0);  // the substeps' intact flags hold while nothing broke
    w.force_cache.mark_current();
    if (energy) elastic = w.solid->elastic_energy;
  } else if (cutting || energy) {
    SpringPassOptions closing;
    closing.cut = cutting, closing.energy = energy, closing.forces = integrator.spring_pass;
    const SpringPassResult r = spring_pass(w, closing);
    cut = r.cut;
    if (energy) elastic = r.elastic;
  }
  if (energy) update_energy(w, elastic);
  return cut;
}

// Steps 1-4; a failed substep ends the tick there.
tofu_status advance(tofu_world& w, Stopwatch& clock, StageTimes& times, size_t& cut) {
  Pose tool_from;
  move_tool(w, &tool_from);
  // The solid's contacts decide on the forces of the state the tick starts
  // from (the last closing pass made them, unless set_state, a rollback or
  // a load since).
  if (w.solid && !w.force_cache.current()) {
    refresh_residual_springs(w);
    compute_solid_forces(w, false);
    w.force_cache.mark_current();
  }
  update_contacts(w, tool_from);  // marks the nodes it moves in w.force_cache
  times.contacts = clock.lap();

  const Integrator& integrator = integrator_of(w);
  bool any_sliding = false;
  for (const Contact& c : w.contacts) any_sliding |= c.hold == kSliding;
  for (uint32_t k = 0; k < w.def.substeps; ++k) {
    if (tofu_status s = integrate_substep(w, integrator, k == 0); s != TOFU_OK) return s;
    if (any_sliding) project_sliding_contacts(w);
  }
  times.substeps = clock.lap();

  cut = closing_pass(w, integrator);
  times.closing = clock.lap();
  return TOFU_OK;
}

}  // namespace

tofu_status tick(tofu_world& w) {
  Stopwatch clock;
  StageTimes times;
  guard_begin(w);
  times.guard = clock.lap();
  size_t cut = 0;
  tofu_status s = advance(w, clock, times, cut);
  if (s == TOFU_OK) {
    s = guard_accept(w);
    times.guard += clock.lap();
  }
  if (s != TOFU_OK) {  // the one failure exit: the tick changes nothing
    guard_rollback(w);
    return s;
  }

  tofu_step_report& r = w.report;
  update_reaction_force(w);
  r.ground_contact_count = 0;
  for (const Contact& c : w.contacts) r.ground_contact_count += c.body == kGround && c.hold != kFree;
  r.springs_cut_last_tick = cut;
  r.springs_alive -= cut;
  r.tick += 1;
  r.time = double(r.tick) * w.def.time_step;
  r.time_contacts = times.contacts + clock.lap();  // the reaction force is the contacts' too
  r.time_substeps = times.substeps;
  r.time_closing_pass = times.closing;
  r.time_guard = times.guard;
  return TOFU_OK;
}

}  // namespace tofu
