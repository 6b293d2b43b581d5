// Steps 1 and 2 of a tick (paper section 2.4): the tool moves to its target;
// nodes inside the tool are moved along the tool's motion onto its surface (or by the shortest way out when
// the tool did not carry them in), nodes under the ground onto the ground.
// A held node then keeps its contact from tick to tick while the network
// pushes it against the body; Coulomb friction decides how it is held:
//   |f_t| <= mu_s f_n : stuck, carried with the body for the whole tick;
//   otherwise         : sliding, integrated in the tangent plane under
//                       f_t - mu_d f_n t (t along f_t), then put back on it;
//   f_n <= 0          : released, free again.
// f is the node's total force (springs + gravity) at the start of the tick.
//
// The solid model (sim/solid.h) adds what a contact needs to hold still and
// to feel right on a haptic device:
//  - f is its elements' force at the state the tick starts from;
//  - a new contact is stuck or sliding by the same friction cone (never
//    stuck by default: frictionless means sliding);
//  - a sliding node lying on the tool's surface stays held: it is released
//    only when it moved off the surface by more than a small tolerance, or
//    when f_n <= 0;
//  - the tool's motion over the tick is swept in steps of at most a quarter
//    of its smallest extent, so a fast tool meets every node in its path.
#include <cmath>

#include "sim/spring_law.h"
#include "sim/spring_pass.h"
#include "sim/world.h"

