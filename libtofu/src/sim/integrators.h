// The integrators of step 3, one row each (integrators.cpp). Creation, the
// tick, its guard, tofu_world_stable_time_step, the scene files and the
// HDF5 attributes read what an integrator needs from its row only: adding
// an integrator means writing its integrate_*.cpp and adding its row
// (docs/architecture.md, "The integrator table").
#pragma once

#include <cstdint>

#include "tofu/tofu.h"

struct tofu_world;

namespace tofu {

// What the tick guard's energy test holds an integrator to (sim/guard.cpp).
enum class EnergyPolicy {
  kBudget,   // no gain above twice the energy in play in one tick, and never
             // more than four times all that was put in since creation
  kPerTick,  // the first limit only
  kExempt,   // none: the non-finite and the flying-off tests alone
};

// One substep h of x'' + a x' + omega^2 x = 0 (a mode of the network, its
// damping rate a) as the linear map (x, v) -> A (x, v), A row by row.
using StabilityMap = void (*)(double omega2, double rate, double h, double a[4]);

struct Integrator {
  int32_t id;        // tofu_integrator
  const char* name;  // in scene files, recordings and checkpoints
  // Makes the integrator's own state (w.substep is set); a status and a
  // sentence when it cannot.
  tofu_status (*create)(tofu_world& w);
  // Step 3 once; TOFU_E_UNSTABLE with a sentence when its solver fails.
  tofu_status (*substep)(tofu_world& w);
  // Reads eq 5 from the spring pass's stored forces (w.spring_force),
  // computed before each substep: the closing pass of a tick then leaves
  // the next tick's, mended where bodies moved nodes (sim/force_cache.h).
  bool spring_pass;
  bool solid_model;  // available with TOFU_MODEL_SOLID
  // tofu_world_create refuses a substep above the stable one (the
  // integrator's energy test cannot stand in for it).
  bool refused_past_stable_step;
  EnergyPolicy energy;
  StabilityMap stability;  // nullptr: unconditionally stable
};

// The row of a tofu_integrator value, or nullptr when there is none.
const Integrator* find_integrator(int32_t id);
// The row of a name, or nullptr.
const Integrator* find_integrator(const char* name);
// The world's (validated at creation, so never null).
const Integrator& integrator_of(const tofu_world& w);
// The names of every row, for messages: "exponential, symplectic_euler, ...".
const char* integrator_names();

}  // namespace tofu
