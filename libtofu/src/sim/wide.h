// The number types the laws are written over (sim/solid_law.h,
// sim/spring_law.h) and the passes that run them: double, one lane, in
// every unit; Wide4, four doubles in an AVX2 register, only in the units
// compiled with -mavx2 (solid_avx2.cpp, spring_pass_avx2.cpp,
// integrate_exponential_avx2.cpp); Wide8, eight doubles in an AVX-512
// register, only in the unit compiled with -mavx512f (solid_avx512.cpp,
// the solid model's element pass, sim/solid_pass_wide.h). Every operation is the same IEEE
// operation lane by lane, so a law or a pass gives the same bits on either.
// The compiler fuses nothing (-ffp-contract=off); a law that wants a fused
// multiply-add says so with mul_add (one rounding: std::fma, correctly
// rounded in every libm, or the vector fmadd, so the same bits again).
//
// Pack<T> holds what a pass over records needs besides the arithmetic:
// loads, a compare, a mask, and the pieces across a row. A row is one
// point's or one spring's (x, y, z): three doubles (Triple) for double, a
// register (x, y, z, 0) for Wide4.
//
// Internal linkage: no function compiled for one instruction set can stand
// in for another's at link time.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace tofu {
namespace {

struct Triple {
  double x, y, z;
};
inline Triple operator+(Triple a, Triple b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Triple operator-(Triple a, Triple b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }

inline double sqrt_of(double x) { return std::sqrt(x); }
// x > floor ? x : floor, as the vector max is, so a NaN goes the same way.
inline double max_of(double x, double floor) { return x > floor ? x : floor; }
// a b + c and c - a b, each rounded once.
inline double mul_add(double a, double b, double c) { return std::fma(a, b, c); }
inline double neg_mul_add(double a, double b, double c) { return std::fma(-a, b, c); }

template <class T>
struct Pack;

template <>
struct Pack<double> {
  using Row = Triple;
  static constexpr size_t lanes = 1;
  static double load(const double* p) { return *p; }
  static void store(double* p, double v) { *p = v; }
  static double load_flags(const uint8_t* p) { return double(*p); }  // bytes 0 or 1
  static Row load_point(const double* p) { return {p[0], p[1], p[2]}; }
  static Row load_record(const double* p) { return {p[0], p[1], p[2]}; }  // (x, y, z, 0)
  static Row row(double x, double y, double z) { return {x, y, z}; }
  static void store_record(double* out, Row r) { out[0] = r.x, out[1] = r.y, out[2] = r.z; }
  // Bit j set where lane j has a <= b (false for a NaN).
  static unsigned less_equal(double a, double b) { return a <= b; }
  // x where the flag is not 0, else +0.
  static double unless_zero(double flag, double x) { return flag != 0 ? x : 0.0; }
  // Lane j: (x_j^2 + y_j^2) + z_j^2 of row j.
  static double squared_norms(const Row r[1]) { return (r[0].x * r[0].x + r[0].y * r[0].y) + r[0].z * r[0].z; }
  // Records 4j .. 4j + 3 of out: lane j of s times row j, (s x, s y, s z, s 0).
  static void store_scaled_rows(double* out, double s, const Row r[1]) {
    out[0] = s * r[0].x, out[1] = s * r[0].y, out[2] = s * r[0].z, out[3] = s * 0.0;
  }
};

#if defined(__AVX2__)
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
inline Wide4 operator/(Wide4 a, Wide4 b) { return _mm256_div_pd(a.v, b.v); }
inline Wide4 sqrt_of(Wide4 x) { return _mm256_sqrt_pd(x.v); }
inline Wide4 max_of(Wide4 x, Wide4 floor) { return _mm256_max_pd(x.v, floor.v); }
#if defined(__FMA__)  // the units built with -mfma (solid_avx2.cpp), run only where the CPU has it
inline Wide4 mul_add(Wide4 a, Wide4 b, Wide4 c) { return _mm256_fmadd_pd(a.v, b.v, c.v); }
inline Wide4 neg_mul_add(Wide4 a, Wide4 b, Wide4 c) { return _mm256_fnmadd_pd(a.v, b.v, c.v); }
#endif

template <>
struct Pack<Wide4> {
  using Row = Wide4;  // (x, y, z, 0)
  static constexpr size_t lanes = 4;
  static Wide4 load(const double* p) { return _mm256_loadu_pd(p); }
  static void store(double* p, Wide4 v) { _mm256_storeu_pd(p, v.v); }
  static Wide4 load_flags(const uint8_t* p) {
    int packed;
    __builtin_memcpy(&packed, p, 4);
    return _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(packed)));
  }
  // One masked load (gathers are slow on CPUs with the GDS microcode fix).
  static Row load_point(const double* p) { return _mm256_maskload_pd(p, _mm256_setr_epi64x(-1, -1, -1, 0)); }
  static Row load_record(const double* p) { return _mm256_load_pd(p); }  // 32-byte aligned
  static Row row(double x, double y, double z) { return _mm256_setr_pd(x, y, z, 0.0); }
  static void store_record(double* out, Row r) { _mm256_store_pd(out, r.v); }  // 32-byte aligned
  static unsigned less_equal(Wide4 a, Wide4 b) {
    return unsigned(_mm256_movemask_pd(_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)));
  }
  static Wide4 unless_zero(Wide4 flag, Wide4 x) {
    return _mm256_and_pd(_mm256_cmp_pd(flag.v, _mm256_setzero_pd(), _CMP_NEQ_OQ), x.v);
  }
  // The squares added pairwise across the rows: (x^2 + y^2) + (z^2 + 0).
  static Wide4 squared_norms(const Row r[4]) {
    __m256d sq[4];
    for (int j = 0; j < 4; ++j) sq[j] = _mm256_mul_pd(r[j].v, r[j].v);
    const __m256d t01 = _mm256_hadd_pd(sq[0], sq[1]), t23 = _mm256_hadd_pd(sq[2], sq[3]);
    return _mm256_add_pd(_mm256_permute2f128_pd(t01, t23, 0x20), _mm256_permute2f128_pd(t01, t23, 0x31));
  }
  // Each lane of s across its register (in-lane duplicates, then one
  // cross-lane permute each), times its row; aligned stores.
  static void store_scaled_rows(double* out, Wide4 s, const Row r[4]) {
    const __m256d low = _mm256_permute2f128_pd(s.v, s.v, 0x00), high = _mm256_permute2f128_pd(s.v, s.v, 0x11);
    _mm256_store_pd(out, _mm256_mul_pd(_mm256_permute_pd(low, 0x0), r[0].v));
    _mm256_store_pd(out + 4, _mm256_mul_pd(_mm256_permute_pd(low, 0xF), r[1].v));
    _mm256_store_pd(out + 8, _mm256_mul_pd(_mm256_permute_pd(high, 0x0), r[2].v));
    _mm256_store_pd(out + 12, _mm256_mul_pd(_mm256_permute_pd(high, 0xF), r[3].v));
  }
  // Four rows as the twelve doubles of four points one after the other:
  // (x0 y0 z0 x1) (y1 z1 x2 y2) (z2 x3 y3 z3).
  static void rows_to_points(const Row r[4], Wide4 out[3]) {
    out[0] = _mm256_blend_pd(r[0].v, _mm256_permute4x64_pd(r[1].v, 0x00), 0x8);
    out[1] = _mm256_blend_pd(_mm256_permute4x64_pd(r[1].v, 0x99), _mm256_permute4x64_pd(r[2].v, 0x44), 0xC);
    out[2] = _mm256_blend_pd(_mm256_permute4x64_pd(r[2].v, 0xAA), _mm256_permute4x64_pd(r[3].v, 0x90), 0xE);
  }
  // Four per-point numbers (c0 c1 c2 c3) laid over those twelve doubles:
  // (c0 c0 c0 c1) (c1 c1 c2 c2) (c2 c3 c3 c3).
  static void spread_over_points(Wide4 c, Wide4 out[3]) {
    out[0] = _mm256_permute4x64_pd(c.v, 0x40);
    out[1] = _mm256_permute4x64_pd(c.v, 0xA5);
    out[2] = _mm256_permute4x64_pd(c.v, 0xFE);
  }
};

