// The immutable spring network shared by worlds (struct tofu_mesh).
#pragma once

#include <cstdint>
#include <vector>

#include "tofu/tofu.h"

struct tofu_mesh {
  std::vector<double> rest_positions;   // 3 * node_count
  std::vector<uint32_t> springs;        // 2 * spring_count, node indices, first < second
  std::vector<double> rest_lengths;     // spring_count
  std::vector<uint32_t> tets;           // 4 * tet_count, positively oriented
  std::vector<uint32_t> tet_springs;    // 6 * tet_count, edge order (01 02 03 12 13 23)
  std::vector<uint8_t> surface_flags;   // node_count, 1 = on a boundary face
  std::vector<double> mass_fraction;    // node_count, sums to 1: each node's share of the mass
  // The spring ends at each node (CSR): node i owns the slots
  // node_spring_slot[node_spring_offset[i] .. node_spring_offset[i+1]), a
  // slot being an index into `springs` (springs[slot] == i): the spring is
  // slot / 2, its other end springs[slot ^ 1], and slot & 1 says whether i
  // is the spring's second end.
  std::vector<uint32_t> node_spring_offset;
  std::vector<uint32_t> node_spring_slot;
  double volume = 0.0;                  // sum of tet volumes, m^3

  size_t node_count() const { return surface_flags.size(); }
  size_t spring_count() const { return rest_lengths.size(); }
  size_t tet_count() const { return tets.size() / 4; }
};

namespace tofu {

// Signed volume of the tet (a, b, c, d): positive when (b-a, c-a, d-a) is right-handed.
double tet_volume(const double* a, const double* b, const double* c, const double* d);

// Completes a mesh from nodes and positively oriented tets: the springs (one
// per distinct tet edge), tet_springs, surface flags (nodes of faces used by
// one tet), mass fractions (a quarter of each tet's volume to each node), the
// node->spring adjacency and the volume. Fails on a node with no spring.
tofu_status finish_tet_mesh(tofu_mesh& mesh);

// Completes a tet-less network: rest lengths, adjacency, masses by length.
tofu_status finish_spring_mesh(tofu_mesh& mesh);

}  // namespace tofu
