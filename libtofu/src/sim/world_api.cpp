// The world's C entry points: defaults, validation, creation, state access.
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/abi.h"
#include "core/error.h"
#include "sim/integrators.h"
#include "sim/visible_surface.h"
#include "sim/warm_up.h"
#include "sim/world.h"
#include "sim/world_def_check.h"
#include "sim/world_state.h"

namespace {

bool finite_positive(double v) { return std::isfinite(v) && v > 0; }

constexpr uint32_t kMaxSubsteps = 100000;

// kg: total_mass, or density times the mesh's volume.
// The diagonal of the rest positions' bounding box, m.
double rest_diagonal(const tofu_mesh& mesh) {
  double lo[3], hi[3];
  for (int d = 0; d < 3; ++d) lo[d] = hi[d] = mesh.rest_positions.empty() ? 0.0 : mesh.rest_positions[d];
  for (size_t k = 0; k < mesh.rest_positions.size(); ++k)
    lo[k % 3] = std::min(lo[k % 3], mesh.rest_positions[k]), hi[k % 3] = std::max(hi[k % 3], mesh.rest_positions[k]);
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                   (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

double object_mass(const tofu_world& w) {
  const tofu_material& m = w.def.material;
  return m.total_mass > 0 ? m.total_mass : m.density * w.mesh->volume;
}

__attribute__((format(printf, 3, 4))) tofu_status bad(tofu::DefProblem* why, const char* field, const char* format, ...) {
  char rule[256];
  va_list args;
  va_start(args, format);
  std::vsnprintf(rule, sizeof rule, format, args);
  va_end(args);
  why->field = field;
  why->rule = rule;
  return TOFU_E_INVALID_ARGUMENT;
}

}  // namespace

namespace tofu {

// Every rule of a tofu_world_def, once: tofu_world_create runs it, and so
// does a scene (scene_parse.cpp), which names its own key instead of the
// field. The rule reads after the field ("must be > 0 N/m, got -1").
tofu_status check_world_def(const tofu_world_def& d, DefProblem* why) {
  const tofu_material& m = d.material;
  const int model = m.model;
  if (model != TOFU_MODEL_PAPER && model != TOFU_MODEL_SOLID)
    return bad(why, "material.model", "is %d, neither TOFU_MODEL_PAPER (0) nor TOFU_MODEL_SOLID (1)", model);
  if (!(std::isfinite(m.total_mass) && m.total_mass >= 0)) return bad(why, "material.total_mass", "must be > 0 kg (or 0: from material.density), got %g", m.total_mass);
  if (!(std::isfinite(m.density) && m.density >= 0)) return bad(why, "material.density", "must be >= 0 kg/m^3, got %g", m.density);
  if (m.total_mass == 0 && m.density == 0) return bad(why, "material.total_mass", "must be > 0 kg, got 0 (or set material.density, kg/m^3)");
  if (model == TOFU_MODEL_PAPER) {
    if (!finite_positive(m.spring_k)) return bad(why, "material.spring_k", "must be > 0 N/m, got %g", m.spring_k);
    if (!(std::isfinite(m.damping_alpha) && m.damping_alpha >= 0)) return bad(why, "material.damping_alpha", "must be >= 0, got %g", m.damping_alpha);
    if (!(std::isfinite(m.stretch_limit) && m.stretch_limit > 1)) return bad(why, "material.stretch_limit", "must be > 1, got %g", m.stretch_limit);
  } else {
    if (!finite_positive(m.youngs_modulus)) return bad(why, "material.youngs_modulus", "must be > 0 Pa, got %g", m.youngs_modulus);
    if (!(std::isfinite(m.poisson_ratio) && m.poisson_ratio >= 0 && m.poisson_ratio <= 0.499))
      return bad(why, "material.poisson_ratio", "must be in [0, 0.499], got %g", m.poisson_ratio);
    if (!(std::isfinite(m.viscosity) && m.viscosity >= 0)) return bad(why, "material.viscosity", "must be >= 0 Pa s, got %g", m.viscosity);
    if (!finite_positive(m.fracture_strain)) return bad(why, "material.fracture_strain", "must be > 0, got %g", m.fracture_strain);
    if (!(std::isfinite(m.crush_strain) && m.crush_strain > 0 && m.crush_strain < 1))
      return bad(why, "material.crush_strain", "must be in (0, 1), got %g", m.crush_strain);
    if (!(std::isfinite(m.absolute_damping) && m.absolute_damping >= 0))
      return bad(why, "material.absolute_damping", "must be >= 0 1/s, got %g", m.absolute_damping);
    if (!(std::isfinite(m.fracture_length) && m.fracture_length >= 0))
      return bad(why, "material.fracture_length", "must be >= 0 m (0: no scaling), got %g", m.fracture_length);
    const tofu::Integrator* integrator = tofu::find_integrator(d.integrator);
    if (integrator && !integrator->solid_model)
      return bad(why, "integrator", "%d is not available with material.model TOFU_MODEL_SOLID: use "
                 "TOFU_INTEGRATOR_SYMPLECTIC_EULER (docs/material.md says why)", d.integrator);
  }
  if (!(std::isfinite(m.friction_static) && m.friction_static >= 0)) return bad(why, "material.friction_static", "must be >= 0, got %g", m.friction_static);
  if (!(std::isfinite(m.friction_dynamic) && m.friction_dynamic >= 0)) return bad(why, "material.friction_dynamic", "must be >= 0, got %g", m.friction_dynamic);
  if (m.friction_dynamic > m.friction_static) return bad(why, "material.friction_dynamic", "must not exceed material.friction_static (%g), got %g", m.friction_static, m.friction_dynamic);
  if (!(finite_positive(d.time_step) && d.time_step <= 1.0)) return bad(why, "time_step", "must be in (0, 1] s, got %g", d.time_step);
  if (d.substeps > kMaxSubsteps) return bad(why, "substeps", "must be in [0, %u] (0: as many as the stable step needs), got %u", kMaxSubsteps, d.substeps);
  if (!tofu::find_integrator(d.integrator)) return bad(why, "integrator", "%d is not a tofu_integrator", int(d.integrator));
  if (d.solver_iterations > 1000000) return bad(why, "solver_iterations", "must be <= 1000000 (0: the integrator's default), got %u", d.solver_iterations);
  if (!(std::isfinite(d.solver_tolerance) && d.solver_tolerance >= 0 && d.solver_tolerance < 1))
    return bad(why, "solver_tolerance", "must be in [0, 1) (0: the default 1e-10), got %g", d.solver_tolerance);
  if (d.threads > tofu::kMaxThreads)
    return bad(why, "threads", "must be <= %u (0 or 1: the calling thread only), got %u", tofu::kMaxThreads, d.threads);
  if ((d.enqueue_task == nullptr) != (d.finish_task == nullptr))
    return bad(why, "enqueue_task", "and finish_task are set together (a host's task system) or both NULL (the "
               "library's pool), got %s", d.enqueue_task ? "finish_task is NULL" : "enqueue_task is NULL");
  if (!tofu::finite3(d.gravity)) return bad(why, "gravity", "must be finite, got (%g, %g, %g)", d.gravity[0], d.gravity[1], d.gravity[2]);
  if (!std::isfinite(d.ground_height)) return bad(why, "ground_height", "must be finite, got %g", d.ground_height);
  if (d.force_filter_window < 1 || d.force_filter_window > 10000) return bad(why, "force_filter_window", "must be in [1, 10000] ticks, got %u", d.force_filter_window);
  if (d.features & ~uint32_t(TOFU_FEATURE_ALL)) return bad(why, "features", "has unknown bits 0x%x", d.features & ~uint32_t(TOFU_FEATURE_ALL));
  if (d.guard > 1) return bad(why, "guard", "must be 1 (on, the default) or 0 (off), got %u", d.guard);
  return TOFU_OK;
}

}  // namespace tofu

namespace {

tofu_status validate(const tofu_world_def& d) {
  tofu::DefProblem why;
  if (const tofu_status s = tofu::check_world_def(d, &why); s != TOFU_OK)
    return tofu::fail(s, "%s %s", why.field.c_str(), why.rule.c_str());
  return TOFU_OK;
}

// The object's mass (total_mass, or density times the mesh's volume) spread
// by the mesh's fractions, and each node's absolute damping c_i: eq 2,
// c_i = 2 alpha sqrt(k_max,i m_i) in the paper model (every spring has the
// same k, so k_max,i = k at a node with a spring); m_i times
// absolute_damping in the solid model. Refuses what gives no finite,
// positive mass.
tofu_status compute_masses_and_damping(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t n = mesh.node_count();
  const tofu_material& mat = w.def.material;
  const double total = object_mass(w);
  if (!finite_positive(total))
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "the object's mass (material.density %g kg/m^3 times the mesh volume "
                      "%g m^3) is not a finite, positive number of kg", mat.density, mesh.volume);
  const bool paper = w.def.material.model == TOFU_MODEL_PAPER;
  for (size_t i = 0; i < n; ++i) {
    w.masses[i] = total * mesh.mass_fraction[i];
    if (!finite_positive(w.masses[i]))
      return tofu::fail(TOFU_E_INVALID_ARGUMENT, "node %zu's mass is %g kg (the mesh's share %g of %g kg): the mesh or "
                        "the material gives no finite, positive masses", i, w.masses[i], mesh.mass_fraction[i], total);
    const bool has_spring = mesh.node_spring_offset[i + 1] > mesh.node_spring_offset[i];
    const double k_max = has_spring ? mat.spring_k : 0.0;
    w.damping[i] = paper ? 2.0 * mat.damping_alpha * std::sqrt(k_max * w.masses[i]) : w.masses[i] * mat.absolute_damping;
    if (!std::isfinite(w.damping[i]))
      return tofu::fail(TOFU_E_INVALID_ARGUMENT, "node %zu's damping (eq 2) is not finite: material.spring_k %g N/m "
                        "and material.damping_alpha %g are too large", i, mat.spring_k, mat.damping_alpha);
  }
  return TOFU_OK;
}

}  // namespace

extern "C" tofu_world_def tofu_world_def_paper(void) {
  tofu_world_def d{};
  d.struct_size = sizeof d;
  d.material.total_mass = 0.030;   // Table 1 and section 3.2
  d.material.spring_k = 30.0;
  d.material.damping_alpha = 30.0;
  d.material.stretch_limit = 1.3;
  d.material.friction_static = 3.0;
  d.material.friction_dynamic = 1.5;
  d.time_step = 0.001;
  d.substeps = 1;
  d.integrator = TOFU_INTEGRATOR_EXPONENTIAL;
  d.gravity[0] = 0.0;
  d.gravity[1] = -9.81;
  d.gravity[2] = 0.0;
  d.ground_height = 0.0;
  d.force_filter_window = 5;
  d.features = TOFU_FEATURE_ALL;
  d.threads = 1;
  d.guard = 1;
  return d;
}

// The solid model calibrated to a soft (silken) tofu: docs/material.md gives
// the sources and the measurements behind each value.
extern "C" tofu_world_def tofu_world_def_default(void) {
  tofu_world_def d = tofu_world_def_paper();
  tofu_material& m = d.material;
  m.model = TOFU_MODEL_SOLID;
  m.total_mass = 0;           // from the density: the paper's cube weighs its 30 g
  m.density = 1110;           // kg/m^3: 30 g in the paper's 27 cm^3 cube
  m.youngs_modulus = 12000;   // Pa
  m.poisson_ratio = 0.45;
  m.viscosity = 2;            // Pa s
  m.fracture_strain = 0.20;
  m.crush_strain = 0.45;
  m.absolute_damping = 0;
  m.fracture_length = 0.0034;  // the paper's spacing: that mesh breaks at the strains above
  m.friction_static = 0.3;    // a wet gel on a smooth stick
  m.friction_dynamic = 0.2;
  d.integrator = TOFU_INTEGRATOR_SYMPLECTIC_EULER;
  d.substeps = 0;             // as many as the stable step needs
  return d;
}

extern "C" tofu_status tofu_world_create(const tofu_mesh* mesh, const tofu_world_def* caller_def,
                                         tofu_world** out) {
  using tofu::fail;
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  if (!mesh) return fail(TOFU_E_INVALID_ARGUMENT, "mesh is NULL");
  if (!caller_def) return fail(TOFU_E_INVALID_ARGUMENT, "def is NULL: start from tofu_world_def_default()");
  tofu_world_def used{};  // an older caller's smaller def: the defaults past its struct_size
  if (tofu_status s = tofu::read_def(caller_def, tofu_world_def_default(), "tofu_world_def", &used); s != TOFU_OK)
    return s;
  const tofu_world_def* def = &used;
  if (tofu_status s = validate(*def); s != TOFU_OK) return s;
  // The spring pass addresses its records (4 doubles per spring) by 32-bit offsets.
  if (mesh->spring_count() >= (size_t(1) << 30))
    return fail(TOFU_E_INVALID_ARGUMENT, "the mesh has %zu springs: a world holds fewer than 2^30", mesh->spring_count());
  const bool solid = def->material.model == TOFU_MODEL_SOLID;
  if (solid && mesh->tet_count() == 0)
    return fail(TOFU_E_INVALID_ARGUMENT, "material.model TOFU_MODEL_SOLID needs a tetrahedral mesh; this one has springs "
                "only (tofu_mesh_from_springs): use TOFU_MODEL_PAPER");
  TOFU_GUARD_BEGIN
  auto w = std::make_unique<tofu_world>();
  w->mesh = mesh;
  w->def = *def;
  w->def.struct_size = sizeof(tofu_world_def);
  const size_t n = mesh->node_count(), s = mesh->spring_count();
  w->positions = mesh->rest_positions;
  w->velocities.assign(3 * n, 0.0);
  w->spring_alive.assign(s, 1);
  w->masses.resize(n);
  w->damping.resize(n);
  w->hold.assign(n, tofu::kFree);
  if (tofu_status st = compute_masses_and_damping(*w); st != TOFU_OK) return st;
  // A thread pays for itself only with enough work to share: at most one
  // per kSpringsPerThread springs, or per chunk of the solid's tets
  // (documented with tofu_world_def.threads).
  size_t threads = 1;
  if (solid) {
    tofu::create_solid(*w);
    threads = std::min<size_t>(def->threads, w->mesh->tet_count() / tofu::kTetsPerChunk);
  } else {
    tofu::build_spring_gather(*w);
    threads = std::min<size_t>(def->threads, s / tofu::kSpringsPerThread);
  }
  if (threads > 1)
    w->pool = std::make_unique<tofu::WorkerPool>(unsigned(threads),
                                                 tofu::HostTasks{def->enqueue_task, def->finish_task, def->task_context});
  // substeps 0: as many as the integrator's stable step needs, with a
  // margin for the stiffening of a deformed state (0.8 of it).
  const tofu::Integrator& integrator = *tofu::find_integrator(def->integrator);
  double stable = std::numeric_limits<double>::infinity();
  if (integrator.stability && (def->substeps == 0 || integrator.refused_past_stable_step))
    stable = solid ? tofu::solid_stable_substep(*w) : tofu::stable_substep(*w);
  if (!std::isnan(stable) && !(stable > 0))
    return fail(TOFU_E_INVALID_ARGUMENT, "the stable time step of this mesh and material is %g s: the material is too "
                "stiff for its masses", stable);
  if (def->substeps == 0) {
    const double needed = std::isfinite(stable) ? std::ceil(def->time_step / (0.8 * stable)) : 1.0;
    if (!(needed <= kMaxSubsteps))
      return fail(TOFU_E_INVALID_ARGUMENT, "substeps 0 (automatic) would need %g substeps of the %g s tick (stable "
                  "step %g s), more than %u: soften the material, coarsen the mesh or shorten time_step",
                  needed, def->time_step, stable, kMaxSubsteps);
    w->def.substeps = uint32_t(std::max(1.0, needed));
  }
  w->substep = def->time_step / w->def.substeps;
  if (!(w->substep > 0)) return fail(TOFU_E_INVALID_ARGUMENT, "time_step / substeps underflows to 0");
  // Each integrator allocates only its own state.
  if (tofu_status st = integrator.create(*w); st != TOFU_OK) return st;
  if (!solid && (def->features & TOFU_FEATURE_CUTTING)) {
    const double lp = def->material.stretch_limit;
    w->cut_length_squared.resize(s);
    for (size_t k = 0; k < s; ++k) {
      const double limit = lp * mesh->rest_lengths[k];
      w->cut_length_squared[k] = limit * limit;
    }
  }
  w->force_history.assign(3 * size_t(def->force_filter_window), 0.0);
  w->object_size = rest_diagonal(*mesh);
  // Every node may be held at once: reserving that keeps the tick free of
  // allocation (and the rollback copy the same size).
  w->contacts.reserve(n);
  w->force_cache.reserve(n);
  w->report.struct_size = sizeof(tofu_step_report);
  w->report.springs_alive = s;
  // Past its stable step (symplectic Euler: sim/integrators.cpp says why).
  if (integrator.refused_past_stable_step && w->substep > stable)
    return fail(TOFU_E_INVALID_ARGUMENT, "integrator symplectic Euler is unstable at time_step / substeps = %g s for "
                "this mesh and material (its stable step is %g s): raise substeps to at least %.0f (or 0: automatic)%s",
                w->substep, stable, std::ceil(def->time_step / stable),
                solid ? "" : ", or use TOFU_INTEGRATOR_EXPONENTIAL or TOFU_INTEGRATOR_IMPLICIT_EULER");
  if (solid) {
    tofu::compute_solid_forces(*w, true);
    w->force_cache.mark_current();  // the solid's forces are those of the state now
  }
  tofu::guard_create(*w, object_mass(*w));
  *out = w.release();
  return TOFU_OK;
  TOFU_GUARD_END
}

extern "C" void tofu_world_destroy(tofu_world* world) { delete world; }

extern "C" tofu_status tofu_world_set_tool(tofu_world* w, const tofu_tool_def* def) {
  if (!w) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  TOFU_GUARD_BEGIN
  std::unique_ptr<tofu::ToolShape> shape;
  if (def) {
    if (tofu_status s = tofu::make_tool_shape(def, &shape); s != TOFU_OK) return s;
  }
  // Release the old tool's contacts; ground contacts stay.
  auto& c = w->contacts;
  for (const auto& contact : c)
    if (contact.body == tofu::kTool) w->hold[contact.node] = tofu::kFree;
  c.erase(std::remove_if(c.begin(), c.end(), [](const tofu::Contact& k) { return k.body == tofu::kTool; }), c.end());
  w->tool = tofu::Tool{};
  w->tool.shape = std::move(shape);
  return TOFU_OK;
  TOFU_GUARD_END
}

extern "C" tofu_status tofu_world_set_tool_pose(tofu_world* w, const double position[3],
                                                const double orientation[4]) {
  using tofu::fail;
  if (!w) return fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  if (!position) return fail(TOFU_E_INVALID_ARGUMENT, "position is NULL");
  if (!w->tool.shape) return fail(TOFU_E_STATE, "the world has no tool: call tofu_world_set_tool first");
  if (!tofu::finite3(position)) return fail(TOFU_E_INVALID_ARGUMENT, "position must be finite, got (%g, %g, %g)", position[0], position[1], position[2]);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  if (orientation) {
    q = Eigen::Quaterniond(orientation[0], orientation[1], orientation[2], orientation[3]);
    const double norm = q.norm();
    if (!std::isfinite(norm) || norm < 1e-6)
      return fail(TOFU_E_INVALID_ARGUMENT, "orientation must be a finite, non-zero quaternion (w,x,y,z), got (%g, %g, %g, %g)",
                  orientation[0], orientation[1], orientation[2], orientation[3]);
    q.normalize();
  }
  w->tool.target.position = Eigen::Vector3d(position[0], position[1], position[2]);
  w->tool.target.orientation = q;
  if (!w->tool.placed) {  // the first pose places the tool without a sweep
    w->tool.pose = w->tool.target;
    w->tool.placed = true;
  }
  return TOFU_OK;
}

extern "C" tofu_status tofu_world_get_tool_pose(const tofu_world* w, double position[3],
                                                double orientation[4]) {
  if (!w) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  if (!w->tool.shape) return tofu::fail(TOFU_E_STATE, "the world has no tool");
  const tofu::Pose& p = w->tool.pose;
  if (position)
    for (int k = 0; k < 3; ++k) position[k] = p.position[k];
  if (orientation) {
    orientation[0] = p.orientation.w();
    orientation[1] = p.orientation.x();
    orientation[2] = p.orientation.y();
    orientation[3] = p.orientation.z();
  }
  return TOFU_OK;
}

extern "C" tofu_status tofu_world_step(tofu_world* w, uint32_t ticks) {
  if (!w) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  TOFU_GUARD_BEGIN
  for (uint32_t t = 0;; ++t) {
    if (w->cancel_requested.load(std::memory_order_relaxed) && w->cancel_requested.exchange(false))
      return tofu::fail(TOFU_E_CANCELLED, "tofu_world_step cancelled after %u of %u ticks (tofu_world_cancel)", t,
                        ticks);
    if (t == ticks) return TOFU_OK;
    if (tofu_status s = tofu::tick(*w); s != TOFU_OK) return s;
  }
  TOFU_GUARD_END
}

extern "C" tofu_status tofu_world_cancel(tofu_world* w) {
  static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may cancel");
  if (!w) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  w->cancel_requested.store(true);
  return TOFU_OK;
}

extern "C" tofu_status tofu_world_get_report(const tofu_world* w, tofu_step_report* out) {
  if (!w) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  return tofu::write_out_or_whole(w->report, "tofu_step_report", out);
}

extern "C" tofu_status tofu_world_get_def(const tofu_world* w, tofu_world_def* out) {
  if (!w) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  return tofu::write_out_or_whole(w->def, "tofu_world_def", out);
}

extern "C" const tofu_mesh* tofu_world_mesh(const tofu_world* w) { return w ? w->mesh : nullptr; }
extern "C" size_t tofu_world_node_count(const tofu_world* w) { return w ? w->masses.size() : 0; }
extern "C" const double* tofu_world_positions(const tofu_world* w) { return w ? w->positions.data() : nullptr; }
extern "C" const double* tofu_world_velocities(const tofu_world* w) { return w ? w->velocities.data() : nullptr; }
extern "C" const double* tofu_world_masses(const tofu_world* w) { return w ? w->masses.data() : nullptr; }
extern "C" const double* tofu_world_damping(const tofu_world* w) { return w ? w->damping.data() : nullptr; }
extern "C" const uint8_t* tofu_world_spring_alive(const tofu_world* w) { return w ? w->spring_alive.data() : nullptr; }

// The arrays of the state (and the guard's copy of them), of what the world
// derives from it and of what it made at creation, as sim/world_state.h
// lists them; the integrators' and the solid model's own.
extern "C" size_t tofu_world_memory_bytes(const tofu_world* w) {
  if (!w) return 0;
  using tofu::heap_bytes;
  size_t bytes = sizeof(tofu_world) + sizeof(tofu::WorldState);
#define TOFU_STATE_BYTES(id, path, member, width, since, tick, set) \
  bytes += heap_bytes(w->member) + heap_bytes(w->guard.before->id);
  TOFU_WORLD_STATE(TOFU_STATE_BYTES)
#undef TOFU_STATE_BYTES
#define TOFU_MEMBER_BYTES(member) bytes += heap_bytes(w->member);
  TOFU_WORLD_DERIVED(TOFU_MEMBER_BYTES)
  TOFU_WORLD_CONSTANT(TOFU_MEMBER_BYTES)
#undef TOFU_MEMBER_BYTES
  if (w->solid) {
    bytes += sizeof(tofu::SolidState);
#define TOFU_SOLID_BYTES(member) bytes += heap_bytes(w->solid->member);
    TOFU_SOLID_DERIVED(TOFU_SOLID_BYTES)
    TOFU_SOLID_CONSTANT(TOFU_SOLID_BYTES)
#undef TOFU_SOLID_BYTES
  }
  if (w->xpbd) bytes += sizeof(tofu::XpbdState) + heap_bytes(w->xpbd->previous) + heap_bytes(w->xpbd->lambda);
  if (w->implicit) bytes += tofu::implicit_solver_bytes(*w->implicit);
  if (w->visible_surface) bytes += w->visible_surface->memory_bytes();
  return bytes;
}

extern "C" tofu_status tofu_world_prefetch(const tofu_world* w, double max_seconds) {
  if (!w) return tofu::fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  if (!(max_seconds > 0.0))
    return tofu::fail(TOFU_E_INVALID_ARGUMENT, "max_seconds must be > 0 (INFINITY: no limit), got %g",
                      max_seconds);
  using std::chrono::nanoseconds;
  const nanoseconds budget = max_seconds >= 1e9 ? nanoseconds::max()
                                                : nanoseconds(static_cast<int64_t>(max_seconds * 1e9));
  tofu::warm_working_set(*w, budget);
  return TOFU_OK;
}

extern "C" tofu_status tofu_world_set_state(tofu_world* w, const double* positions,
                                            const double* velocities) {
  using tofu::fail;
  if (!w) return fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  const size_t n3 = w->positions.size();
  // Check everything before changing anything.
  for (const double* a : {positions, velocities}) {
    if (!a) continue;
    for (size_t i = 0; i < n3; ++i)
      if (!std::isfinite(a[i]))
        return fail(TOFU_E_INVALID_ARGUMENT, "%s[%zu] (node %zu) is not finite",
                    a == positions ? "positions" : "velocities", i, i / 3);
  }
  // Each entry of the state as sim/world_state.h says.
  const double* given_positions = positions;
  const double* given_velocities = velocities;
  bool restart = false;
#define TOFU_SET_kGiven(id, member) tofu::set_given(w->member, given_##id);
#define TOFU_SET_kCleared(id, member) tofu::clear_state(w->member);
#define TOFU_SET_kRestarted(id, member) restart = true;
#define TOFU_SET_kKept(id, member)
#define TOFU_SET(id, path, member, width, since, tick, set) TOFU_SET_##set(id, member)
  TOFU_WORLD_STATE(TOFU_SET)
#undef TOFU_SET
#undef TOFU_SET_kKept
#undef TOFU_SET_kRestarted
#undef TOFU_SET_kCleared
#undef TOFU_SET_kGiven
  w->force_cache.invalidate();
  if (restart) tofu::guard_restart(*w);
  return TOFU_OK;
}

extern "C" tofu_status tofu_world_get_tet_stats(const tofu_world* w, tofu_tet_stats* out) {
  using tofu::fail;
  if (!w) return fail(TOFU_E_INVALID_ARGUMENT, "world is NULL");
  if (!out) return fail(TOFU_E_INVALID_ARGUMENT, "out is NULL");
  if (tofu::caller_struct_size(out) < sizeof(uint32_t))
    return fail(TOFU_E_INVALID_ARGUMENT, "tofu_tet_stats.struct_size is %u: set it to sizeof(tofu_tet_stats)",
                tofu::caller_struct_size(out));
  const tofu_mesh& mesh = *w->mesh;
  const double* x = w->positions.data();
  const double* x0 = mesh.rest_positions.data();
  tofu_tet_stats r{};
  r.struct_size = sizeof r;
  r.tet_count = mesh.tet_count();
  double now = 0, rest = 0;
  for (size_t t = 0; t < mesh.tet_count(); ++t) {
    if (!tofu::tet_intact(mesh.tet_springs.data(), w->spring_alive.data(), t)) continue;
    const uint32_t* n = &mesh.tets[4 * t];
    const double v = tofu::tet_volume(x + 3 * size_t(n[0]), x + 3 * size_t(n[1]), x + 3 * size_t(n[2]), x + 3 * size_t(n[3]));
    ++r.intact_count;
    r.inverted_count += v < 0;
    now += v;
    rest += tofu::tet_volume(x0 + 3 * size_t(n[0]), x0 + 3 * size_t(n[1]), x0 + 3 * size_t(n[2]), x0 + 3 * size_t(n[3]));
  }
  r.intact_volume_ratio = rest > 0 ? now / rest : 1.0;
  return tofu::write_out(r, "tofu_tet_stats", out);
}
