// The solid model: the passes of its element law (sim/solid_law.h) over the
// tets, the substep, the edges' fracture and the stable step (solid.h).
#include "sim/solid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>

#include "sim/simd.h"
#include "sim/solid_law.h"
#include "sim/world.h"

namespace tofu {
namespace {

inline bool intact(const tofu_mesh& mesh, const uint8_t* alive, size_t t) {
  return tet_intact(mesh.tet_springs.data(), alive, t);
}

// Tets [first, last) one at a time, in order.
void solid_pass_scalar(SolidPass& p, size_t first, size_t last) {
  for (size_t t = first; t < last; ++t) {
    if (!p.intact[t]) continue;
    double f[4][3];
    p.energy += solid_tet_forces(p, t, f);
    const uint32_t* n = p.corners + 4 * t;
    for (int c = 0; c < 4; ++c)
      for (int i = 0; i < 3; ++i) p.out[n[c] + i] += f[c][i];
  }
}

// Tets [first, last) (first a multiple of 8) into p.out: the widest
// vector loop the CPU has, then the narrower ones, then the scalar loop.
void pass_tets(SolidPass& p, size_t first, size_t last) {
  size_t done = first;
#if defined(TOFU_HAVE_AVX2_KERNEL)
  if (use_avx512()) done = solid_pass_avx512(p, done, last);
  if (use_avx2_fma()) done = solid_pass_avx2(p, done, last);
#endif
  solid_pass_scalar(p, done, last);
}

// A pass of a large mesh in its fixed chunks (SolidState::chunks): each
// part of the worker pool runs whole chunks into their own sums, then sums
// a share of the nodes over the chunks, in chunk order. Neither depends on
// the number of parts, so neither do the bits.
struct ChunkJob {
  const SolidState* s;
  const SolidPass* base;
  double* out;
  size_t nodes;
};

void run_chunks(void* context, unsigned part, unsigned parts) {
  const ChunkJob& job = *static_cast<const ChunkJob*>(context);
  auto& chunks = job.s->chunks;  // scratch
  for (size_t c = chunks.size() * part / parts; c < chunks.size() * (part + 1) / parts; ++c) {
    SolidChunk& chunk = chunks[c];
    double* sums = job.s->chunk_sums.data() + chunk.sums;
    std::fill(sums, sums + 3 * size_t(chunk.last_node + 1 - chunk.first_node), 0.0);
    SolidPass p = *job.base;
    p.out = sums - 3 * size_t(chunk.first_node);  // indexed by node
    p.energy = 0;
    pass_tets(p, chunk.first_tet, chunk.last_tet);
    chunk.energy = p.energy;
  }
}

void sum_chunks(void* context, unsigned part, unsigned parts) {
  const ChunkJob& job = *static_cast<const ChunkJob*>(context);
  const auto& chunks = job.s->chunks;
  const double* sums = job.s->chunk_sums.data();
  for (size_t i = job.nodes * part / parts; i < job.nodes * (part + 1) / parts; ++i) {
    double f[3] = {0, 0, 0};
    for (const SolidChunk& c : chunks) {
      if (i < c.first_node || i > c.last_node) continue;
      const double* at = sums + c.sums + 3 * (i - c.first_node);
      f[0] += at[0], f[1] += at[1], f[2] += at[2];
    }
    job.out[3 * i] = f[0], job.out[3 * i + 1] = f[1], job.out[3 * i + 2] = f[2];
  }
}

// The element forces of the intact tets at positions x (and velocities v,
// may be null) summed per node into out (3n); returns the elastic energy
// with `energy` (else 0).
// With `keep_gram` (a pass at the world's positions) the tets' Gram matrices
// go to s.gram; with `from_gram` the viscosity comes from their change since
// the last such pass instead of from v.
double accumulate(const tofu_world& w, const double* x, const double* v, bool elastic, bool energy, double* out,
                  bool intact_current = false, bool keep_gram = false, bool from_gram = false) {
  const tofu_mesh& mesh = *w.mesh;
  const SolidState& s = *w.solid;
  if (!intact_current)
    for (size_t t = 0; t < mesh.tet_count(); ++t) s.intact[t] = intact(mesh, w.spring_alive.data(), t);
  const bool viscous = s.law.eta > 0 && (from_gram || v != nullptr);
  SolidPass base{s.corners.data(), s.intact.data(), s.rest_shape.data(),
                 s.rest_volume.data(), x, v, out, s.law.mu, s.law.lambda, s.law.eta, elastic, elastic && energy,
                 !viscous ? Viscous::kOff : from_gram ? Viscous::kFromGram : Viscous::kFromVelocities};
  if (viscous && (keep_gram || from_gram)) base.gram = s.gram.data();  // no viscosity: no use for them
  if (from_gram) base.eta_over_h = s.law.eta / w.substep;
  double total = 0;
  if (s.chunks.size() == 1) {
    std::fill(out, out + 3 * mesh.node_count(), 0.0);
    SolidPass p = base;
    pass_tets(p, 0, mesh.tet_count());
    total = p.energy;
  } else {
    ChunkJob job{&s, &base, out, mesh.node_count()};
    if (w.pool) {
      w.pool->run(run_chunks, &job);
      w.pool->run(sum_chunks, &job);
    } else {
      run_chunks(&job, 0, 1);
      sum_chunks(&job, 0, 1);
    }
    for (const SolidChunk& c : s.chunks) total += c.energy;  // in chunk order
  }
  if (!elastic) return total;
  // The residual springs, in list order.
  for (uint32_t e : s.residual) {
    if (!w.spring_alive[e]) continue;
    const size_t a = 3 * size_t(mesh.springs[2 * e]), b = 3 * size_t(mesh.springs[2 * e + 1]);
    const ResidualForce r = residual_force(mesh, s, x, e);
    out[a] += r.scale * r.dx, out[a + 1] += r.scale * r.dy, out[a + 2] += r.scale * r.dz;
    out[b] -= r.scale * r.dx, out[b + 1] -= r.scale * r.dy, out[b + 2] -= r.scale * r.dz;
    if (energy) total += r.energy;
  }
  return total;
}

// The signed volume of every tet at positions x into volume: the widest
// vector loop the CPU has, then the narrower ones, then the scalar law.
void tet_volumes(const SolidState& s, const double* x, size_t tets, double* volume) {
  size_t done = 0;
#if defined(TOFU_HAVE_AVX2_KERNEL)
  if (use_avx512()) done = solid_volumes_avx512(s.corners.data(), x, done, tets, volume);
  if (use_avx2_fma()) done = solid_volumes_avx2(s.corners.data(), x, done, tets, volume);
#endif
  for (; done < tets; ++done) {
    const uint32_t* n = &s.corners[4 * done];
    double at[4][3];
    for (int c = 0; c < 4; ++c)
      for (int i = 0; i < 3; ++i) at[c][i] = x[n[c] + i];
    volume[done] = tet_signed_volume(at);
  }
}

// Whether alive spring e has no intact tet.
bool orphaned(const tofu_mesh& mesh, const SolidState& s, const uint8_t* alive, uint32_t e) {
  for (uint32_t k = s.spring_tet_offset[e]; k < s.spring_tet_offset[e + 1]; ++k)
    if (intact(mesh, alive, s.spring_tets[k])) return false;
  return true;
}

}  // namespace

bool gathers_fast() {
  static const bool fast = [] {
#if TOFU_TEST_HOOKS
    if (std::getenv("TOFU_NO_GATHERS")) return false;
#endif
    // "Not affected", or "Vulnerable" without the microcode: full speed.
    // "Mitigation: ...", or no such file (a kernel too old to say): the loads.
    std::FILE* file = std::fopen("/sys/devices/system/cpu/vulnerabilities/gather_data_sampling", "r");
    if (!file) return false;
    char line[64] = {0};
    const bool read = std::fgets(line, sizeof line, file) != nullptr;
    std::fclose(file);
    return read && (std::strncmp(line, "Not affected", 12) == 0 || std::strncmp(line, "Vulnerable", 10) == 0);
  }();
  return fast;
}

double solid_tet_forces(const SolidPass& p, size_t t, double f[4][3]) {
  const TetLaw<double> law{p.mu, p.lambda, p.eta, p.eta_over_h};
  const uint32_t* n = p.corners + 4 * t;
  const bool from_velocities = p.viscous == Viscous::kFromVelocities;
  double x[4][3], v[4][3], R[kRestEntries], gram[kGramEntries];
  for (int c = 0; c < 4; ++c)
    for (int i = 0; i < 3; ++i) {
      x[c][i] = p.x[n[c] + i];
      v[c][i] = from_velocities ? p.v[n[c] + i] : 0.0;
    }
  for (int k = 0; k < kRestEntries; ++k) R[k] = p.rest_shape[rest_index(t, k, kRestEntries)];
  if (p.viscous == Viscous::kFromGram)
    for (int k = 0; k < kGramEntries; ++k) gram[k] = p.gram[rest_index(t, k, kGramEntries)];
  const double energy =
      tet_law(x, v, R, p.rest_volume[t], law, p.elastic, p.energy_wanted, p.viscous, p.gram != nullptr, gram, f);
  if (p.gram)
    for (int k = 0; k < kGramEntries; ++k) p.gram[rest_index(t, k, kGramEntries)] = gram[k];
  return energy;
}

void solid_tets_forces(const SolidPass& p, const uint32_t* list, size_t count, double* forces) {
  size_t done = 0;
#if defined(TOFU_HAVE_AVX2_KERNEL)
  if (use_avx512()) done = solid_tets_avx512(p, list, count, forces);
  if (use_avx2_fma()) done += solid_tets_avx2(p, list + done, count - done, forces + 12 * done);
#endif
  for (; done < count; ++done) {
    double f[4][3];
    solid_tet_forces(p, list[done], f);
    for (int c = 0; c < 4; ++c)
      for (int i = 0; i < 3; ++i) forces[12 * done + 3 * c + i] = f[c][i];
  }
}

ResidualForce residual_force(const tofu_mesh& mesh, const SolidState& s, const double* x, uint32_t e) {
  const size_t a = 3 * size_t(mesh.springs[2 * e]), b = 3 * size_t(mesh.springs[2 * e + 1]);
  const double dx = x[b] - x[a], dy = x[b + 1] - x[a + 1], dz = x[b + 2] - x[a + 2];
  const double len = std::sqrt(dx * dx + dy * dy + dz * dz), l0 = mesh.rest_lengths[e];
  const double k = s.residual_stiffness_per_length * l0, stretch = len - l0;
  return {len > 0 ? k * stretch / len : 0.0, dx, dy, dz, 0.5 * k * stretch * stretch};
}

SolidLaw solid_law(const tofu_material& m) {
  const double E = m.youngs_modulus, nu = m.poisson_ratio;
  SolidLaw law;
  law.mu = E / (2 * (1 + nu));
  law.lambda = E * nu / ((1 + nu) * (1 - 2 * nu)) + law.mu;
  law.eta = m.viscosity;
  return law;
}

size_t SolidState::memory_bytes() const {
  return sizeof(SolidState) +
         (rest_shape.capacity() + rest_volume.capacity() + gram.capacity() + volume.capacity() + force.capacity() + stretch_limit2.capacity() +
          crush_limit2.capacity()) * sizeof(double) +
         (corners.capacity() + spring_tet_offset.capacity() + spring_tets.capacity() + residual.capacity() +
          node_tet_offset.capacity() + node_tets.capacity() + patch_slot.capacity() + patch_tets.capacity() +
          patch_nodes.capacity()) * sizeof(uint32_t) +
         (is_residual.capacity() + intact.capacity() + patch_node.capacity()) + patch_forces.capacity() * sizeof(double) +
         chunks.capacity() * sizeof(SolidChunk) + chunk_sums.capacity() * sizeof(double);
}

void create_solid(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  auto s = std::make_unique<SolidState>();
  s->law = solid_law(w.def.material);
  const size_t tets = mesh.tet_count();
  s->rest_shape.assign(8 * kRestEntries * ((tets + 7) / 8), 0.0);
  s->gram.assign(8 * kGramEntries * ((tets + 7) / 8), 0.0);
  s->rest_volume.resize(tets);
  s->volume.resize(tets);
  s->corners.resize(4 * tets);
  for (size_t k = 0; k < 4 * tets; ++k) s->corners[k] = 3 * mesh.tets[k];
  const double* x = mesh.rest_positions.data();
  for (size_t t = 0; t < tets; ++t) {
    const uint32_t* n = &mesh.tets[4 * t];
    Eigen::Matrix3d dm;
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) dm(i, k) = x[3 * size_t(n[k + 1]) + i] - x[3 * size_t(n[0]) + i];
    const Eigen::Matrix3d b = dm.inverse();
    const Eigen::Matrix3d m = b * b.transpose();
    const double entries[kRestEntries] = {m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2), 1.0 / dm.determinant()};
    for (int k = 0; k < kRestEntries; ++k) s->rest_shape[rest_index(t, k, kRestEntries)] = entries[k];
    s->rest_volume[t] = dm.determinant() / 6.0;
  }
  s->force.assign(3 * mesh.node_count(), 0.0);
  s->intact.assign(8 * ((tets + 7) / 8), 0);
  // A large mesh's passes run in fixed chunks of tets (whole packs of
  // eight), each summing into the range of nodes its tets touch.
  const size_t chunk_count = std::max<size_t>(1, tets / kTetsPerChunk);
  size_t sums = 0;
  for (size_t c = 0; c < chunk_count; ++c) {
    SolidChunk chunk;
    chunk.first_tet = c == 0 ? 0 : 8 * (tets * c / chunk_count / 8);
    chunk.last_tet = c + 1 == chunk_count ? tets : 8 * (tets * (c + 1) / chunk_count / 8);
    chunk.first_node = UINT32_MAX, chunk.last_node = 0;
    for (size_t k = 4 * chunk.first_tet; k < 4 * chunk.last_tet; ++k)
      chunk.first_node = std::min(chunk.first_node, mesh.tets[k]), chunk.last_node = std::max(chunk.last_node, mesh.tets[k]);
    if (chunk.first_node > chunk.last_node) chunk.first_node = chunk.last_node = 0;
    chunk.sums = sums;
    sums += 3 * size_t(chunk.last_node + 1 - chunk.first_node);
    s->chunks.push_back(chunk);
  }
  if (chunk_count > 1) s->chunk_sums.assign(sums, 0.0);
  // The tets of each spring (CSR), for the residual springs.
  const size_t springs = mesh.spring_count();
  s->spring_tet_offset.assign(springs + 1, 0);
  for (size_t t = 0; t < tets; ++t)
    for (int k = 0; k < 6; ++k) ++s->spring_tet_offset[mesh.tet_springs[6 * t + k] + 1];
  for (size_t e = 0; e < springs; ++e) s->spring_tet_offset[e + 1] += s->spring_tet_offset[e];
  s->spring_tets.resize(s->spring_tet_offset[springs]);
  std::vector<uint32_t> fill(s->spring_tet_offset.begin(), s->spring_tet_offset.end() - 1);
  for (size_t t = 0; t < tets; ++t)
    for (int k = 0; k < 6; ++k) s->spring_tets[fill[mesh.tet_springs[6 * t + k]]++] = uint32_t(t);
  build_node_tets(*s, mesh);
  s->is_residual.assign(springs, 0);
  s->residual.reserve(springs);
  s->residual_stiffness_per_length = 0.1 * w.def.material.youngs_modulus;
  double mean_rest = 0;
  for (double l : mesh.rest_lengths) mean_rest += l;
  s->contact_tolerance = 1e-3 * mean_rest / double(std::max<size_t>(1, mesh.spring_count()));
  if (w.def.features & TOFU_FEATURE_CUTTING) {
    // The crack band scaling (Bazant and Oh 1983): a band one element wide
    // takes 1/2 E eps^2 l0 per unit area to break, the same at any l0 when
    // eps goes as 1/sqrt(l0).
    const tofu_material& m = w.def.material;
    s->stretch_limit2.resize(mesh.spring_count());
    s->crush_limit2.resize(mesh.spring_count());
    for (size_t e = 0; e < mesh.spring_count(); ++e) {
      const double l0 = mesh.rest_lengths[e];
      const double scale = m.fracture_length > 0 ? std::sqrt(m.fracture_length / l0) : 1.0;
      const double stretch = 1 + m.fracture_strain * scale, crush = std::max(0.0, 1 - m.crush_strain * scale);
      s->stretch_limit2[e] = stretch * stretch * l0 * l0;
      s->crush_limit2[e] = crush * crush * l0 * l0;
    }
  }
  w.solid = std::move(s);
}

