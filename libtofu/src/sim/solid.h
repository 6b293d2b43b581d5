// The solid model (TOFU_MODEL_SOLID, docs/material.md): the object as an
// elastic solid in physical units, one element per intact tetrahedron.
//
// The element law is written once, in tet_element() below, and everything
// that needs it goes through it: the substeps' forces, the closing pass (the
// forces that the contacts and the reaction read, and the elastic energy),
// and the stable step (its stiffness by differences of the same forces).
//
// Elasticity: stable neo-Hookean (Smith, de Goes and Kim, "Stable
// Neo-Hookean Flesh Simulation", ACM TOG 2018) in its form without the log
// term,
//   Psi(F) = mu/2 (I_C - 3) - mu (J - 1) + lambda/2 (J - 1)^2,
//   P(F)   = mu F + (lambda (J - 1) - mu) cof F,
// which is at rest at F = I, linearises to Hooke's law with the Lame
// parameters (lambda - mu, mu), keeps its volume through the J term
// (nu -> 0.5 as lambda grows) and pushes an inverted element back out (J < 0
// still gives a restoring force: nothing divides by J).
//
// Viscosity: Kelvin-Voigt on the Green strain rate, S_v = 2 eta dE/dt with
// dE/dt = sym(F^T dF/dt), P_v = F S_v. A rigid motion has F^T dF/dt skew at
// any F, so it is not damped: a free body falls at g and spins freely.
//
// Fracture: an edge (spring) breaks when its engineering strain passes
// fracture_strain in tension or crush_strain in compression; a tet with a
// broken edge carries no stress (element erosion). Its edges that no intact
// tet shares any more go on as springs of a tenth of the material's
// stiffness (k = E l0 / 10, the "residual" springs), breaking past the same
// strains, so a cracked piece still holds together; a node whose every edge
// broke is a crumb (it meets only the tool and the ground: docs/material.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tofu/tofu.h"

struct tofu_world;

