// Packs of doubles with the arithmetic of the element law (sim/solid_law.h)
// and the loads the element pass needs (sim/solid_pass_wide.h): Wide4 for
// the unit compiled with -mavx2 (solid_avx2.cpp), Wide8 for the unit
// compiled with -mavx512f (solid_avx512.cpp). The law then runs on four or
// eight tets at once and gives the same bits as the scalar double instance:
// the same IEEE operations in the same order, no fused multiply-add.
#pragma once

#if defined(__AVX2__)
#include <immintrin.h>

namespace tofu {
namespace {

struct Wide4 {
  static constexpr int kLanes = 4;
  __m256d v;
  Wide4() = default;
  explicit Wide4(double s) : v(_mm256_set1_pd(s)) {}
  Wide4(__m256d x) : v(x) {}  // NOLINT: a register is a pack
  static Wide4 load(const double* p) { return _mm256_loadu_pd(p); }
  void store(double* p) const { _mm256_storeu_pd(p, v); }
};
inline Wide4 operator+(Wide4 a, Wide4 b) { return _mm256_add_pd(a.v, b.v); }
inline Wide4 operator-(Wide4 a, Wide4 b) { return _mm256_sub_pd(a.v, b.v); }
inline Wide4 operator*(Wide4 a, Wide4 b) { return _mm256_mul_pd(a.v, b.v); }

// The (x, y, z) of four points (at[j] -> lane j) into three packs: one
// masked load each (gathers are slow on CPUs with the GDS microcode fix),
// then a 4x4 transpose.
inline void load_points(const double* const at[4], Wide4 out[3]) {
  const __m256i xyz = _mm256_setr_epi64x(-1, -1, -1, 0);
  __m256d r[4];
  for (int j = 0; j < 4; ++j) r[j] = _mm256_maskload_pd(at[j], xyz);
  const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]), t1 = _mm256_unpackhi_pd(r[0], r[1]);
  const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]), t3 = _mm256_unpackhi_pd(r[2], r[3]);
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
}

// Entry k of a per-tet table stored by blocks of four tets (entry k of
// tet t at [block_size (t / 4) + 4 k + t % 4]), for the tets of the block
// at `block`.
inline Wide4 load_blocked(const double* block, int k) { return _mm256_loadu_pd(block + 4 * k); }

}  // namespace
}  // namespace tofu
#endif  // __AVX2__

#if defined(__AVX512F__)
namespace tofu {
namespace {

struct Wide8 {
  static constexpr int kLanes = 8;
  __m512d v;
  Wide8() = default;
  explicit Wide8(double s) : v(_mm512_set1_pd(s)) {}
  Wide8(__m512d x) : v(x) {}  // NOLINT: a register is a pack
  static Wide8 load(const double* p) { return _mm512_loadu_pd(p); }
  void store(double* p) const { _mm512_storeu_pd(p, v); }
};
inline Wide8 operator+(Wide8 a, Wide8 b) { return _mm512_add_pd(a.v, b.v); }
inline Wide8 operator-(Wide8 a, Wide8 b) { return _mm512_sub_pd(a.v, b.v); }
inline Wide8 operator*(Wide8 a, Wide8 b) { return _mm512_mul_pd(a.v, b.v); }

inline Wide8 join(Wide4 low, Wide4 high) { return _mm512_insertf64x4(_mm512_zextpd256_pd512(low.v), high.v, 1); }

// Eight points as two transposes of four.
inline void load_points(const double* const at[8], Wide8 out[3]) {
  Wide4 low[3], high[3];
  load_points(at, low);
  load_points(at + 4, high);
  for (int i = 0; i < 3; ++i) out[i] = join(low[i], high[i]);
}

// Two blocks of four tets (load_blocked's layout) side by side.
inline Wide8 load_blocked8(const double* block, size_t block_size, int k) {
  return join(load_blocked(block, k), load_blocked(block + block_size, k));
}

}  // namespace
}  // namespace tofu
#endif  // __AVX512F__
