#include "floor_kernel.h"

#include <time.h>

#include <algorithm>
#include <chrono>

#include "scenes.h"

namespace tofu_bench {

namespace {
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

double seconds_now(bool wall) { return wall ? wall_seconds() : thread_cpu_seconds(); }

FloorKernel::FloorKernel(const tofu_mesh* mesh, Elements elements) {
  const tofu_mesh_info mi = info(mesh);
  const bool tets = elements == Elements::tets;
  per_element_ = tets ? 4 : 2;
  const uint32_t* idx = tets ? tofu_mesh_tets(mesh) : tofu_mesh_springs(mesh);
  const size_t count = tets ? mi.tet_count : mi.spring_count;
  index_.assign(idx, idx + per_element_ * count);
  const double* rest = tofu_mesh_rest_positions(mesh);
  x_.assign(rest, rest + 3 * mi.node_count);
  v_.assign(3 * mi.node_count, 0.0);
}

void FloorKernel::pass() {
  // The element pass: every corner's position is read; the sum keeps the
  // loads from being optimised away and feeds the node pass.
  const double* x = x_.data();
  const uint32_t* idx = index_.data();
  const size_t n_idx = index_.size();
  // Four sums, so the adds' latency does not bound the loop instead of memory.
  double s4[4] = {0, 0, 0, 0};
  size_t i = 0;
  for (; i + 4 <= n_idx; i += 4)
    for (size_t j = 0; j < 4; ++j) {
      const double* p = x + 3 * size_t(idx[i + j]);
      s4[j] += p[0] + p[1] + p[2];
    }
  for (; i < n_idx; ++i) {
    const double* p = x + 3 * size_t(idx[i]);
    s4[0] += p[0] + p[1] + p[2];
  }
  const double s = (s4[0] + s4[1]) + (s4[2] + s4[3]);
  // The node pass: each node's position and velocity read and written once.
  const double k = 1e-30 * s;
  double* v = v_.data();
  double* xw = x_.data();
  const size_t n = x_.size();
  for (i = 0; i < n; ++i) {
    v[i] += k;
    xw[i] += 1e-30 * v[i];
  }
  sink_ += s;
}

double FloorKernel::seconds_per_pass(bool wall, double batch_s) {
  double (*clock)() = wall ? wall_seconds : thread_cpu_seconds;
  pass();  // warm: the tick runs warm too
  double best = 1e30;
  for (int b = 0; b < 5; ++b) {
    const double t0 = clock();
    int passes = 0;
    double t = t0;
    while (passes < 3 || t - t0 < batch_s) {
      pass();
      ++passes;
      t = clock();
    }
    best = std::min(best, (t - t0) / passes);
  }
  return best;
}

size_t FloorKernel::bytes_per_pass() const {
  // Indices, the gathered positions (24 B a corner), node state read + written.
  return index_.size() * (sizeof(uint32_t) + 3 * sizeof(double)) + 2 * 2 * x_.size() * sizeof(double);
}

}  // namespace tofu_bench
