// The solid model's element law (sim/solid.h), written once over a number
// type T: double for one tet at a time (solid.cpp), or a pack of four or
// eight doubles for as many tets at once (sim/solid_pass_wide.h, sim/wide.h).
// Every instance does the same IEEE operations in the same order, its
// multiply-adds fused where the law says so (mul_add, sim/wide.h: one
// rounding in every instance), so they give the same bits by construction.
//
// Internal linkage: no instance compiled for one instruction set can stand
// in for another's at link time.
#pragma once

#include "sim/solid.h"
#include "sim/wide.h"

namespace tofu {
namespace {

// a0 b0 + a1 b1 + a2 b2, the products summed into with fused multiply-adds.
template <class T>
inline T dot3(T a0, T b0, T a1, T b1, T a2, T b2) {
  return mul_add(a2, b2, mul_add(a1, b1, a0 * b0));
}

template <class T>
struct TetLaw {
  T mu, lambda, eta;
  T eta_over_h;  // eta / the substep: the viscosity from the edges' Gram matrices (kFromGram)
};

// What the law keeps of a tet's rest shape D_m (columns: its edges from
// node 0): M = B B^T with B = D_m^-1 (symmetric: M00 M01 M02 M11 M12 M22),
// then det B = 1 / det D_m.
constexpr int kRestEntries = 7;

// The forces f[c][i] of one tet (or pack) on its nodes c = 0..3 from their
// positions x[c][i] and velocities v[c][i] (read with kFromVelocities), its
// rest entries R and rest volume V; returns the elastic energy (with
// `energy_wanted`; else zero: the substeps need only the forces). With
// kFromGram `gram` holds the Gram matrix of the last pass; with kFromGram or
// `gram_wanted` the law leaves this pass's there.
//
// With F = D_s B, the first Piola stress of the law (solid.h),
//   P = mu F + p cof F + F S,  p = lambda (J - 1) - mu,
//   S = eta B^T G B,  G = D_s^T D_v + D_v^T D_s   (2 eta times the Green strain rate;
//                     kFromGram: G h = Q - Q_last, Q = D_s^T D_s, sim/solid.h),
// gives the nodal forces H = -V P B^T (column j: node j + 1; node 0 the
// negative sum), which reduce without forming F, since
// cof F B^T = det B cof D_s and V det B = 1/6:
//   H = -V D_s (mu M + eta M G M) - p/6 cof D_s.
// (About a fifth fewer operations than through F and P, and three fewer
// numbers a tet to load.)
// Always inlined: the pass and the patch's list (sim/solid_pass_wide.h) both
// call it, and a call out of the pass's loop costs it its registers.
template <class T>
[[gnu::always_inline]] inline T tet_law(const T x[4][3], const T v[4][3], const T R[kRestEntries], T V, const TetLaw<T>& law, bool elastic,
          bool energy_wanted, Viscous viscous, bool gram_wanted, T gram[kGramEntries], T f[4][3]) {
  const T zero = T(0.0), one = T(1.0), half = T(0.5), three = T(3.0), sixth = T(1.0 / 6.0);
  T d[3][3];  // d[k][i]: edge k (node k+1 - node 0), component i: column k of D_s
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) d[k][i] = x[k + 1][i] - x[0][i];
  // M in full, from its six entries.
  const T M[3][3] = {{R[0], R[1], R[2]}, {R[1], R[3], R[4]}, {R[2], R[4], R[5]}};
  T K[3][3];  // mu M + eta M G M (symmetric)
  T C[3][3];  // C[j]: column j of cof D_s, the cross product of the other two edges
  T p6 = zero, energy = zero;
  T q_change[3][3];  // Q - Q_last (kFromGram)
  if (elastic) {
    for (int j = 0; j < 3; ++j) {
      const int a = (j + 1) % 3, b = (j + 2) % 3;
      C[j][0] = neg_mul_add(d[a][2], d[b][1], d[a][1] * d[b][2]);
      C[j][1] = neg_mul_add(d[a][0], d[b][2], d[a][2] * d[b][0]);
      C[j][2] = neg_mul_add(d[a][1], d[b][0], d[a][0] * d[b][1]);
    }
    const T J = dot3(d[0][0], C[0][0], d[0][1], C[0][1], d[0][2], C[0][2]) * R[6];
    const T stretch = J - one;
    p6 = (law.lambda * stretch - law.mu) * sixth;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) K[a][b] = law.mu * M[a][b];
    if (energy_wanted) {
      // I_C = tr(F^T F) = tr(D_s^T D_s M)
      T ic = zero;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) ic = mul_add(dot3(d[a][0], d[b][0], d[a][1], d[b][1], d[a][2], d[b][2]), M[a][b], ic);
      energy = V * ((half * law.mu * (ic - three) - law.mu * stretch) + half * law.lambda * stretch * stretch);
    }
  } else {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) K[a][b] = zero;
  }
  if (viscous == Viscous::kFromGram || gram_wanted) {
    for (int a = 0, k = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b, ++k) {
        const T q = dot3(d[a][0], d[b][0], d[a][1], d[b][1], d[a][2], d[b][2]);
        if (viscous == Viscous::kFromGram) q_change[a][b] = q_change[b][a] = q - gram[k];
        gram[k] = q;
      }
  }
  if (viscous != Viscous::kOff) {
    T G[3][3];  // symmetric: 2 dE/dt in the rest frame's edges, times h with kFromGram
    T eta = law.eta;
    if (viscous == Viscous::kFromGram) {
      eta = law.eta_over_h;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) G[a][b] = q_change[a][b];
    } else {
      T e[3][3];  // velocity differences: columns of D_v
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) e[k][i] = v[k + 1][i] - v[0][i];
      for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) {
          const T de = dot3(d[a][0], e[b][0], d[a][1], e[b][1], d[a][2], e[b][2]);
          const T ed = dot3(e[a][0], d[b][0], e[a][1], d[b][1], e[a][2], d[b][2]);
          G[a][b] = G[b][a] = de + ed;
        }
    }
    T MG[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) MG[a][b] = dot3(M[a][0], G[0][b], M[a][1], G[1][b], M[a][2], G[2][b]);
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) {
        K[a][b] = mul_add(eta, dot3(MG[a][0], M[0][b], MG[a][1], M[1][b], MG[a][2], M[2][b]), K[a][b]);
        if (b != a) K[b][a] = K[a][b];
      }
  }
  const T minus_v = zero - V;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const T y = dot3(d[0][i], K[0][j], d[1][i], K[1][j], d[2][i], K[2][j]);  // (D_s K)[i][j]
      f[j + 1][i] = elastic ? neg_mul_add(p6, C[j][i], minus_v * y) : minus_v * y;
    }
    f[0][i] = zero - ((f[1][i] + f[2][i]) + f[3][i]);
  }
  return energy;
}

// The signed volume of a tet (or pack) from its corners x[c][i], which the
// fracture's crush test compares with its rest volume: the operations of
// mesh/finish.cpp's tet_volume, in its order, so the same bits.
template <class T>
inline T tet_signed_volume(const T x[4][3]) {
  T ab[3], ac[3], ad[3];
  for (int i = 0; i < 3; ++i) ab[i] = x[1][i] - x[0][i], ac[i] = x[2][i] - x[0][i], ad[i] = x[3][i] - x[0][i];
  return (ab[0] * (ac[1] * ad[2] - ac[2] * ad[1]) - ab[1] * (ac[0] * ad[2] - ac[2] * ad[0]) +
          ab[2] * (ac[0] * ad[1] - ac[1] * ad[0])) / T(6.0);
}

}  // namespace
}  // namespace tofu
