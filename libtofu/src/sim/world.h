// The mutable state of one simulation (struct tofu_world) and the steps of
// its tick, one file each: contact (the tool moves, nodes are held), spring_pass (eq 5, eq 8),
// integrate_*, reaction, energy; tick.cpp runs them in order.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/aligned.h"
#include "mesh/mesh.h"
#include "sim/force_cache.h"
#include "sim/guard.h"
#include "sim/pose.h"
#include "sim/solid.h"
#include "sim/tool_shape.h"
#include "sim/worker_pool.h"
#include "tofu/tofu.h"

namespace tofu {

// What holds a node during a tick (step 2).
enum NodeHold : uint8_t {
  kFree = 0,     // integrated by eqs 3-4
  kStuck = 1,    // carried with its body (static friction holds)
  kSliding = 2,  // integrated in the body's tangent plane, then put back on it
};

enum ContactBody : uint8_t { kTool = 0, kGround = 1 };

struct Contact {
  uint32_t node;
  ContactBody body;
  NodeHold hold;
  Eigen::Vector3d anchor;       // body-local point the node sits on
  Eigen::Vector3d normal;       // body-local outward normal there
  Eigen::Vector3d slide_force;  // added each substep while sliding: cancels
                                // the normal push, applies dynamic friction
};

// The tool as the world sees it: its shape and its motion in this tick.
struct Tool {
  std::unique_ptr<ToolShape> shape;
  bool placed = false;  // takes part in ticks once a pose has been set
  Pose pose;            // where the tool is now (end of the last tick)
  Pose target;          // where the next tick moves it
};

// Per-node constants of the exponential update for the substep h (eqs 3-4
// in the form that stays exact as c -> 0): v' = v*decay + f*force_to_velocity,
// x' = x + v*velocity_to_position + f*force_to_position.
struct ExponentialConstants {
  std::vector<double> decay;                 // exp(-a h), a = c/m
  std::vector<double> velocity_to_position;  // phi = -expm1(-a h)/a  (-> h)
  std::vector<double> force_to_velocity;     // phi/m
  std::vector<double> force_to_position;     // (h - phi)/c            (-> h^2/2m)
  // The wavefront sweep (sim/wavefront_pass.h), when the mesh's springs
  // come sorted by first end; else both empty.
  std::vector<uint32_t> first_spring;  // n + 1: node a's springs as first end
  std::vector<uint32_t> reach;         // n: the farthest second end of nodes 0..a
};

// Implicit Euler's solver state (integrate_implicit.cpp); only that
// integrator allocates it.
struct ImplicitSolver;
void destroy_implicit_solver(ImplicitSolver*);
size_t implicit_solver_bytes(const ImplicitSolver&);
struct ImplicitSolverDeleter {
  void operator()(ImplicitSolver* s) const { destroy_implicit_solver(s); }
};

// XPBD's state (integrate_xpbd.cpp).
struct XpbdState {
  std::vector<double> previous;  // 3n: positions at the substep's start
  std::vector<double> lambda;    // per spring: accumulated Lagrange multiplier
};

// Each node's springs for its sum of eq 5 (sim/spring_pass.h): `plus` those
// it is the first end of (+F), `minus` the second (-F). The first
// plus_width and minus_width of each sit in a fixed-width row per node,
// padded with the zero record s, so the loops over them have the same trip
// count at every node; a node with more has the rest in the overflow
// lists (CSR; plus before overflow_split[i]). Entries are the records'
// offsets in spring_force (4 e), which x86 addressing scales for free.
// Built once per world.
struct SpringGather {
  uint32_t plus_width = 0, minus_width = 0;
  std::vector<uint32_t> rows;             // n (plus_width + minus_width)
  std::vector<uint32_t> overflow_offset;  // n + 1
  std::vector<uint32_t> overflow_split;   // n
  std::vector<uint32_t> overflow;
};

struct VisibleSurface;  // sim/visible_surface.h

}  // namespace tofu

// The members that are state (changed by ticks and by the caller) are
// listed once in sim/world_state.h, which drives the guard's snapshot,
// checkpoints, set_state and tofu_world_memory_bytes; a new one goes there.
struct tofu_world {
  const tofu_mesh* mesh = nullptr;
  tofu_world_def def{};
  double substep = 0;  // h = tau / substeps