void compute_solid_forces(tofu_world& w, bool energy, bool intact_current) {
  SolidState& s = *w.solid;
  const double e =
      accumulate(w, w.positions.data(), w.velocities.data(), true, energy, s.force.data(), intact_current, true);
  if (energy) s.elastic_energy = e;
}

bool viscosity_from_gram() {
#if TOFU_TEST_HOOKS
  return std::getenv("TOFU_VISCOSITY_FROM_VELOCITIES") == nullptr;
#else
  return true;
#endif
}

void compute_solid_substep_forces(tofu_world& w, bool first) {
  accumulate(w, w.positions.data(), w.velocities.data(), true, false, w.solid->force.data(), true, true,
             !first && viscosity_from_gram());
}

void integrate_solid(tofu_world& w) {
  const size_t n = w.masses.size();
  const double h = w.substep;
  double* x = w.positions.data();
  double* v = w.velocities.data();
  const double* f = w.solid->force.data();
  const uint8_t* hold = w.hold.data();
  const double* g = w.def.gravity;
  for (size_t i = 0; i < n; ++i) {
    if (hold[i] == kStuck) continue;
    const double to_velocity = w.substep_over_mass[i], decay = w.damping_decay[i];
    for (int d = 0; d < 3; ++d) {
      v[3 * i + d] = (v[3 * i + d] + (f[3 * i + d] * to_velocity + h * g[d])) * decay;
      x[3 * i + d] += h * v[3 * i + d];
    }
  }
  add_sliding_forces_symplectic(w);
}