namespace tofu {

// Lame parameters of the law above from E and nu.
struct SolidLaw {
  double mu = 0;      // Pa, = the shear modulus G
  double lambda = 0;  // Pa, = lambda_Hooke + mu
  double eta = 0;     // Pa s
};
SolidLaw solid_law(const tofu_material& m);

// Where the viscous stress takes the strain rate from (sim/solid_law.h):
// the velocities, G = D_s^T D_v + D_v^T D_s; or, within a tick's substeps
// after the first, the change of each tet's edge Gram matrix
// Q = D_s^T D_s since the last substep's pass, G h = Q - Q_last, which reads
// no velocities. Symplectic Euler moved every free node by exactly h v
// since that pass, so Q - Q_last = h G - h^2 D_v^T D_v: the same rate to
// O(h), and the same explicit treatment at the same time level.
enum class Viscous { kOff, kFromVelocities, kFromGram };

// What a pass keeps of a tet's current shape for the next substep: the Gram
// matrix of its edges (Q00 Q01 Q02 Q11 Q12 Q22).
constexpr int kGramEntries = 6;

// One pass of the element law over tets [first, last): what it reads and
// writes (solid.cpp, and its vector loop in solid_avx2.cpp).
struct SolidPass {
  const uint32_t* corners;      // 4 per tet (SolidState::corners)
  const uint8_t* intact;        // per tet (SolidState::intact)
  const double* rest_shape;     // SolidState::rest_shape
  const double* rest_volume;
  const double* x;              // positions, 3 per node
  const double* v;              // velocities (read with kFromVelocities)
  double* out;                  // 3 per node, summed into in tet order
  double mu, lambda, eta;
  bool elastic, energy_wanted;
  Viscous viscous;
  // SolidState::gram: read (the last pass's) with kFromGram, and written with
  // kFromGram or when not null: null for a pass at other positions (the stable step's).
  double* gram = nullptr;
  double eta_over_h = 0;        // with kFromGram
  double energy = 0;            // elastic, of the intact tets, summed in tet order (with energy_wanted)
};
// The vector loops over whole packs of four (eight) tets from `first` (a
// multiple of 4 (8)); each returns where the next narrower loop takes over.
size_t solid_pass_avx2(SolidPass& p, size_t first, size_t last);    // solid_avx2.cpp
size_t solid_pass_avx512(SolidPass& p, size_t first, size_t last);  // solid_avx512.cpp
// Whether the AVX-512 pass loads its corners by gathers: where the CPU's
// gathers run at full speed, not slowed several times by the microcode's fix
// for Gather Data Sampling (CVE-2022-40982), as Linux reports in sysfs (and,
// with the test hooks, TOFU_NO_GATHERS is not set). Checked once; the same
// bits either way (solid.cpp).
bool gathers_fast();
// The same law over a list of tets, each one's corner forces to 12 doubles
// of `forces` in list order (solid_tets_forces, solid.cpp, for the patch);
// each returns how many it did, in whole packs.
size_t solid_tets_avx2(const SolidPass& p, const uint32_t* list, size_t count, double* forces);
size_t solid_tets_avx512(const SolidPass& p, const uint32_t* list, size_t count, double* forces);

// The signed volumes of tets [first, last) (first a multiple of 4 (8)) at
// positions x, for the crush test; each returns where the narrower loop
// takes over.
size_t solid_volumes_avx2(const uint32_t* corners, const double* x, size_t first, size_t last, double* volume);
size_t solid_volumes_avx512(const uint32_t* corners, const double* x, size_t first, size_t last, double* volume);

// A mesh of more than 2 kTetsPerChunk tets runs its element passes in
// chunks of about this many, which the worker pool shares out
// (tofu_world_def.threads); a smaller one in one pass, as one chunk.
constexpr size_t kTetsPerChunk = 8192;

// Tets [first_tet, last_tet), touching nodes first_node .. last_node, whose
// forces a pass sums into chunk_sums from `sums` on (3 per node of the
// range), with the elastic energy of its intact tets.
struct SolidChunk {
  size_t first_tet = 0, last_tet = 0;
  uint32_t first_node = 0, last_node = 0;
  size_t sums = 0;
  double energy = 0;
};

// Per-world state of the solid model; only that model allocates it.
struct SolidState {
  SolidLaw law;
  // What the element law keeps of each tet's rest shape (kRestEntries of
  // sim/solid_law.h: M = D_m^-1 D_m^-T and 1 / det D_m), by blocks of eight
  // tets (rest_index), so the vector loops load each entry of a pack of
  // eight (or four) tets with one load. Zero past the last tet.
  std::vector<double> rest_shape;
  std::vector<double> rest_volume;   // per tet, m^3
  // Per tet, its edges' Gram matrix at the last pass at the world's
  // positions (kGramEntries, blocks of eight as rest_shape): the substeps
  // after a tick's first take their strain rate from its change. Derived:
  // every tick's first substep remakes it from the velocities' pass.
  mutable std::vector<double> gram;
  // Per tet, its four nodes as where their coordinates start (3 x node), so
  // a pass addresses a corner's x, v and force without a multiply (3 x
  // node fits: meshes stay far below 2^32 / 3 nodes, kMaxLatticeNodes).
  std::vector<uint32_t> corners;
  // Per tet: 1 while its six edges are alive (tet_intact), padded with 0
  // to a whole pack of eight. Derived from spring_alive: every element pass
  // remakes it first but the substeps', which follow a pass within the same
  // tick (no edge breaks in between), so mutable like the passes' scratch.
  mutable std::vector<uint8_t> intact;
  // The passes' chunks and their sums (scratch: mutable).
  mutable std::vector<SolidChunk> chunks;
  std::vector<double> volume;        // cut_solid's scratch: each tet's signed volume, m^3
  mutable std::vector<double> chunk_sums;
  std::vector<uint32_t> spring_tet_offset, spring_tets;  // the tets of each spring (CSR)
  // The tets of each node as 4 x tet + corner, in ascending tet order (CSR),
  // for patch_solid_forces; empty on a mesh too large to number them so.
  std::vector<uint32_t> node_tet_offset, node_tets;
  // patch_solid_forces' scratch: per tet where its corner forces lie in
  // patch_forces (kNoSlot while not evaluated), per node 1 while its sum is
  // remade (2 when a body moved it), and the lists to clear them after.
  static constexpr uint32_t kNoSlot = UINT32_MAX;
  std::vector<uint32_t> patch_slot;
  std::vector<uint8_t> patch_node;
  std::vector<uint32_t> patch_tets, patch_nodes;
  std::vector<double> patch_forces;  // 12 per evaluated tet
  // The residual springs: alive edges of no intact tet (derived from
  // spring_alive: refresh_residual_springs remakes the list after a rollback
  // or a load; cut_solid keeps it as edges break).
  std::vector<uint32_t> residual;
  std::vector<uint8_t> is_residual;  // per spring
  double residual_stiffness_per_length = 0;  // k / l0, N/m^2: E / 10
  std::vector<double> force;         // 3n: element forces at the nodes, N
  // Per spring, with TOFU_FEATURE_CUTTING: the squared lengths past which
  // it breaks, in tension and in compression.
  std::vector<double> stretch_limit2, crush_limit2;
  double elastic_energy = 0;         // of the intact tets at the last force pass, J
  double contact_tolerance = 0;      // m: how far off the tool a sliding node may lie and stay held