namespace tofu {
namespace {

const Eigen::Vector3d kUp(0, 1, 0);

struct Friction {
  double stat, dyn;
};

Friction friction_of(const tofu_world& w) {
  if (!(w.def.features & TOFU_FEATURE_FRICTION)) return {0.0, 0.0};  // frictionless sliding
  return {w.def.material.friction_static, w.def.material.friction_dynamic};
}

Eigen::Vector3d node_position(const tofu_world& w, uint32_t i) {
  const double* x = &w.positions[3 * size_t(i)];
  return {x[0], x[1], x[2]};
}

// Kinetic + gravitational energy of node i and the elastic energy of its
// live springs: moving one node changes the world's energy by exactly the
// change of this.
double local_energy(const tofu_world& w, uint32_t i) {
  const tofu_mesh& mesh = *w.mesh;
  const double* x = w.positions.data();
  const double* v = &w.velocities[3 * size_t(i)];
  const double* g = w.def.gravity;
  const double m = w.masses[i];
  double e = 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) -
             m * (g[0] * x[3 * i] + g[1] * x[3 * i + 1] + g[2] * x[3 * i + 2]);
  const double half_k = 0.5 * w.def.material.spring_k;
  for (uint32_t j = mesh.node_spring_offset[i]; j < mesh.node_spring_offset[i + 1]; ++j) {
    const uint32_t slot = mesh.node_spring_slot[j];
    if (!w.spring_alive[slot >> 1]) continue;
    const size_t o = 3 * size_t(mesh.springs[slot ^ 1]);
    e += spring_energy(spring_of(x[o] - x[3 * i], x[o + 1] - x[3 * i + 1], x[o + 2] - x[3 * i + 2],
                                 mesh.rest_lengths[slot >> 1]),
                       half_k);
  }
  return e;
}

// Eq 5's sum at node i from the stored forces that the last closing pass
// left, instead of afresh: false when they are not those of the positions
// (the cache is not current, or a body moved an end of one of its springs
// earlier in this tick). The same bits as spring_force_at: the same live
// springs in the same order, and each term the same, since a record is
// scale d with d = x_b - x_a, and spring_force_at's d, from the node to the
// other end, is exactly -d at a second end.
bool stored_spring_force_at(const tofu_world& w, uint32_t i, Eigen::Vector3d& f) {
  const ForceCache& cache = w.force_cache;
  if (!cache.current() || !carry_spring_forces() || cache.is_moved(i)) return false;
  const tofu_mesh& mesh = *w.mesh;
  const double* force = w.spring_force.data();
  f.setZero();
  for (uint32_t j = mesh.node_spring_offset[i]; j < mesh.node_spring_offset[i + 1]; ++j) {
    const uint32_t slot = mesh.node_spring_slot[j];
    if (!w.spring_alive[slot >> 1]) continue;
    if (cache.is_moved(mesh.springs[slot ^ 1])) return false;
    const double* r = force + 4 * size_t(slot >> 1);
    const Eigen::Vector3d term(r[0], r[1], r[2]);
    if (slot & 1)
      f -= term;
    else
      f += term;
  }
  return true;
}

// The object's force on node i: its springs' (eq 5) in the paper model, its
// elements' in the solid model (sim/solid.h).
Eigen::Vector3d elastic_force_at(const tofu_world& w, uint32_t i) {
  if (!w.solid) {
    Eigen::Vector3d f;
    return stored_spring_force_at(w, i, f) ? f : spring_force_at(w, i);
  }
  const double* f = &w.solid->force[3 * size_t(i)];
  return {f[0], f[1], f[2]};
}

// Every move of a node by a body goes through here, so the tick guard knows
// how much energy the tool and the ground put in, and the force cache which
// nodes moved.
void set_node(tofu_world& w, uint32_t i, const Eigen::Vector3d& x, const Eigen::Vector3d& v) {
  double* xi = &w.positions[3 * size_t(i)];
  double* vi = &w.velocities[3 * size_t(i)];
  if (xi[0] == x[0] && xi[1] == x[1] && xi[2] == x[2] && vi[0] == v[0] && vi[1] == v[1] && vi[2] == v[2])
    return;  // a node resting on its body: nothing changes
  // (Only for an integrator the guard holds to an energy policy:
  // sim/integrators.h.)
  const bool track = guard_books_energy(w);
  if (track) w.guard.ledger.from_bodies -= local_energy(w, i);
  for (int d = 0; d < 3; ++d) {
    w.positions[3 * size_t(i) + d] = x[d];
    w.velocities[3 * size_t(i) + d] = v[d];
  }
  if (track) w.guard.ledger.from_bodies += local_energy(w, i);
  w.force_cache.mark_moved(i);  // this node's springs' forces are stale now
}

// The friction cone: stuck (carried with the body) while |f_t| <= mu_s f_n,
// else sliding, its normal push cancelled and dynamic friction applied
// (c.slide_force, added each substep). Puts the node at x_new.
void hold_by_cone(tofu_world& w, Contact& c, const Eigen::Vector3d& f, const Eigen::Vector3d& n, double fn,
                  const Eigen::Vector3d& x_new, const Eigen::Vector3d& body_velocity, const Friction& mu) {
  const Eigen::Vector3d ft = f + fn * n;
  const double ft_norm = ft.norm();
  if (ft_norm <= mu.stat * fn) {
    c.hold = kStuck;
    c.slide_force.setZero();
    set_node(w, c.node, x_new, body_velocity);
  } else {
    c.hold = kSliding;
    c.slide_force = fn * n - (ft_norm > 0 ? Eigen::Vector3d(mu.dyn * fn * ft / ft_norm) : Eigen::Vector3d::Zero());
    // Keep the node's tangential velocity; its normal velocity is the body's.
    Eigen::Vector3d v(&w.velocities[3 * size_t(c.node)]);
    v -= (v - body_velocity).dot(n) * n;
    set_node(w, c.node, x_new, v);
  }
}

Eigen::Vector3d total_force_at(const tofu_world& w, uint32_t i) {
  const Eigen::Vector3d g(w.def.gravity[0], w.def.gravity[1], w.def.gravity[2]);
  return elastic_force_at(w, i) + w.masses[i] * g;
}

// Decide stuck / sliding / released for a contact kept from the last tick;
// returns false when released. Puts a held node on its body at the new pose.
bool hold_contact(tofu_world& w, Contact& c, const Pose& tool_from, const Friction& mu) {
  const Eigen::Vector3d f = total_force_at(w, c.node);
  const bool on_tool = c.body == kTool;
  const Pose& to = w.tool.pose;
  const Eigen::Vector3d n = on_tool ? to.direction_to_world(c.normal) : kUp;
  const double fn = -f.dot(n);  // how hard the node is pressed onto the body
  if (fn <= 0) return false;
  const Eigen::Vector3d x_new = on_tool ? to.to_world(c.anchor) : c.anchor;
  const Eigen::Vector3d body_velocity =
      on_tool ? Eigen::Vector3d((x_new - tool_from.to_world(c.anchor)) / w.def.time_step)
              : Eigen::Vector3d::Zero();
  hold_by_cone(w, c, f, n, fn, x_new, body_velocity, mu);
  return true;
}

// A new contact: stuck in the paper model; in the solid model by the
// friction cone of the force the node felt before the body reached it.
void add_contact(tofu_world& w, Contact c, const Eigen::Vector3d& x_new, const Eigen::Vector3d& body_velocity,
                 const Friction& mu) {
  if (!w.solid) {
    set_node(w, c.node, x_new, body_velocity);
  } else {
    const Eigen::Vector3d f = total_force_at(w, c.node);
    const Eigen::Vector3d n = c.body == kTool ? w.tool.pose.direction_to_world(c.normal) : kUp;
    hold_by_cone(w, c, f, n, std::max(0.0, -f.dot(n)), x_new, body_velocity, mu);
  }
  w.hold[c.node] = c.hold;
  w.contacts.push_back(c);
}

// The poses the tool's motion over a tick is tested at: the end pose alone
// in the paper model; in the solid model enough steps between the poses
// that no point of the tool moves more than a quarter of the tool's
// smallest extent from one to the next (at most 64).
int sweep_steps(const tofu_world& w, const Pose& from, const Pose& to) {
  if (!w.solid) return 1;
  const ToolShape& shape = *w.tool.shape;
  const Eigen::Vector3d extent = shape.bounds_max - shape.bounds_min;
  const double reach = std::max(shape.bounds_max.norm(), shape.bounds_min.norm());
  const double travel = (to.position - from.position).norm() + from.orientation.angularDistance(to.orientation) * reach;
  const double step = 0.25 * extent.minCoeff();
  if (!(travel > step)) return 1;
  return int(std::min(64.0, std::ceil(travel / step)));
}

Pose pose_between(const Pose& from, const Pose& to, double t) {
  Pose p;
  p.position = from.position + t * (to.position - from.position);
  p.orientation = from.orientation.slerp(t, to.orientation);
  return p;
}

void add_tool_contacts(tofu_world& w, const Pose& from, const Friction& mu) {
  const ToolShape& shape = *w.tool.shape;
  const Pose& to = w.tool.pose;
  const size_t n = w.masses.size();
  const double tau = w.def.time_step;
  const int steps = sweep_steps(w, from, to);
  // Along the motion only when the tool moved; a tool that only turned, or
  // stood still, pushes nodes out by the shortest way.
  const bool translated = (to.position - from.position).squaredNorm() > 0;
  // Broad phase: the world-space box around the tool's local bounds, at the
  // end pose and (when swept) at the start pose.
  const Eigen::Vector3d half = 0.5 * (shape.bounds_max - shape.bounds_min);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL), hi = Eigen::Vector3d::Constant(-HUGE_VAL);
  for (const Pose* p : {&to, &from}) {
    const Eigen::Vector3d centre = p->to_world(0.5 * (shape.bounds_max + shape.bounds_min));
    const Eigen::Vector3d reach = p->orientation.toRotationMatrix().cwiseAbs() * half;
    lo = lo.cwiseMin(centre - reach), hi = hi.cwiseMax(centre + reach);
    if (steps == 1) break;
  }
  const double* px = w.positions.data();
  for (size_t i = 0; i < n; ++i) {
    const double* xi = px + 3 * i;
    if (xi[0] < lo.x() || xi[0] > hi.x() || xi[1] < lo.y() || xi[1] > hi.y() || xi[2] < lo.z() || xi[2] > hi.z())
      continue;
    if (w.hold[i] != kFree) continue;
    const Eigen::Vector3d x = node_position(w, uint32_t(i));
    // The first of the sweep's poses that holds the node, and the one before.
    Pose before = from, at = to;
    Eigen::Vector3d q1;
    bool inside = false;
    for (int k = 1; k <= steps && !inside; ++k) {
      at = k == steps ? to : pose_between(from, to, double(k) / steps);
      q1 = at.to_local(x);
      inside = !(q1.array() <= shape.bounds_min.array()).any() && !(q1.array() >= shape.bounds_max.array()).any() &&
               shape.contains(q1);
      if (!inside) before = at;
    }
    if (!inside) continue;
    // Where the node sat in the tool's frame before that pose: outside means
    // the tool swept over it, so it goes back along the motion.
    const Eigen::Vector3d q0 = before.to_local(x);
    Eigen::Vector3d surface, normal;
    if (!translated || shape.contains(q0)) {
      const SurfacePoint sp = shape.nearest_surface(q1);
      surface = sp.point, normal = sp.normal;
    } else {
      surface = shape.exit_point(q1, q0);
      normal = shape.normal_at(surface);
    }
    // From there on it rides on the tool: at the end pose it is at the same
    // point of the tool's surface.
    const Eigen::Vector3d x_new = to.to_world(surface);
    const Eigen::Vector3d v_new = (x_new - from.to_world(surface)) / tau;
    add_contact(w, Contact{uint32_t(i), kTool, kStuck, surface, normal, Eigen::Vector3d::Zero()}, x_new, v_new, mu);
  }
}

