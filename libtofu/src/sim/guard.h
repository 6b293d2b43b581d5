// The tick guard (guard.cpp): it keeps the state a tick starts from, tests
// the finished tick, and puts the start back when the tick fails, so that a
// failed tick changes nothing and returns TOFU_E_UNSTABLE with the reason.
// It runs while tofu_world_def.guard is 1 (the default), whatever the
// TOFU_FEATURE_* bits say (they choose what the report holds).
//
// The tests, in order (docs/architecture.md, "The tick guard"):
//   - every position and velocity finite;
//   - the free nodes' velocities not spread so wide that parts of the
//     object would move apart by more than its size in one tick;
//   - no more energy gained than the tool, the ground and gravity put in,
//     as the integrator's energy policy says (sim/integrators.h), against
//     the ledger below.
#pragma once

#include <memory>

#include "tofu/tofu.h"

struct tofu_world;

namespace tofu {

// The energies of a state, J (sim/energy.cpp).
struct Energies {
  double kinetic = 0;    // sum of m v^2 / 2
  double potential = 0;  // gravity's -m g.x plus the elastic energy
  double elastic = 0;    // of the live springs (the solid model: the intact tets)
};

// The guard's ledger, part of the world's state (sim/world_state.h): a
// resumed run refuses the ticks the straight run refuses.
struct GuardLedger {
  Energies energy;           // of the state now (the last accepted tick, creation, set_state)
  double budget = 0;         // kinetic + elastic at creation (set_state) plus all put in since, J
  double floor = 0;          // gains below this never count: 1e-6 (M |g| L + k L^2), J
  double from_bodies = 0;    // put in by the tool and the ground in this tick (contact.cpp), J
};

struct WorldState;  // sim/world_state.h
struct WorldStateDeleter {
  void operator()(WorldState* s) const;
};

struct Guard {
  GuardLedger ledger;
  std::unique_ptr<WorldState, WorldStateDeleter> before;  // the tick's start
};

// At creation (the masses, the integrator and the contacts' room made):
// the snapshot, the energy floor (from the object's mass, kg) and the ledger.
void guard_create(tofu_world& w, double object_mass);
// The ledger afresh, as at creation: tofu_world_set_state, old checkpoints.
void guard_restart(tofu_world& w);
// The energies are summed at the end of a tick: for the report
// (TOFU_FEATURE_ENERGY) or for the guard's energy test.
bool energy_wanted(const tofu_world& w);
// Every move a body makes is booked (contact.cpp) for the energy test.
bool guard_books_energy(const tofu_world& w);

// The tick's calls, in order: begin keeps the start; accept tests the
// finished tick (TOFU_E_UNSTABLE and a sentence when it fails); rollback
// puts the start back (with the guard off there is none to put back: the
// world keeps what the failed tick left).
void guard_begin(tofu_world& w);
tofu_status guard_accept(tofu_world& w);
void guard_rollback(tofu_world& w);

}  // namespace tofu
