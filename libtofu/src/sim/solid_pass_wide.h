// The solid model's pass over the tets, W::kLanes tets at a time
// (sim/solid.h), and the same law over a list of tets, for the units
// compiled for one instruction set each
// (solid_avx2.cpp: Wide4, solid_avx512.cpp: Wide8). It reads and sums in
// the order of the scalar loop in solid.cpp, and the law is the same
// template (sim/solid_law.h), so every width gives the same bits.
#pragma once

#include "sim/solid.h"
#include "sim/solid_law.h"
#include "sim/wide.h"

namespace tofu {
namespace {

// Corner c's (x, y, z) of the pack's tets (n: the pack's corners, four a
// tet) from base: by gathers (gather_corner, Wide8 only) or each point's
// three doubles by a load of its own. Either way the same numbers.
template <bool kGathers, class W>
inline void load_corner(const double* base, const uint32_t* n, int c, W out[3]) {
  if constexpr (kGathers) {
    gather_corner(base, n, c, out);
  } else {
    const double* at[W::kLanes];
    for (int j = 0; j < W::kLanes; ++j) at[j] = base + n[4 * j + c];
    load_points(at, out);
  }
}

// The loop of one viscosity and Gram matrix choice (kViscous, kGramKept:
// p.viscous and p.gram != nullptr), each its own straight code.
template <class W, bool kGathers, Viscous kViscous, bool kGramKept>
size_t solid_pass_wide_as(SolidPass& p, size_t first, size_t last) {
  constexpr int L = W::kLanes;
  const TetLaw<W> law{W(p.mu), W(p.lambda), W(p.eta), W(p.eta_over_h)};
  constexpr bool from_velocities = kViscous == Viscous::kFromVelocities, gram_kept = kGramKept;
  size_t t = first;
  for (; t + L <= last; t += L) {
    const uint8_t* intact = p.intact + t;
    bool any = false;
    for (int j = 0; j < L; ++j) any |= intact[j] != 0;
    if (!any) continue;
    const uint32_t* n = p.corners + 4 * t;  // n[4 j + c]: corner c of tet t + j
    W x[4][3], v[4][3], R[kRestEntries], f[4][3];
    for (int c = 0; c < 4; ++c) {
      load_corner<kGathers>(p.x, n, c, x[c]);
      if (from_velocities) {
        load_corner<kGathers>(p.v, n, c, v[c]);
      } else {
        v[c][0] = v[c][1] = v[c][2] = W(0.0);
      }
    }
    for (int k = 0; k < kRestEntries; ++k) R[k] = W::load(p.rest_shape + rest_index(t, k, kRestEntries));
    W gram[kGramEntries];
    if (kViscous == Viscous::kFromGram)
      for (int k = 0; k < kGramEntries; ++k) gram[k] = W::load(p.gram + rest_index(t, k, kGramEntries));
    const W energy = tet_law(x, v, R, W::load(p.rest_volume + t), law, p.elastic, p.energy_wanted, kViscous, gram_kept, gram, f);
    if (gram_kept)
      for (int k = 0; k < kGramEntries; ++k) gram[k].store(p.gram + rest_index(t, k, kGramEntries));
    // Each corner's x and y forces stored as (x, y) pairs, lane by lane
    // (pair_slot), so a node's sum takes its pair with one plain load.
    alignas(64) double e[L], fxy[4][2 * L], fz[4][L];
    energy.store(e);
    for (int c = 0; c < 4; ++c) {
      interleave_low(f[c][0], f[c][1]).store(fxy[c]);
      interleave_high(f[c][0], f[c][1]).store(fxy[c] + L);
      f[c][2].store(fz[c]);
    }
    for (int j = 0; j < L; ++j) {
      if (!intact[j]) continue;
      p.energy += e[j];
      for (int c = 0; c < 4; ++c) {
        double* o = p.out + n[4 * j + c];
        const double* xy = fxy[c] + pair_slot(j, L);
        o[0] += xy[0], o[1] += xy[1], o[2] += fz[c][j];
      }
    }
  }
  return t;
}

template <class W, bool kGathers = false>
size_t solid_pass_wide(SolidPass& p, size_t first, size_t last) {
  const bool kept = p.gram != nullptr;
  switch (p.viscous) {
    case Viscous::kFromGram:
      return solid_pass_wide_as<W, kGathers, Viscous::kFromGram, true>(p, first, last);
    case Viscous::kFromVelocities:
      return kept ? solid_pass_wide_as<W, kGathers, Viscous::kFromVelocities, true>(p, first, last)
                  : solid_pass_wide_as<W, kGathers, Viscous::kFromVelocities, false>(p, first, last);
    case Viscous::kOff:
      break;
  }
  return kept ? solid_pass_wide_as<W, kGathers, Viscous::kOff, true>(p, first, last)
              : solid_pass_wide_as<W, kGathers, Viscous::kOff, false>(p, first, last);
}

// The signed volumes of tets [first, last) into volume[t], L at a time
// (first a multiple of L): the crush test's (cut_solid, solid.cpp), every
// tet, intact or not. Returns where the scalar loop takes over.
template <class W, bool kGathers = false>
size_t solid_volumes_wide(const uint32_t* corners, const double* x, size_t first, size_t last, double* volume) {
  constexpr int L = W::kLanes;
  size_t t = first;
  for (; t + L <= last; t += L) {
    W at[4][3];
    for (int c = 0; c < 4; ++c) load_corner<kGathers>(x, corners + 4 * t, c, at[c]);
    tet_signed_volume(at).store(volume + t);
  }
  return t;
}

// The corner forces of tets list[0 .. count), L at a time, into
// forces + 12 k for the k-th of the list (elastic and viscous as p says,
// from the velocities; no energy), and their Gram matrices into p.gram when
// not null: the tets a mend of the first substep needs (solid_patch.cpp).
// Returns how many it did (whole packs); the lanes are independent, so each
// tet's forces have the bits of the pass above.
template <class W>
size_t solid_tets_wide(const SolidPass& p, const uint32_t* list, size_t count, double* forces) {
  constexpr int L = W::kLanes;
  const TetLaw<W> law{W(p.mu), W(p.lambda), W(p.eta), W(p.eta_over_h)};
  const bool viscous = p.viscous == Viscous::kFromVelocities;
  const Viscous from = viscous ? Viscous::kFromVelocities : Viscous::kOff;
  size_t k = 0;
  for (; k + L <= count; k += L) {
    W x[4][3], v[4][3], R[kRestEntries], f[4][3];
    for (int c = 0; c < 4; ++c) {
      const double* at[L];
      for (int j = 0; j < L; ++j) at[j] = p.x + p.corners[4 * size_t(list[k + j]) + c];
      load_points(at, x[c]);
      if (viscous) {
        for (int j = 0; j < L; ++j) at[j] = p.v + p.corners[4 * size_t(list[k + j]) + c];
        load_points(at, v[c]);
      } else {
        v[c][0] = v[c][1] = v[c][2] = W(0.0);
      }
    }
    alignas(64) double entry[L];
    for (int e = 0; e < kRestEntries; ++e) {
      for (int j = 0; j < L; ++j) entry[j] = p.rest_shape[rest_index(list[k + j], e, kRestEntries)];
      R[e] = W::load(entry);
    }
    for (int j = 0; j < L; ++j) entry[j] = p.rest_volume[list[k + j]];
    W gram[kGramEntries];
    tet_law(x, v, R, W::load(entry), law, p.elastic, false, from, p.gram != nullptr, gram, f);
    alignas(64) double fs[4][3][L];  // fs[c][i][j]
    for (int c = 0; c < 4; ++c)
      for (int i = 0; i < 3; ++i) f[c][i].store(fs[c][i]);
    if (p.gram)
      for (int e = 0; e < kGramEntries; ++e) {
        gram[e].store(entry);
        for (int j = 0; j < L; ++j) p.gram[rest_index(list[k + j], e, kGramEntries)] = entry[j];
      }
    for (int j = 0; j < L; ++j)
      for (int c = 0; c < 4; ++c)
        for (int i = 0; i < 3; ++i) forces[12 * (k + j) + 3 * c + i] = fs[c][i][j];
  }
  return k;
}

}  // namespace
}  // namespace tofu
