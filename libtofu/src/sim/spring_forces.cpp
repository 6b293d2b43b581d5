#include "sim/spring_forces.h"

#include <algorithm>
#include <cmath>

#include "sim/simd.h"

namespace tofu {
namespace {

// A spring shorter than this has no direction: the floor keeps the scale
// finite, and d = 0 then makes it push nowhere. Branch-free.
constexpr double kMinLength = 1e-200;

struct SpringPass {
  const double* x;        // positions, 3 per node
  const uint32_t* ends;   // 2 per spring
  const double* rest;     // l0
  const uint8_t* alive;
  double k;
  double* force;          // 3 per node: the sums
};

inline void add_spring(double* force, const uint32_t* ends, size_t e, double fx, double fy, double fz) {
  double* fa = force + 3 * size_t(ends[2 * e]);
  double* fb = force + 3 * size_t(ends[2 * e + 1]);
  fa[0] += fx, fa[1] += fy, fa[2] += fz;
  fb[0] -= fx, fb[1] -= fy, fb[2] -= fz;
}

void springs_scalar(const SpringPass& p, size_t first, size_t last) {
  for (size_t e = first; e < last; ++e) {
    const size_t a = 3 * size_t(p.ends[2 * e]), b = 3 * size_t(p.ends[2 * e + 1]);
    const double dx = p.x[b] - p.x[a], dy = p.x[b + 1] - p.x[a + 1], dz = p.x[b + 2] - p.x[a + 2];
    const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double scale = p.k * double(p.alive[e]) * (len - p.rest[e]) / std::max(len, kMinLength);
    add_spring(p.force, p.ends, e, scale * dx, scale * dy, scale * dz);
  }
}

#if defined(TOFU_HAVE_AVX2_KERNEL)
// Four springs at a time: sqrt and the division run four-wide, the sums
// into the nodes one spring at a time in order.
__attribute__((target("avx2"))) size_t springs_avx2(const SpringPass& p, size_t count) {
  const __m256d k = _mm256_set1_pd(p.k), floor = _mm256_set1_pd(kMinLength);
  size_t e = 0;
  for (; e + 4 <= count; e += 4) {
    __m256d d[4];
    const __m256d len = _mm256_sqrt_pd(spring_vectors(p.x, p.ends, e, d));
    int packed_alive;
    __builtin_memcpy(&packed_alive, p.alive + e, 4);
    const __m256d alive = _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(packed_alive)));
    const __m256d stretch = _mm256_sub_pd(len, _mm256_loadu_pd(p.rest + e));
    const __m256d scale = _mm256_div_pd(_mm256_mul_pd(_mm256_mul_pd(k, alive), stretch), _mm256_max_pd(len, floor));
    alignas(32) double f[4][4];
    _mm256_store_pd(f[0], _mm256_mul_pd(_mm256_permute4x64_pd(scale, 0x00), d[0]));
    _mm256_store_pd(f[1], _mm256_mul_pd(_mm256_permute4x64_pd(scale, 0x55), d[1]));
    _mm256_store_pd(f[2], _mm256_mul_pd(_mm256_permute4x64_pd(scale, 0xAA), d[2]));
    _mm256_store_pd(f[3], _mm256_mul_pd(_mm256_permute4x64_pd(scale, 0xFF), d[3]));
    for (int j = 0; j < 4; ++j) add_spring(p.force, p.ends, e + j, f[j][0], f[j][1], f[j][2]);
  }
  return e;
}
#endif

}  // namespace

void compute_spring_forces(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const double* g = w.def.gravity;
  for (size_t i = 0, n = w.masses.size(); i < n; ++i) {
    const double m = w.masses[i];
    w.forces[3 * i] = m * g[0], w.forces[3 * i + 1] = m * g[1], w.forces[3 * i + 2] = m * g[2];
  }
  const SpringPass pass{w.positions.data(), mesh.springs.data(), mesh.rest_lengths.data(),
                        w.spring_alive.data(), w.def.material.spring_k, w.forces.data()};
  const size_t count = mesh.spring_count();
  size_t done = 0;
#if defined(TOFU_HAVE_AVX2_KERNEL)
  if (use_avx2()) done = springs_avx2(pass, count);
#endif
  springs_scalar(pass, done, count);
}

Eigen::Vector3d spring_force_at(const tofu_world& w, uint32_t node) {
  const tofu_mesh& mesh = *w.mesh;
  const double* x = w.positions.data();
  const double k = w.def.material.spring_k;
  const Eigen::Vector3d xi(x[3 * node], x[3 * node + 1], x[3 * node + 2]);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (uint32_t j = mesh.node_spring_offset[node]; j < mesh.node_spring_offset[node + 1]; ++j) {
    const uint32_t slot = mesh.node_spring_slot[j];
    if (!w.spring_alive[slot >> 1]) continue;
    const uint32_t other = mesh.springs[slot ^ 1];
    const Eigen::Vector3d d = Eigen::Vector3d(x[3 * other], x[3 * other + 1], x[3 * other + 2]) - xi;
    const double len = d.norm();
    if (len == 0) continue;
    f += k * (len - mesh.rest_lengths[slot >> 1]) / len * d;
  }
  return f;
}

}  // namespace tofu
