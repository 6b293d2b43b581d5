// The solid model's first substep of a tick from the forces of the last
// closing pass (sim/force_cache.h): between the two only the contacts moved
// nodes, so only the tets with a moved corner have new forces, and only
// the sums of those tets' corners change.
//
// A full pass (solid.cpp: accumulate) sums each node's force over its
// intact tets in ascending tet order, chunk by chunk (SolidChunk), the
// chunks then added in chunk order, and the residual springs on top in list
// order; a tet's corner forces are a pure function of its corners, the same
// in every vector width. So each remade node is summed again from all of
// its tets in that order: the same bits as the full pass.
#include <cstdlib>

#include "sim/solid.h"
#include "sim/world.h"

namespace tofu {
namespace {

size_t patch_tet_budget(size_t tets) { return tets / 8 + 8; }

// Puts the patch's per-node and per-tet marks back to none.
void clear_marks(SolidState& s) {
  for (uint32_t i : s.patch_nodes) s.patch_node[i] = 0;
  for (uint32_t t : s.patch_tets) s.patch_slot[t] = SolidState::kNoSlot;
}

}  // namespace

void build_node_tets(SolidState& s, const tofu_mesh& mesh) {
  const size_t tets = mesh.tet_count(), nodes = mesh.node_count();
  s.node_tet_offset.clear();
  s.node_tets.clear();
  if (4 * tets > UINT32_MAX) return;  // no patch: every substep a full pass
  s.node_tet_offset.assign(nodes + 1, 0);
  for (size_t k = 0; k < 4 * tets; ++k) ++s.node_tet_offset[mesh.tets[k] + 1];
  for (size_t i = 0; i < nodes; ++i) s.node_tet_offset[i + 1] += s.node_tet_offset[i];
  s.node_tets.resize(4 * tets);
  std::vector<uint32_t> fill(s.node_tet_offset.begin(), s.node_tet_offset.end() - 1);
  for (size_t k = 0; k < 4 * tets; ++k) s.node_tets[fill[mesh.tets[k]]++] = uint32_t(k);  // k = 4 tet + corner
  s.patch_slot.assign(tets, SolidState::kNoSlot);
  s.patch_node.assign(nodes, 0);
  // Reserved whole, so a tick never allocates: past an eighth of the tets
  // the patch gives way to a full pass, which is then about as cheap.
  s.patch_nodes.reserve(nodes);
  s.patch_tets.reserve(patch_tet_budget(tets));
  s.patch_forces.reserve(12 * patch_tet_budget(tets));
}

bool carry_solid_forces() {
#if TOFU_TEST_HOOKS
  return std::getenv("TOFU_FRESH_SPRING_FORCES") == nullptr;
#else
  return true;
#endif
}

void patch_solid_forces(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  SolidState& s = *w.solid;
  if (s.node_tets.empty()) {
    compute_solid_substep_forces(w);
    w.force_cache.mark_current();
    return;
  }
  const uint32_t* offset = s.node_tet_offset.data();
  const uint32_t* node_tets = s.node_tets.data();
  uint8_t* remade = s.patch_node.data();
  std::vector<uint32_t>& nodes = s.patch_nodes;
  nodes.clear();
  auto remake = [&](uint32_t i, uint8_t mark) {
    if (!remade[i]) nodes.push_back(i);
    if (remade[i] < mark) remade[i] = mark;
  };
  // The nodes to remake: the moved ones, the corners of their tets, and the
  // other ends of their residual springs.
  for (uint32_t i : w.force_cache.moved()) {
    remake(i, 2);
    for (uint32_t k = offset[i]; k < offset[i + 1]; ++k) {
      const uint32_t* n = &mesh.tets[4 * size_t(node_tets[k] >> 2)];
      for (int c = 0; c < 4; ++c) remake(n[c], 1);
    }
  }
  const uint8_t* alive = w.spring_alive.data();
  for (uint32_t e : s.residual) {
    const uint32_t a = mesh.springs[2 * e], b = mesh.springs[2 * e + 1];
    if (alive[e] && (remade[a] == 2 || remade[b] == 2)) remake(a, 1), remake(b, 1);
  }

  // Every intact tet of those nodes once, listed first, then evaluated by
  // the vector loops (each tet the same bits as in a full pass).
  // (Their Gram matrices too: the next substep's viscosity starts from them.)
  SolidPass pass{s.corners.data(), s.intact.data(), s.rest_shape.data(), s.rest_volume.data(),
                 w.positions.data(), w.velocities.data(), nullptr, s.law.mu, s.law.lambda, s.law.eta,
                 true, false, s.law.eta > 0 ? Viscous::kFromVelocities : Viscous::kOff};
  if (s.law.eta > 0) pass.gram = s.gram.data();
  s.patch_tets.clear();
  for (uint32_t i : nodes)
    for (uint32_t k = offset[i]; k < offset[i + 1]; ++k) {
      const uint32_t t = node_tets[k] >> 2;
      if (!s.intact[t] || s.patch_slot[t] != SolidState::kNoSlot) continue;
      if (s.patch_tets.size() == s.patch_tets.capacity()) {  // too many: a full pass
        clear_marks(s);
        compute_solid_substep_forces(w);
        w.force_cache.mark_current();
        return;
      }
      s.patch_slot[t] = uint32_t(s.patch_tets.size());
      s.patch_tets.push_back(t);
    }
  s.patch_forces.resize(12 * s.patch_tets.size());
  solid_tets_forces(pass, s.patch_tets.data(), s.patch_tets.size(), s.patch_forces.data());

  // The sums, as accumulate makes them: in tet order within a chunk, the
  // chunks in order (each chunk whose node range holds the node adds its
  // sum, +0 when none of its tets has the node, as sum_chunks does).
  double* out = s.force.data();
  const double* forces = s.patch_forces.data();
  auto add_tets = [&](uint32_t from, uint32_t to, double f[3]) {
    for (uint32_t k = from; k < to; ++k) {
      const uint32_t t = node_tets[k] >> 2, c = node_tets[k] & 3;
      if (!s.intact[t]) continue;
      const double* g = forces + 12 * size_t(s.patch_slot[t]) + 3 * c;
      f[0] += g[0], f[1] += g[1], f[2] += g[2];
    }
  };
  for (uint32_t i : nodes) {
    double f[3] = {0, 0, 0};
    if (s.chunks.size() == 1) {
      add_tets(offset[i], offset[i + 1], f);
    } else {
      uint32_t k = offset[i];
      for (const SolidChunk& chunk : s.chunks) {
        if (i < chunk.first_node || i > chunk.last_node) continue;
        uint32_t end = k;
        while (end < offset[i + 1] && (node_tets[end] >> 2) < chunk.last_tet) ++end;
        double sum[3] = {0, 0, 0};
        add_tets(k, end, sum);
        f[0] += sum[0], f[1] += sum[1], f[2] += sum[2];
        k = end;
      }
    }
    out[3 * size_t(i)] = f[0], out[3 * size_t(i) + 1] = f[1], out[3 * size_t(i) + 2] = f[2];
  }
  // The residual springs on top, in list order.
  for (uint32_t e : s.residual) {
    const uint32_t a = mesh.springs[2 * e], b = mesh.springs[2 * e + 1];
    if (!alive[e] || (!remade[a] && !remade[b])) continue;
    const ResidualForce r = residual_force(mesh, s, w.positions.data(), e);
    if (remade[a]) {
      double* o = out + 3 * size_t(a);
      o[0] += r.scale * r.dx, o[1] += r.scale * r.dy, o[2] += r.scale * r.dz;
    }
    if (remade[b]) {
      double* o = out + 3 * size_t(b);
      o[0] -= r.scale * r.dx, o[1] -= r.scale * r.dy, o[2] -= r.scale * r.dz;
    }
  }

  clear_marks(s);
  w.force_cache.mark_current();
}

}  // namespace tofu