size_t cut_solid(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const SolidState& s = *w.solid;
  const double* x = w.positions.data();
  uint8_t* alive = w.spring_alive.data();
  size_t cut = 0;
  for (size_t e = 0; e < mesh.spring_count(); ++e) {
    if (!alive[e]) continue;
    const double* a = x + 3 * size_t(mesh.springs[2 * e]);
    const double* b = x + 3 * size_t(mesh.springs[2 * e + 1]);
    const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
    const double len2 = dx * dx + dy * dy + dz * dz;
    if (len2 > s.stretch_limit2[e] || len2 < s.crush_limit2[e]) {
      alive[e] = 0;
      ++cut;
    }
  }
  // A tet crushed to less than 1 - crush_strain of its volume (or turned
  // inside out) breaks too, at its shortest edge: its edges alone can stay
  // within their limits while it folds flat. The volumes first, by the
  // vector loops (a pure function of the positions), then the decisions in
  // tet order, since a break can leave a later tet no longer intact.
  const double least_volume = 1 - w.def.material.crush_strain;
  double* volume = w.solid->volume.data();
  tet_volumes(s, x, mesh.tet_count(), volume);
  for (size_t t = 0; t < mesh.tet_count(); ++t) {
    if (volume[t] >= least_volume * s.rest_volume[t] || !intact(mesh, alive, t)) continue;
    uint32_t shortest = 0;
    double least = HUGE_VAL;
    for (int k = 0; k < 6; ++k) {
      const uint32_t e = mesh.tet_springs[6 * t + k];
      const double* a = x + 3 * size_t(mesh.springs[2 * e]);
      const double* b = x + 3 * size_t(mesh.springs[2 * e + 1]);
      const double ratio = std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                                     (b[2] - a[2]) * (b[2] - a[2])) / mesh.rest_lengths[e];
      if (ratio < least) least = ratio, shortest = e;
    }
    alive[shortest] = 0;
    ++cut;
  }
  if (!cut) return 0;
  // The tets of the broken edges are eroded: their other edges may be
  // residual springs now. (The list only grows within a tick: no allocation,
  // its capacity is every spring.)
  SolidState& state = *w.solid;
  for (size_t e = 0; e < mesh.spring_count(); ++e) {
    if (alive[e] || state.is_residual[e] == 2) continue;
    state.is_residual[e] = 2;  // broken and handled
    for (uint32_t k = state.spring_tet_offset[e]; k < state.spring_tet_offset[e + 1]; ++k) {
      const uint32_t* edges = &mesh.tet_springs[6 * size_t(state.spring_tets[k])];
      for (int j = 0; j < 6; ++j) {
        const uint32_t other = edges[j];
        if (!alive[other] || state.is_residual[other] || !orphaned(mesh, state, alive, other)) continue;
        state.is_residual[other] = 1;
        state.residual.push_back(other);
      }
    }
  }
  // In spring order, as refresh_residual_springs makes it: the forces are
  // summed in list order, so a run resumed from a checkpoint (which remakes
  // the list) gives the same bits as the run it resumes.
  std::sort(state.residual.begin(), state.residual.end());
  return cut;
}