  // State, in place for the world's life (the ABI hands out these pointers).
  std::vector<double> positions;     // 3n
  std::vector<double> velocities;    // 3n
  std::vector<uint8_t> spring_alive; // s
  // Per node.
  std::vector<double> masses;        // m_i
  std::vector<double> damping;       // c_i, eq 2
  std::vector<uint8_t> hold;         // tofu::NodeHold
  // The spring pass (sim/spring_pass.h): eq 5 per spring as (fx, fy, fz, 0),
  // plus one zero record at the end (index s) that pads the gather rows.
  tofu::AlignedVector<double> spring_force;  // 4 (s + 1)
  tofu::SpringGather gather;
  std::vector<double> block_elastic;         // per block of kBlockSprings, J
  std::unique_ptr<tofu::WorkerPool> pool;    // def.threads > 1 only
  // Whether spring_force (the solid model: solid->force) is that of the
  // positions, and where bodies moved nodes since (sim/force_cache.h).
  tofu::ForceCache force_cache;
  tofu::ExponentialConstants exponential;  // TOFU_INTEGRATOR_EXPONENTIAL only
  std::unique_ptr<tofu::ImplicitSolver, tofu::ImplicitSolverDeleter> implicit;  // _IMPLICIT_EULER only
  // Implicit Euler's warm start: the last substep's dv (3n), state (a
  // resumed run iterates as the straight one); empty for the others.
  std::vector<double> implicit_warm_start;
  std::unique_ptr<tofu::XpbdState> xpbd;    // TOFU_INTEGRATOR_XPBD only
  // Symplectic Euler and XPBD: per node exp(-c h / m), the damping over a substep.
  std::vector<double> damping_decay;
  // Symplectic Euler: per node h / m, so a substep divides nothing.
  std::vector<double> substep_over_mass;
  // TOFU_MODEL_SOLID only: the elements, their forces and fracture limits
  // (sim/solid.h). The paper model's spring arrays above stay empty then.
  std::unique_ptr<tofu::SolidState> solid;
  // Per spring: the cut threshold (l_p l0)^2, only with TOFU_FEATURE_CUTTING.
  std::vector<double> cut_length_squared;

  tofu::Tool tool;
  std::vector<tofu::Contact> contacts;

  // Eq 7: the last force_filter_window values of eq 6.
  std::vector<double> force_history;  // 3 * window, ring
  uint32_t force_history_count = 0;
  uint32_t force_history_head = 0;

  // Set by tofu_world_cancel (any thread, a signal handler), taken by the
  // next check between ticks of tofu_world_step.
  std::atomic<bool> cancel_requested{false};

  tofu_step_report report{};
  // The tick guard's snapshot and ledger (sim/guard.h).
  tofu::Guard guard;
  // The object's size: the diagonal of its rest positions' bounding box, m.
  // Parts of it moving apart by more than this in one tick have flown off
  // (the tick guard's kinematic test, sim/guard.cpp).
  double object_size = 0;

  // The visible surface's buffers (sim/visible_surface.cpp), made by the
  // first tofu_world_surface call, only with TOFU_FEATURE_RENDER_GEOMETRY.
  // A shared_ptr so this header needs only the declaration above.
  std::shared_ptr<tofu::VisibleSurface> visible_surface;
};

namespace tofu {

// tick.cpp: one tick, steps 1-5.
tofu_status tick(tofu_world& w);

// contact.cpp (step 1): the tool's pose moves to its target.
void move_tool(tofu_world& w, Pose* from);
// contact.cpp (step 2): hold nodes on the tool and on the ground.
void update_contacts(tofu_world& w, const Pose& tool_from);
void project_sliding_contacts(tofu_world& w);
// spring_pass.cpp: the pass itself (spring_pass.h); its per-world arrays,
// made once at creation; the sum of eq 5 at one node straight from the
// current positions (contacts and eq 6).
void build_spring_gather(tofu_world& w);
Eigen::Vector3d spring_force_at(const tofu_world& w, uint32_t node);
// integrate_exponential.cpp (step 3).
void compute_exponential_constants(tofu_world& w);
void integrate_exponential(tofu_world& w);
// The other integrators of step 3, one file each.
void compute_damping_decay(tofu_world& w);
void integrate_symplectic_euler(tofu_world& w);
void add_sliding_forces_symplectic(tofu_world& w);  // the sliding contacts' share of a substep
tofu_status create_implicit_solver(tofu_world& w);
tofu_status integrate_implicit_euler(tofu_world& w);  // TOFU_E_UNSTABLE if CG fails
void create_xpbd_state(tofu_world& w);
void integrate_xpbd(tofu_world& w);
// stable_time_step.cpp: the largest stable substep of the world's integrator;
// the largest eigenvalue of a symmetric A by power iteration from a fixed
// start (every component present): `apply(q, out)` sets out = A q for a unit
// q; at most max_iterations, done when the Rayleigh quotient settles to
// `tolerance` (relative); q ends as the eigenvector (unit).
double stable_substep(const tofu_world& w);
double largest_eigenvalue(size_t dimension, const std::function<void(const std::vector<double>&, std::vector<double>&)>& apply,
                          int max_iterations, double tolerance, std::vector<double>& q);
// reaction.cpp (step 5, eqs 6-7): from the stored forces when the force
// cache says they are the positions', else afresh.
void update_reaction_force(tofu_world& w);
// energy.cpp: kinetic + potential into the guard's ledger, and into the
// report with TOFU_FEATURE_ENERGY; elastic < 0 means "sum the springs
// here", else it was summed by the closing pass.
void update_energy(tofu_world& w, double elastic = -1.0);

}  // namespace tofu
