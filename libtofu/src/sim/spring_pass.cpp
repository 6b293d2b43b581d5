#include "sim/spring_pass.h"

#include <algorithm>
#include <cmath>

#include "sim/simd.h"

namespace tofu {
namespace {

// A spring shorter than this has no direction: the floor keeps the scale
// finite, and d = 0 then makes it push nowhere. Branch-free.
constexpr double kMinLength = 1e-200;

// The elastic energy is summed in four interleaved partial sums (spring e
// into sum e % 4), added up in a fixed order at the end: the AVX2 loop
// keeps them in one register, the scalar loop in an array, same bits.
constexpr size_t kLanes = 4;

struct Pass {
  const double* x;       // positions, 3 per node
  const uint32_t* ends;  // 2 per spring
  const double* rest;    // l0
  const double* limit2;  // (l_p l0)^2, with cutting
  uint8_t* alive;
  double k, half_k;
  double* force;         // 4 per spring
  size_t cut = 0;
  double elastic[kLanes] = {0, 0, 0, 0};
};

// One spring, in exactly the order of the AVX2 block below.
template <bool kCut, bool kEnergy, bool kForces>
inline void one_spring(Pass& p, size_t e) {
  const size_t a = 3 * size_t(p.ends[2 * e]), b = 3 * size_t(p.ends[2 * e + 1]);
  const double dx = p.x[b] - p.x[a], dy = p.x[b + 1] - p.x[a + 1], dz = p.x[b + 2] - p.x[a + 2];
  const double len2 = (dx * dx + dy * dy) + dz * dz;
  if (kCut) {
    const uint8_t keep = len2 <= p.limit2[e];
    p.cut += p.alive[e] & !keep;
    p.alive[e] &= keep;
  }
  const double len = std::sqrt(len2);
  const double stretch = len - p.rest[e];
  const double alive = double(p.alive[e]);
  if (kEnergy) p.elastic[e % kLanes] += p.alive[e] ? p.half_k * stretch * stretch : 0.0;
  if (kForces) {
    const double scale = p.k * alive * stretch / std::max(len, kMinLength);
    double* f = p.force + 4 * e;
    f[0] = scale * dx, f[1] = scale * dy, f[2] = scale * dz, f[3] = scale * 0.0;
  }
}

template <bool kCut, bool kEnergy, bool kForces>
void springs_scalar(Pass& p, size_t first, size_t last) {
  for (size_t e = first; e < last; ++e) one_spring<kCut, kEnergy, kForces>(p, e);
}

#if defined(TOFU_HAVE_AVX2_KERNEL)
// Four springs at a time, from `first` (a multiple of 4); returns where the
// scalar loop takes over.
template <bool kCut, bool kEnergy, bool kForces>
__attribute__((target("avx2"))) size_t springs_avx2(Pass& p, size_t first, size_t last) {
  const __m256d k = _mm256_set1_pd(p.k), half_k = _mm256_set1_pd(p.half_k), floor = _mm256_set1_pd(kMinLength);
  __m256d elastic = _mm256_loadu_pd(p.elastic);
  size_t e = first;
  for (; e + 4 <= last; e += 4) {
    __m256d d[4];
    const __m256d len2 = spring_vectors(p.x, p.ends, e, d);
    if (kCut) {  // eq 8: the rare cut is written byte by byte
      const int keep = _mm256_movemask_pd(_mm256_cmp_pd(len2, _mm256_loadu_pd(p.limit2 + e), _CMP_LE_OQ));
      for (int j = 0; j < 4; ++j) {
        if (keep >> j & 1) continue;
        p.cut += p.alive[e + j];
        p.alive[e + j] = 0;
      }
    }
    int packed_alive;
    __builtin_memcpy(&packed_alive, p.alive + e, 4);
    const __m256d alive = _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(packed_alive)));
    const __m256d len = _mm256_sqrt_pd(len2);
    const __m256d stretch = _mm256_sub_pd(len, _mm256_loadu_pd(p.rest + e));
    if (kEnergy) {
      const __m256d live = _mm256_cmp_pd(alive, _mm256_setzero_pd(), _CMP_NEQ_OQ);
      const __m256d energy = _mm256_mul_pd(_mm256_mul_pd(half_k, stretch), stretch);
      elastic = _mm256_add_pd(elastic, _mm256_and_pd(live, energy));
    }
    if (kForces) {
      alignas(32) double scale[4];
      _mm256_store_pd(scale, _mm256_div_pd(_mm256_mul_pd(_mm256_mul_pd(k, alive), stretch), _mm256_max_pd(len, floor)));
      double* f = p.force + 4 * e;  // broadcast from memory: the load ports are idle, the shuffle port is not
      _mm256_store_pd(f, _mm256_mul_pd(_mm256_broadcast_sd(scale + 0), d[0]));
      _mm256_store_pd(f + 4, _mm256_mul_pd(_mm256_broadcast_sd(scale + 1), d[1]));
      _mm256_store_pd(f + 8, _mm256_mul_pd(_mm256_broadcast_sd(scale + 2), d[2]));
      _mm256_store_pd(f + 12, _mm256_mul_pd(_mm256_broadcast_sd(scale + 3), d[3]));
    }
  }
  _mm256_storeu_pd(p.elastic, elastic);
  return e;
}
#endif