  size_t memory_bytes() const;
};

// Makes w.solid from the mesh and w.def.material (the masses must be set).
void create_solid(tofu_world& w);

// The element forces (elastic + viscous) of every intact tet at the
// world's positions and velocities, summed per node into solid.force; with
// `energy` also the elastic energy. `intact_current`: no edge broke since
// the last pass made the intact flags (the closing pass of a tick that cut
// nothing), so they are not remade.
void compute_solid_forces(tofu_world& w, bool energy, bool intact_current = false);

// The same within a tick's substeps, where the tets' intact flags of the
// tick's first pass still hold: the first substep's viscosity from the
// velocities, the later ones' from the change of the tets' Gram matrices
// since the last substep (`first` false).
void compute_solid_substep_forces(tofu_world& w, bool first = true);

// The first substep's forces from the closing pass's, remade only at the
// nodes whose tets a body moved a corner of (w.force_cache.moved()): the
// same bits as compute_solid_substep_forces (sim/solid_patch.cpp).
void patch_solid_forces(tofu_world& w);
// Makes s.node_tet_offset and s.node_tets and the patch's scratch.
void build_node_tets(SolidState& s, const tofu_mesh& mesh);

// Whether the substeps after a tick's first take their viscosity from the
// tets' Gram matrices: always, but in a build with TOFU_TEST_HOOKS while
// TOFU_VISCOSITY_FROM_VELOCITIES is unset (read at every call).
bool viscosity_from_gram();

// Whether the first substep starts from the closing pass's forces: always,
// but in a build with TOFU_TEST_HOOKS while TOFU_FRESH_SPRING_FORCES is unset
// (read at every call, so that a test can run both ways in one process).
bool carry_solid_forces();

// Tet t's corner forces f (elastic + viscous as p says) by the scalar law;
// returns its elastic energy when p.energy_wanted. Every vector width gives
// the same bits (sim/solid_pass_wide.h).
double solid_tet_forces(const SolidPass& p, size_t t, double f[4][3]);
// Every tet of list[0 .. count) so, into forces + 12 k for the k-th: the
// widest vector loop the CPU has, then the narrower ones, then the scalar law.
void solid_tets_forces(const SolidPass& p, const uint32_t* list, size_t count, double* forces);

// Residual spring e's force on its first node at x (its second node takes
// minus that): scale * (dx, dy, dz), with its elastic energy.
struct ResidualForce {
  double scale, dx, dy, dz, energy;
};
ResidualForce residual_force(const tofu_mesh& mesh, const SolidState& s, const double* x, uint32_t e);

// One substep of symplectic Euler on the solid's forces (the free and the
// sliding nodes): v' = (v + h (f/m + g)) / (1 + h c/m), x' = x + h v'.
void integrate_solid(tofu_world& w);

// Breaks the edges past their strain limits and erodes their tets; returns
// how many springs broke.
size_t cut_solid(tofu_world& w);

// Remakes the residual springs from spring_alive.
void refresh_residual_springs(tofu_world& w);

// The largest stable substep of symplectic Euler for the solid at its
// current state: the fastest elastic mode omega^2 and the fastest viscous
// rate c of M^-1 K and M^-1 C (power iteration, K and C by differences of
// the element forces), then the largest h with h^2 omega^2 + 2 h c <= 4.
double solid_stable_substep(const tofu_world& w);

// Where entry k of tet t lies in a table of `entries` per tet stored by
// blocks of eight tets (SolidState::rest_shape).
inline size_t rest_index(size_t t, int k, int entries) {
  return 8 * size_t(entries) * (t / 8) + 8 * size_t(k) + t % 8;
}

// A tet carries stress while its six edges are alive (derived from
// spring_alive, so a rollback or a checkpoint needs nothing more).
inline bool tet_intact(const uint32_t* tet_springs, const uint8_t* alive, size_t t) {
  const uint32_t* e = tet_springs + 6 * t;
  return alive[e[0]] & alive[e[1]] & alive[e[2]] & alive[e[3]] & alive[e[4]] & alive[e[5]];
}

}  // namespace tofu