void add_ground_contacts(tofu_world& w, const Friction& mu) {
  const size_t n = w.masses.size();
  const double ground = w.def.ground_height;
  for (size_t i = 0; i < n; ++i) {
    if (w.hold[i] != kFree || w.positions[3 * i + 1] >= ground) continue;
    Eigen::Vector3d x = node_position(w, uint32_t(i));
    x.y() = ground;
    add_contact(w, Contact{uint32_t(i), kGround, kStuck, x, kUp, Eigen::Vector3d::Zero()}, x, Eigen::Vector3d::Zero(), mu);
  }
}

}  // namespace

// Step 1: the tool moves from its last pose to its target; the contacts
// below sweep that motion.
void move_tool(tofu_world& w, Pose* from) {
  *from = w.tool.pose;
  if (w.tool.placed) w.tool.pose = w.tool.target;
}

void update_contacts(tofu_world& w, const Pose& tool_from) {
  const Friction mu = friction_of(w);
  size_t kept = 0;
  for (Contact& c : w.contacts) {
    const bool keep = c.hold != kFree && hold_contact(w, c, tool_from, mu);
    w.hold[c.node] = keep ? c.hold : kFree;
    if (keep) w.contacts[kept++] = c;
  }
  w.contacts.resize(kept);
  if (w.tool.shape && w.tool.placed) add_tool_contacts(w, tool_from, mu);
  if (w.def.features & TOFU_FEATURE_GROUND) add_ground_contacts(w, mu);
}

