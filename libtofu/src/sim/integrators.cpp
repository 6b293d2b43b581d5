// The integrator table (integrators.h): one row per tofu_integrator.
#include "sim/integrators.h"

#include <cmath>
#include <cstring>
#include <string>

#include "sim/wavefront_pass.h"
#include "sim/world.h"

namespace tofu {
namespace {

// The paper's exponential update (eqs 3-4) of one mode over h, with f = -omega^2 x.
void exponential_map(double omega2, double a, double h, double m[4]) {
  const double y = a * h;
  const double phi = y > 0 ? -std::expm1(-y) / a : h;
  const double drift = y > 1e-4 ? (y + std::expm1(-y)) / (y * y) : 0.5 - y / 6;  // (h - phi)/(a h^2)
  m[0] = 1 - omega2 * h * h * drift, m[1] = phi, m[2] = -omega2 * phi, m[3] = std::exp(-y);
}

// Symplectic Euler with the damping taken implicitly (integrate_symplectic.cpp).
void symplectic_map(double omega2, double a, double h, double m[4]) {
  const double d = 1.0 / (1.0 + a * h);
  m[0] = 1 - omega2 * h * h * d, m[1] = h * d, m[2] = -omega2 * h * d, m[3] = d;
}

tofu_status create_exponential(tofu_world& w) {
  compute_exponential_constants(w);
  build_wavefront(w);
  return TOFU_OK;
}
tofu_status create_symplectic(tofu_world& w) {
  compute_damping_decay(w);
  return TOFU_OK;
}
tofu_status create_xpbd(tofu_world& w) {
  compute_damping_decay(w);
  create_xpbd_state(w);
  return TOFU_OK;
}

const Integrator kIntegrators[] = {
    {TOFU_INTEGRATOR_EXPONENTIAL, "exponential", create_exponential,
     [](tofu_world& w) { integrate_exponential(w); return TOFU_OK; },
     /*spring_pass*/ true, /*solid_model*/ false, /*refused_past_stable_step*/ false, EnergyPolicy::kBudget,
     exponential_map},
    // Its true energy swings by a factor (1 + omega h/2)/(1 - omega h/2) in
    // a stable run, so no energy test holds it; past its stable step it only
    // multiplies round-off until the values explode while staying finite
    // for a while: refused at creation instead.
    {TOFU_INTEGRATOR_SYMPLECTIC_EULER, "symplectic_euler", create_symplectic,
     [](tofu_world& w) { integrate_symplectic_euler(w); return TOFU_OK; },
     true, /*solid_model*/ true, /*refused_past_stable_step*/ true, EnergyPolicy::kExempt, symplectic_map},
    {TOFU_INTEGRATOR_IMPLICIT_EULER, "implicit_euler", create_implicit_solver, integrate_implicit_euler,
     false, false, false, EnergyPolicy::kBudget, nullptr},
    // Its projections turn a contact's push into motion without regard for
    // energy (unconditionally stable: the other tests hold it), so its
    // energy may grow past any budget with what the contacts put in.
    {TOFU_INTEGRATOR_XPBD, "xpbd", create_xpbd, [](tofu_world& w) { integrate_xpbd(w); return TOFU_OK; },
     false, false, false, EnergyPolicy::kPerTick, nullptr},
};

}  // namespace

const Integrator* find_integrator(int32_t id) {
  for (const Integrator& i : kIntegrators)
    if (i.id == id) return &i;
  return nullptr;
}

const Integrator* find_integrator(const char* name) {
  for (const Integrator& i : kIntegrators)
    if (std::strcmp(i.name, name) == 0) return &i;
  return nullptr;
}

const Integrator& integrator_of(const tofu_world& w) { return *find_integrator(w.def.integrator); }

const char* integrator_names() {
  static const std::string names = [] {
    std::string s;
    for (const Integrator& i : kIntegrators) s += (s.empty() ? "" : ", ") + std::string(i.name);
    return s;
  }();
  return names.c_str();
}

}  // namespace tofu