void refresh_residual_springs(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  SolidState& s = *w.solid;
  const uint8_t* alive = w.spring_alive.data();
  s.residual.clear();
  for (size_t e = 0; e < mesh.spring_count(); ++e) {
    s.is_residual[e] = !alive[e] ? 2 : orphaned(mesh, s, alive, uint32_t(e)) ? 1 : 0;
    if (s.is_residual[e] == 1) s.residual.push_back(uint32_t(e));
  }
}

namespace {

// The largest eigenvalue of M^-1/2 A M^-1/2, A applied by `apply(u, out)`
// = A u for u = M^-1/2 q.
template <class Apply>
double largest_scaled_eigenvalue(const tofu_world& w, Apply apply) {
  const size_t n = w.masses.size();
  std::vector<double> inv_sqrt_m(n), u(3 * n), q;
  for (size_t i = 0; i < n; ++i) inv_sqrt_m[i] = 1.0 / std::sqrt(w.masses[i]);
  const double lambda = largest_eigenvalue(
      3 * n,
      [&](const std::vector<double>& unit, std::vector<double>& out) {
        for (size_t k = 0; k < 3 * n; ++k) u[k] = unit[k] * inv_sqrt_m[k / 3];
        apply(u, out);
        for (size_t k = 0; k < 3 * n; ++k) out[k] *= inv_sqrt_m[k / 3];
      },
      200, 1e-4, q);
  return std::max(0.0, lambda);
}

}  // namespace

