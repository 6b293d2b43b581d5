// Bubble-mesh relaxation (Shimada and Gossard 1995) along the network's
// edges: the surface nodes slide on the surface first, then the inner nodes
// move in 3D, each toward its edges' ideal lengths. Moves are overdamped and
// capped; a move that would push any incident tet below the quality
// threshold (or an inner node out of the shape) is halved, then dropped, so
// relaxation never creates an inverted tet.
#include <algorithm>
#include <cmath>

#include "mesh/mesh_build.h"

namespace tofu {
namespace meshing {
namespace {

// Interbubble force of a bubble pair at w = distance / ideal distance:
// repulsive below 1, attractive up to 1.5, zero beyond.
double bubble_force(double w) {
  if (w >= 1.5) return 0.0;
  return 1.25 * w * w * w - 2.375 * w * w + 1.125;
}

double tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

struct Neighbour {
  uint32_t node;
  double ideal_length;
};

}  // namespace

void relax_bubble_mesh(const Shape& shape, const LatticeParams& params, uint32_t iterations,
                       LatticeMesh& mesh) {
  if (iterations == 0) return;
  const size_t node_count = mesh.positions.size();
  std::vector<Vec3>& x = mesh.positions;
  const double spacing = params.spacing;
  const double lattice_unit = spacing / std::sqrt(2.0);
  const double min_volume = std::max(params.min_tet_quality, 1e-9) * ideal_tet_volume(spacing);
  const double max_step = 0.05 * spacing;
  // Nodes already in balance (the regular lattice inside) are not moved.
  const double negligible_move2 = 1e-14 * spacing * spacing;
  // Move per unit force: about a fifth of the spacing, well inside the
  // stable range of this Gauss-Seidel sweep (about twelve neighbours).
  const double gain = 0.2 * spacing;
  // Inner nodes keep this far inside the surface (unless already closer).
  const double inner_margin = 0.5 * params.snap_distance;

  // Node -> neighbours (CSR) with each edge's ideal length from its lattice
  // vector: spacing for nearest neighbours, spacing * sqrt 2 for diagonals.
  // Counting sort by first node, then each short list sorted and deduplicated.
  std::vector<uint32_t> neighbour_offset(node_count + 1, 0);
  for (const Tet& t : mesh.tets)
    for (uint32_t n : t) neighbour_offset[n + 1] += 3;
  for (size_t n = 0; n < node_count; ++n) neighbour_offset[n + 1] += neighbour_offset[n];
  std::vector<uint32_t> others(neighbour_offset.back());
  {
    std::vector<uint32_t> cursor(neighbour_offset.begin(), neighbour_offset.end() - 1);
    for (const Tet& t : mesh.tets)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
          if (a != b) others[cursor[t[a]]++] = t[b];
  }
  std::vector<Neighbour> neighbours;
  neighbours.reserve(others.size() / 2);
  for (size_t n = 0; n < node_count; ++n) {
    const auto first = others.begin() + neighbour_offset[n], last = others.begin() + neighbour_offset[n + 1];
    std::sort(first, last);
    neighbour_offset[n] = static_cast<uint32_t>(neighbours.size());
    for (auto it = first; it != last; ++it) {
      if (it != first && *it == *(it - 1)) continue;
      const auto& a = mesh.ijk[n];
      const auto& b = mesh.ijk[*it];
      const int d2 = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
      neighbours.push_back({*it, lattice_unit * std::sqrt(double(d2))});
    }
  }
  neighbour_offset[node_count] = static_cast<uint32_t>(neighbours.size());
  std::vector<uint32_t>().swap(others);

  // Node -> incident tets (CSR), for the quality check of a move.
  std::vector<uint32_t> tet_offset(node_count + 1, 0);
  for (const Tet& t : mesh.tets)
    for (uint32_t n : t) ++tet_offset[n + 1];
  for (size_t n = 0; n < node_count; ++n) tet_offset[n + 1] += tet_offset[n];
  std::vector<uint32_t> node_tets(tet_offset.back());
  {
    std::vector<uint32_t> cursor(tet_offset.begin(), tet_offset.end() - 1);
    for (size_t t = 0; t < mesh.tets.size(); ++t)
      for (uint32_t n : mesh.tets[t]) node_tets[cursor[n]++] = static_cast<uint32_t>(t);
  }

  auto move_keeps_tets = [&](uint32_t node, const Vec3& candidate) {
    for (uint32_t k = tet_offset[node]; k < tet_offset[node + 1]; ++k) {
      const Tet& t = mesh.tets[node_tets[k]];
      const Vec3* p[4];
      for (int c = 0; c < 4; ++c) p[c] = t[c] == node ? &candidate : &x[t[c]];
      if (!(tet_volume(*p[0], *p[1], *p[2], *p[3]) > min_volume)) return false;
    }
    return true;
  };

  auto capped_move = [&](uint32_t node, bool surface_only, const std::vector<uint8_t>& is_surface) {
    Vec3 force = Vec3::Zero();
    for (uint32_t k = neighbour_offset[node]; k < neighbour_offset[node + 1]; ++k) {
      const Neighbour& nb = neighbours[k];
      if (surface_only && !is_surface[nb.node]) continue;
      const Vec3 d = x[node] - x[nb.node];
      const double r = d.norm();
      if (r > 0) force += d * (bubble_force(r / nb.ideal_length) / r);
    }
    Vec3 move = gain * force;
    const double length = move.norm();
    if (length > max_step) move *= max_step / length;
    return move;
  };

  // Surface nodes on the shape slide; boundary nodes not on it (where a
  // flattened tet was dropped) stay; every other node is inner.
  const std::vector<uint8_t> boundary = boundary_node_flags(mesh.tets[0].data(), mesh.tets.size(), node_count);

  // Phase 1: surface nodes, pushed only by their surface neighbours.
  for (uint32_t it = 0; it < iterations; ++it)
    for (uint32_t n = 0; n < node_count; ++n) {
      if (!boundary[n] || !mesh.on_shape[n]) continue;
      Vec3 move = capped_move(n, true, boundary);
      if (move.squaredNorm() < negligible_move2) continue;
      for (int attempt = 0; attempt < 3; ++attempt, move *= 0.5) {
        const Vec3 candidate = shape.slide(x[n], move);
        if (move_keeps_tets(n, candidate)) {
          x[n] = candidate;
          break;
        }
      }
    }

  // Phase 2: inner nodes, free in 3D but inside the shape. depth_bound is an
  // upper bound of each node's signed distance (sd is 1-Lipschitz), so the
  // exact distance is only computed near the surface.
  std::vector<double> sd_bound(node_count, 0.0);
  for (size_t n = 0; n < node_count; ++n)
    if (!boundary[n]) sd_bound[n] = shape.signed_distance(x[n]);
  for (uint32_t it = 0; it < iterations; ++it)
    for (uint32_t n = 0; n < node_count; ++n) {
      if (boundary[n]) continue;
      Vec3 move = capped_move(n, false, boundary);
      if (move.squaredNorm() < negligible_move2) continue;
      for (int attempt = 0; attempt < 3; ++attempt, move *= 0.5) {
        const Vec3 candidate = x[n] + move;
        double sd = sd_bound[n] + move.norm();
        if (sd > -inner_margin) {
          sd = shape.signed_distance(candidate);
          if (!(sd < 0) || (sd > -inner_margin && sd > sd_bound[n])) continue;
        }
        if (move_keeps_tets(n, candidate)) {
          x[n] = candidate;
          sd_bound[n] = sd;
          break;
        }
      }
    }
}

}  // namespace meshing
}  // namespace tofu
