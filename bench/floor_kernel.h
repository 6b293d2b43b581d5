// The floor of a tick: the least memory traffic one substep must make, run
// as a plain streaming kernel over arrays of the world's sizes. A tick
// benchmark's time divided by this floor (times its substeps) says how far
// the tick is from what the memory system allows (counter "x floor").
//
//   springs: each spring's two end positions read (through its index pair),
//            then each node's state (position, velocity) read and written once
//   tets:    each tet's four corner positions read (through its four indices),
//            then each node's state read and written once (the solid model)
//
// Doubles, as the world's state. Public C API only (the mesh's own indices).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tofu/tofu.h"

namespace tofu_bench {

// The clocks the floor is measured by: this thread's CPU time, or the wall clock.
double seconds_now(bool wall);

class FloorKernel {
 public:
  enum class Elements { springs, tets };
  FloorKernel(const tofu_mesh* mesh, Elements elements);

  // One pass over the arrays (one substep's least traffic).
  void pass();
  // Seconds one pass takes: the fastest of 5 batches of at least `batch_s`
  // each, by this thread's CPU time (wall == false) or the wall clock.
  double seconds_per_pass(bool wall, double batch_s = 0.02);
  // Bytes one pass moves at least (indices, gathered positions, node state).
  size_t bytes_per_pass() const;

 private:
  std::vector<uint32_t> index_;  // 2 per spring or 4 per tet
  size_t per_element_;
  std::vector<double> x_, v_;  // 3 per node each
  double sink_ = 0;
};

}  // namespace tofu_bench