double solid_stable_substep(const tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const size_t n3 = 3 * mesh.node_count();
  double mean_rest = 0;
  for (double l : mesh.rest_lengths) mean_rest += l;
  mean_rest /= double(std::max<size_t>(1, mesh.spring_count()));
  std::vector<double> plus(n3), minus(n3), fp(n3), fm(n3);
  // K u by central differences of the elastic forces (exact to O(eps^2)).
  const double omega2 = largest_scaled_eigenvalue(w, [&](const std::vector<double>& u, std::vector<double>& out) {
    double largest = 0;
    for (double value : u) largest = std::max(largest, std::abs(value));
    const double eps = 1e-6 * mean_rest / std::max(largest, 1e-300);
    for (size_t k = 0; k < n3; ++k) plus[k] = w.positions[k] + eps * u[k], minus[k] = w.positions[k] - eps * u[k];
    accumulate(w, plus.data(), nullptr, true, false, fp.data());
    accumulate(w, minus.data(), nullptr, true, false, fm.data());
    for (size_t k = 0; k < n3; ++k) out[k] = -(fp[k] - fm[k]) / (2 * eps);
  });
  // C u: the viscous force is linear in the velocities.
  const double rate = w.solid->law.eta > 0 ? largest_scaled_eigenvalue(w, [&](const std::vector<double>& u, std::vector<double>& out) {
    accumulate(w, w.positions.data(), u.data(), false, false, fp.data());
    for (size_t k = 0; k < n3; ++k) out[k] = -fp[k];
  }) : 0.0;
  if (!(omega2 > 0) && !(rate > 0)) return std::numeric_limits<double>::infinity();
  // Symplectic Euler on x'' + c x' + omega^2 x = 0 is stable while
  // h^2 omega^2 + 2 h c < 4 (the worst case: the fastest mode and the
  // fastest rate together).
  if (!(omega2 > 0)) return 2.0 / rate;
  return (-rate + std::sqrt(rate * rate + 4 * omega2)) / omega2;
}

}  // namespace tofu
