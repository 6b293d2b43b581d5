// The visible surface of a world (paper section 2.5, figure 6): per tet,
// the pieces are the groups of its nodes still joined by uncut edges; a cut
// edge leaves on each side a stub of length l0/2. tofu_world_surface (in
// visible_surface.cpp) turns that into a triangle list of outer faces (tet
// faces on the mesh boundary) and fracture faces.
#pragma once

#include <cstdint>
#include <vector>

#include "tofu/tofu.h"

namespace tofu {

// Buffers owned by the world (tofu_world::visible_surface), made at the first
// tofu_world_surface call with room for the worst case, so later calls never
// allocate.
struct VisibleSurface {
  std::vector<uint8_t> boundary_faces;  // per tet: bit f set = face f is on the mesh boundary
  std::vector<double> vertices;         // 3 * vertex_count
  std::vector<uint32_t> triangles;      // 3 * triangle_count
  std::vector<uint8_t> flags;           // TOFU_SURFACE_OUTER / TOFU_SURFACE_FRACTURE
  std::vector<uint32_t> triangle_tets;  // tet of each triangle
  size_t outer_count = 0, fracture_count = 0;

  size_t memory_bytes() const {
    return boundary_faces.capacity() + vertices.capacity() * sizeof(double) +
           triangles.capacity() * sizeof(uint32_t) + flags.capacity() +
           triangle_tets.capacity() * sizeof(uint32_t);
  }
};

}  // namespace tofu
