// The tick guard (guard.h): its snapshot, its ledger and its tests.
#include "sim/guard.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "sim/integrators.h"
#include "sim/snapshot_copy.h"
#include "sim/world_state.h"

namespace tofu {

void WorldStateDeleter::operator()(WorldState* s) const { delete s; }

namespace {

// The energy test runs for the integrators that have an energy policy.
bool guard_tests_energy(const tofu_world& w) {
  return w.def.guard && integrator_of(w).energy != EnergyPolicy::kExempt;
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

// With the energies summed, the sums touch every position and velocity,
// and a non-finite one makes them non-finite: the arrays are scanned only
// then.
tofu_status check_finite(const tofu_world& w, uint64_t tick) {
  const Energies& e = w.guard.ledger.energy;
  if (energy_wanted(w) && std::isfinite(e.kinetic + e.potential)) return TOFU_OK;
  const long bad_x = first_non_finite(w.positions), bad_v = first_non_finite(w.velocities);
  if (bad_x < 0 && bad_v < 0) return TOFU_OK;
  const long at = bad_x >= 0 ? bad_x : bad_v;
  return fail(TOFU_E_UNSTABLE, "tick %llu rejected and rolled back: node %ld's %s became non-finite "
              "(time step %g s too large for this stiffness and mass?)",
              (unsigned long long)tick, at / 3, bad_x >= 0 ? "position" : "velocity", w.def.time_step);
}

// The kinematic test, for every integrator and with or without the energy
// test: the free nodes' velocities, spread over a box whose diagonal times
// tau exceeds the object's size, would move parts of it apart by more than
// its whole size in one tick. No contact, spring or element of the model
// throws material so fast (the paper's stick at 10 m/s spreads them over
// about 20 m/s; the bound is 52 m/s for the 3 cm cube at 1 ms), but an
// integrator that runs away does while every value is still finite, and
// XPBD's energy may grow with what a contact puts in (its energy policy
// holds it per tick only). Held nodes move with their body and do not
// count; the spread, not the speed, so that falling or being carried is
// never refused.
tofu_status check_flying_off(const tofu_world& w, uint64_t tick) {
  const size_t n = w.hold.size();
  const double* v = w.velocities.data();
  const uint8_t* hold = w.hold.data();
  // The bounds alone first, by min and max without branches on the values
  // (every tick); the nodes at the bounds only for the message.
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (size_t i = 0; i < n; ++i) {
    if (hold[i] != kFree) continue;
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], v[3 * i + d]), hi[d] = std::max(hi[d], v[3 * i + d]);
  }
  if (!(lo[0] <= hi[0])) return TOFU_OK;  // no free node
  const double spread = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
  if (spread * w.def.time_step <= w.object_size) return TOFU_OK;
  int axis = 0;
  for (int d = 1; d < 3; ++d)
    if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
  size_t lo_at = 0, hi_at = 0;  // the first free node at each bound
  for (size_t i = n; i-- > 0;) {
    if (hold[i] != kFree) continue;
    if (v[3 * i + axis] == lo[axis]) lo_at = i;
    if (v[3 * i + axis] == hi[axis]) hi_at = i;
  }
  return fail(TOFU_E_UNSTABLE, "tick %llu rejected and rolled back: the state flies apart: the free nodes' velocities "
              "spread over %g m/s (node %zu at %g m/s and node %zu at %g m/s along %c), which would move parts of "
              "the object apart by %g m in one tick of %g s, more than its size %g m: the integration ran away "
              "(shorten time_step, soften the material or add damping)",
              (unsigned long long)tick, spread, hi_at, hi[axis], lo_at, lo[axis], "XYZ"[axis],
              spread * w.def.time_step, w.def.time_step, w.object_size);
}

// The energy test. A stable tick loses energy to damping, friction and
// cuts, and gains only what the tool and the ground put in and what
// gravity releases; an unstable one multiplies it. Two limits:
//  - in one tick, no gain above twice the energy in play (XPBD's single
//    sweep on stiff springs may add some; a fast blow-up passes any factor);
//  - with EnergyPolicy::kBudget, kinetic + elastic energy never above four
//    times the budget: the energy at creation (or set_state) plus
//    everything put in since, which catches a slow blow-up that grows a few
//    percent a tick.
// Gains below the floor (a millionth of the object's energy scale) never
// count, so a network at rest is not refused for its round-off. On success
// the budget takes in what this tick put in.
tofu_status check_energy(tofu_world& w, const Energies& before, uint64_t tick) {
  GuardLedger& g = w.guard.ledger;
  const Energies& now = g.energy;
  const double start = before.kinetic + before.potential;
  const double end = now.kinetic + now.potential;
  const double gravity_release = (before.potential - before.elastic) - (now.potential - now.elastic);
  const double in_play = before.kinetic + before.elastic + std::abs(g.from_bodies) + std::abs(gravity_release);
  const double gained = end - start - g.from_bodies;
  const double budget = g.budget + std::max(0.0, g.from_bodies + gravity_release);
  const double moving = now.kinetic + now.elastic;
  const bool within_budget =
      integrator_of(w).energy != EnergyPolicy::kBudget || moving <= 4.0 * budget + g.floor;
  if (gained <= 2.0 * in_play + g.floor && within_budget) {
    g.budget = budget;
    return TOFU_OK;
  }
  return fail(TOFU_E_UNSTABLE, "tick %llu rejected and rolled back: the energy grew by %g J to %g J of motion and "
              "stretch, beyond the %g J the tool, the ground and gravity put in: the integration is unstable at "
              "time step %g s (see tofu_world_stable_time_step)",
              (unsigned long long)tick, gained, moving, budget, w.def.time_step);
}

}  // namespace

