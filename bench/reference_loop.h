// The plain reference loop of docs/performance.md: eqs 2-5 and 8 of the paper written
// the obvious way, to measure libtofu against on the same mesh in the same
// process. Array of structs per node and per spring, one loop over springs
// accumulating eq 5, one loop over nodes applying the exponential update
// (eqs 3-4) with exp/expm1 evaluated in the loop, and the cut check of eq 8
// in its own loop. No tool, no ground: gravity and cutting only (what
// tofu_bench::kReferenceFeatures asks of libtofu).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tofu/tofu.h"

namespace tofu_bench {

class ReferenceLoop {
 public:
  // Copies the mesh (rest positions, springs, rest lengths) and the world's
  // masses and damping c_i (eq 2), tau, substeps, k, l_p and gravity.
  ReferenceLoop(const tofu_mesh* mesh, const tofu_world* world);

  void step();  // one tick of tau: `substeps` substeps, then the cut check

  size_t node_count() const { return nodes_.size(); }
  size_t spring_count() const { return springs_.size(); }
  size_t alive_count() const;
  // Largest |x_ref - x_world| over all coordinates, m.
  double max_position_difference(const double* world_positions) const;

 private:
  struct Node {
    double x[3], v[3];
    double m, c;
    double f[3];
  };
  struct Spring {
    uint32_t a, b;
    double l0;
    bool alive;
  };
  std::vector<Node> nodes_;
  std::vector<Spring> springs_;
  double h_ = 0, k_ = 0, lp_ = 0, g_[3] = {0, 0, 0};
  uint32_t substeps_ = 1;
};

}  // namespace tofu_bench