void project_sliding_contacts(tofu_world& w) {
  const Pose& to = w.tool.pose;
  for (Contact& c : w.contacts) {
    if (c.hold != kSliding) continue;
    const uint32_t i = c.node;
    Eigen::Vector3d x = node_position(w, i);
    Eigen::Vector3d v(&w.velocities[3 * size_t(i)]);
    if (c.body == kGround) {
      x.y() = w.def.ground_height;
      v.y() = 0;
      c.anchor = x;
    } else {
      Eigen::Vector3d q = to.to_local(x);
      if (!w.tool.shape->contains(q)) {
        // The paper model lets it go at once; the solid model keeps a node
        // that lies on the surface (within its tolerance along the normal).
        const Eigen::Vector3d inward = q - (w.solid ? w.solid->contact_tolerance : 0.0) * c.normal;
        if (!w.solid || !w.tool.shape->contains(inward)) {  // slid off the tool: free again
          c.hold = kFree;
          w.hold[i] = kFree;
          continue;
        }
        q = inward;
      }
      const SurfacePoint sp = w.tool.shape->nearest_surface(q);
      c.anchor = sp.point;
      c.normal = sp.normal;
      const Eigen::Vector3d n = to.direction_to_world(sp.normal);
      x = to.to_world(sp.point);
      v -= v.dot(n) * n;  // the tool is still within the tick
    }
    set_node(w, i, x, v);
  }
}

}  // namespace tofu