// The pairs (a_j, b_j) of lanes j = 0, 2, ... (interleave_low) and
// j = 1, 3, ... (interleave_high), as the vector unpacks give them: lane j's
// pair starts at pair_slot(j, lanes) of the two stored one after the other.
inline Wide4 interleave_low(Wide4 a, Wide4 b) { return _mm256_unpacklo_pd(a.v, b.v); }
inline Wide4 interleave_high(Wide4 a, Wide4 b) { return _mm256_unpackhi_pd(a.v, b.v); }
constexpr int pair_slot(int j, int lanes) { return (j % 2) * lanes + 2 * (j / 2); }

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
#endif  // __AVX2__

}  // namespace
}  // namespace tofu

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
inline Wide8 operator/(Wide8 a, Wide8 b) { return _mm512_div_pd(a.v, b.v); }
inline Wide8 mul_add(Wide8 a, Wide8 b, Wide8 c) { return _mm512_fmadd_pd(a.v, b.v, c.v); }
inline Wide8 neg_mul_add(Wide8 a, Wide8 b, Wide8 c) { return _mm512_fnmadd_pd(a.v, b.v, c.v); }
inline Wide8 interleave_low(Wide8 a, Wide8 b) { return _mm512_unpacklo_pd(a.v, b.v); }
inline Wide8 interleave_high(Wide8 a, Wide8 b) { return _mm512_unpackhi_pd(a.v, b.v); }

inline Wide8 join(Wide4 low, Wide4 high) { return _mm512_insertf64x4(_mm512_zextpd256_pd512(low.v), high.v, 1); }

// Eight points as two transposes of four.
inline void load_points(const double* const at[8], Wide8 out[3]) {
  Wide4 low[3], high[3];
  load_points(at, low);
  load_points(at + 4, high);
  for (int i = 0; i < 3; ++i) out[i] = join(low[i], high[i]);
}

// Corner c's (x, y, z) of eight tets (n: their 32 corners, four a tet, as
// where each point's coordinates start) by three gathers, the eight indices
// picked out of the 32 by one permute. Faster than eight masked loads and
// their transposes (docs/performance.md), but only where gathers run at full
// speed (gathers_fast, sim/solid.h).
inline void gather_corner(const double* base, const uint32_t* n, int c, Wide8 out[3]) {
  const __m512i low = _mm512_loadu_si512(n), high = _mm512_loadu_si512(n + 16);
  const __m512i pick = _mm512_add_epi32(_mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 0, 0, 0, 0, 0, 0, 0, 0),
                                        _mm512_set1_epi32(c));
  const __m256i at = _mm512_castsi512_si256(_mm512_permutex2var_epi32(low, pick, high));
  for (int i = 0; i < 3; ++i) out[i] = _mm512_i32gather_pd(at, base + i, 8);
}

}  // namespace
}  // namespace tofu
#endif  // __AVX512F__