template <bool kCut, bool kEnergy, bool kForces>
void run(Pass& p, size_t count) {
  size_t done = 0;
#if defined(TOFU_HAVE_AVX2_KERNEL)
  if (use_avx2()) done = springs_avx2<kCut, kEnergy, kForces>(p, 0, count);
#endif
  springs_scalar<kCut, kEnergy, kForces>(p, done, count);
}

}  // namespace

SpringPassResult spring_pass(tofu_world& w, const SpringPassOptions& o) {
  const tofu_mesh& mesh = *w.mesh;
  Pass p{w.positions.data(), mesh.springs.data(), mesh.rest_lengths.data(), w.cut_length_squared.data(),
         w.spring_alive.data(), w.def.material.spring_k, 0.5 * w.def.material.spring_k, w.spring_force.data()};
  const size_t s = mesh.spring_count();
  const int mode = (o.cut ? 4 : 0) | (o.energy ? 2 : 0) | (o.forces ? 1 : 0);
  switch (mode) {
    case 1: run<false, false, true>(p, s); break;
    case 2: run<false, true, false>(p, s); break;
    case 3: run<false, true, true>(p, s); break;
    case 4: run<true, false, false>(p, s); break;
    case 5: run<true, false, true>(p, s); break;
    case 6: run<true, true, false>(p, s); break;
    case 7: run<true, true, true>(p, s); break;
    default: break;
  }
  w.spring_forces_ready = false;
  return {p.cut, (p.elastic[0] + p.elastic[1]) + (p.elastic[2] + p.elastic[3])};
}

void patch_spring_forces(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  Pass p{w.positions.data(), mesh.springs.data(), mesh.rest_lengths.data(), nullptr,
         w.spring_alive.data(), w.def.material.spring_k, 0.5 * w.def.material.spring_k, w.spring_force.data()};
  for (uint32_t i : w.moved_nodes)
    for (uint32_t j = mesh.node_spring_offset[i]; j < mesh.node_spring_offset[i + 1]; ++j)
      one_spring<false, false, true>(p, mesh.node_spring_slot[j] >> 1);
  w.moved_nodes.clear();
}

void build_spring_gather(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t n = mesh.node_count();
  w.gather_spring.resize(mesh.node_spring_slot.size());
  w.gather_split.resize(n);
  for (size_t i = 0; i < n; ++i) {
    uint32_t out = mesh.node_spring_offset[i];
    for (int second = 0; second < 2; ++second) {
      if (second) w.gather_split[i] = out;
      for (uint32_t j = mesh.node_spring_offset[i]; j < mesh.node_spring_offset[i + 1]; ++j)
        if ((mesh.node_spring_slot[j] & 1) == uint32_t(second)) w.gather_spring[out++] = mesh.node_spring_slot[j] >> 1;
    }
  }
  w.spring_force.assign(4 * mesh.spring_count(), 0.0);
  w.moved_nodes.reserve(n);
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