bool energy_wanted(const tofu_world& w) { return (w.def.features & TOFU_FEATURE_ENERGY) || guard_tests_energy(w); }

bool guard_books_energy(const tofu_world& w) { return guard_tests_energy(w) && !w.solid; }

void guard_create(tofu_world& w, double object_mass) {
  w.guard.before.reset(new WorldState);
  // Every node may be held at once: the snapshot's copy of the contacts
  // then never allocates in a tick either.
  w.guard.before->contacts.reserve(w.contacts.capacity());
  if (!energy_wanted(w)) return;
  guard_restart(w);
  // The scale of the energies in play: lifting the object by one spring,
  // stretching one spring (or one element) by its length.
  const tofu_mesh& mesh = *w.mesh;
  const tofu_world_def& d = w.def;
  double mean_rest = 0;
  for (double l : mesh.rest_lengths) mean_rest += l;
  mean_rest /= double(std::max<size_t>(1, mesh.spring_count()));
  const double g = std::sqrt(d.gravity[0] * d.gravity[0] + d.gravity[1] * d.gravity[1] + d.gravity[2] * d.gravity[2]);
  const double stiffness = w.solid ? d.material.youngs_modulus * mean_rest : d.material.spring_k;
  w.guard.ledger.floor = 1e-6 * (object_mass * g * mean_rest + stiffness * mean_rest * mean_rest);
}

void guard_restart(tofu_world& w) {
  if (!energy_wanted(w)) return;
  update_energy(w);
  w.guard.ledger.budget = w.guard.ledger.energy.kinetic + w.guard.ledger.energy.elastic;
}

void guard_begin(tofu_world& w) {
  if (w.def.guard) {
    WorldState& s = *w.guard.before;
#define TOFU_SAVE_kTick(id, member) save_snapshot(s.id, w.member);  // same sizes every tick: no allocation after the first
#define TOFU_SAVE_kAfter(id, member)
#define TOFU_SAVE(id, path, member, width, since, tick, set) TOFU_SAVE_##tick(id, member)
    TOFU_WORLD_STATE(TOFU_SAVE)
#undef TOFU_SAVE
#undef TOFU_SAVE_kAfter
#undef TOFU_SAVE_kTick
  }
  w.guard.ledger.from_bodies = 0;
}

tofu_status guard_accept(tofu_world& w) {
  if (!w.def.guard) return TOFU_OK;
  const uint64_t tick = w.report.tick + 1;
  if (tofu_status s = check_finite(w, tick); s != TOFU_OK) return s;
  if (tofu_status s = check_flying_off(w, tick); s != TOFU_OK) return s;
  if (guard_tests_energy(w)) return check_energy(w, w.guard.before->guard_ledger.energy, tick);
  return TOFU_OK;
}

void guard_rollback(tofu_world& w) {
  w.force_cache.invalidate();
  if (!w.def.guard) return;
  const WorldState& s = *w.guard.before;
#define TOFU_RESTORE_kTick(id, member) w.member = s.id;
#define TOFU_RESTORE_kAfter(id, member)
#define TOFU_RESTORE(id, path, member, width, since, tick, set) TOFU_RESTORE_##tick(id, member)
  TOFU_WORLD_STATE(TOFU_RESTORE)
#undef TOFU_RESTORE
#undef TOFU_RESTORE_kAfter
#undef TOFU_RESTORE_kTick
}

}  // namespace tofu
