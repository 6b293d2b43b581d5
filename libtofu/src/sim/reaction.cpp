// Step 5: eq 6, F = sum of the spring forces on the nodes held by the tool:
// the force the object exerts on the tool (a stick pressed down feels +Y);
// eq 7, F_b = mean of the last force_filter_window values of F.
//
// The solid model reports the contact force instead: what each held node
// presses on the tool with, its elastic force plus its weight, f, at the end
// of the tick: all of it for a stuck node (friction holds it), and for a
// sliding one its normal part and the dynamic friction mu_d f_n along its
// tangential part. A frictionless contact thus carries no tangential force.
#include "sim/spring_pass.h"

namespace tofu {

void update_reaction_force(tofu_world& w) {
  const bool spring_forces_current = w.force_cache.exact();
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  size_t touching = 0;
  for (const Contact& c : w.contacts) {
    if (c.body != kTool || c.hold == kFree) continue;
    // The springs push the held node against the tool with f_i: from the
    // stored forces when the closing pass just computed them, else afresh.
    if (w.solid) {
      const double* fe = &w.solid->force[3 * size_t(c.node)];
      const double m = w.masses[c.node];
      const Eigen::Vector3d f(fe[0] + m * w.def.gravity[0], fe[1] + m * w.def.gravity[1], fe[2] + m * w.def.gravity[2]);
      if (c.hold == kStuck) {
        total += f;
      } else {
        const Eigen::Vector3d n = w.tool.pose.direction_to_world(c.normal);
        const double fn = -f.dot(n);
        if (fn > 0) {
          const Eigen::Vector3d ft = f + fn * n;
          const double ft_norm = ft.norm();
          const double mu = (w.def.features & TOFU_FEATURE_FRICTION) ? w.def.material.friction_dynamic : 0.0;
          total += -fn * n + (ft_norm > 0 ? Eigen::Vector3d(mu * fn * ft / ft_norm) : Eigen::Vector3d::Zero());
        }
      }
    } else if (spring_forces_current) {
      double f[3];
      node_spring_force(w, c.node, f);
      total += Eigen::Vector3d(f[0], f[1], f[2]);
    } else {
      total += spring_force_at(w, c.node);
    }
    ++touching;
  }
  tofu_step_report& r = w.report;
  for (int d = 0; d < 3; ++d) r.tool_force[d] = total[d];
  r.contact_count = touching;

  const uint32_t window = w.def.force_filter_window;
  double* slot = &w.force_history[3 * size_t(w.force_history_head)];
  for (int d = 0; d < 3; ++d) slot[d] = total[d];
  w.force_history_head = (w.force_history_head + 1) % window;
  if (w.force_history_count < window) ++w.force_history_count;
  // Sum in slot order so the result does not depend on where the ring starts.
  double mean[3] = {0, 0, 0};
  for (uint32_t k = 0; k < w.force_history_count; ++k)
    for (int d = 0; d < 3; ++d) mean[d] += w.force_history[3 * size_t(k) + d];
  for (int d = 0; d < 3; ++d) r.tool_force_filtered[d] = mean[d] / w.force_history_count;
}

}  // namespace tofu
