// Step 3 by linearized backward Euler (Baraff and Witkin 1998), one substep:
//   (M + h C + h^2 K) dv = h (f - C v - h K v),  v' = v + dv,  x' = x + h v',
// f = eq 5 + gravity, C = diag(c_i) of eq 2, K = -df/dx of the live springs
// with the geometric term clamped at zero so K stays positive semi-definite
// (Choi and Ko 2002). Solved by Eigen's conjugate gradient with a Jacobi
// preconditioner, warm-started from the last dv. The sparsity pattern is
// built once; a cut spring just stops adding its blocks (the matrix follows
// the cuts). Stuck nodes are held: their rows and columns are the identity.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <cmath>

#include "core/error.h"
#include "sim/spring_law.h"
#include "sim/spring_pass.h"

namespace tofu {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

struct ImplicitSolver {
  SparseMatrix matrix;
  // Where each 3x3 block starts in matrix.valuePtr(), one entry per row of
  // the block (its three columns are contiguous): diag[3 i + r], and per
  // spring the (a, b) and (b, a) blocks.
  std::vector<int> diag, upper, lower;
  Eigen::VectorXd rhs, kv;  // (the warm start, dv, is state: w.implicit_warm_start)
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> cg;
};

void destroy_implicit_solver(ImplicitSolver* s) { delete s; }

size_t implicit_solver_bytes(const ImplicitSolver& s) {
  const size_t matrix = size_t(s.matrix.nonZeros()) * (sizeof(double) + sizeof(int)) +
                        size_t(s.matrix.outerSize() + 1) * sizeof(int);
  const size_t vectors = size_t(s.rhs.size() + s.kv.size()) * sizeof(double);
  const size_t blocks = (s.diag.capacity() + s.upper.capacity() + s.lower.capacity()) * sizeof(int);
  return matrix + vectors + blocks;  // (the preconditioner's diagonal: one more vector)
}

namespace {

int entry(const SparseMatrix& m, int row, int col) {
  const int* first = m.innerIndexPtr() + m.outerIndexPtr()[row];
  const int* last = m.innerIndexPtr() + m.outerIndexPtr()[row + 1];
  return int(std::lower_bound(first, last, col) - m.innerIndexPtr());
}

void add_block(double* values, const int* rows, const Eigen::Matrix3d& b, double scale) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) values[rows[r] + c] += scale * b(r, c);
}

}  // namespace

tofu_status create_implicit_solver(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  const int n = int(w.masses.size()), s = int(mesh.spring_count());
  auto solver = std::unique_ptr<ImplicitSolver, ImplicitSolverDeleter>(new ImplicitSolver);
  std::vector<Eigen::Triplet<double>> pattern;
  pattern.reserve(9 * size_t(n + 2 * s));
  auto block = [&](int i, int j) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) pattern.emplace_back(3 * i + r, 3 * j + c, 1.0);
  };
  for (int i = 0; i < n; ++i) block(i, i);
  for (int e = 0; e < s; ++e) {
    block(int(mesh.springs[2 * e]), int(mesh.springs[2 * e + 1]));
    block(int(mesh.springs[2 * e + 1]), int(mesh.springs[2 * e]));
  }
  SparseMatrix& m = solver->matrix;
  m.resize(3 * n, 3 * n);
  m.setFromTriplets(pattern.begin(), pattern.end(), [](double a, double) { return a; });
  m.makeCompressed();
  solver->diag.resize(3 * size_t(n));
  solver->upper.resize(3 * size_t(s));
  solver->lower.resize(3 * size_t(s));
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 3; ++r) solver->diag[3 * i + r] = entry(m, 3 * i + r, 3 * i);
  for (int e = 0; e < s; ++e) {
    const int a = int(mesh.springs[2 * e]), b = int(mesh.springs[2 * e + 1]);
    for (int r = 0; r < 3; ++r) {
      solver->upper[3 * e + r] = entry(m, 3 * a + r, 3 * b);
      solver->lower[3 * e + r] = entry(m, 3 * b + r, 3 * a);
    }
  }
  solver->rhs.setZero(3 * n);
  solver->kv.setZero(3 * n);
  w.implicit_warm_start.assign(3 * size_t(n), 0.0);
  solver->cg.setMaxIterations(w.def.solver_iterations ? int(w.def.solver_iterations) : 200);
  solver->cg.setTolerance(w.def.solver_tolerance > 0 ? w.def.solver_tolerance : 1e-10);
  w.implicit = std::move(solver);
  return TOFU_OK;
}

tofu_status integrate_implicit_euler(tofu_world& w) {
  const tofu_mesh& mesh = *w.mesh;
  ImplicitSolver& sv = *w.implicit;
  const size_t n = w.masses.size(), s = mesh.spring_count();
  const double h = w.substep, k = w.def.material.spring_k;
  const double* x = w.positions.data();
  double* v = w.velocities.data();
  const uint8_t* hold = w.hold.data();
  double* values = sv.matrix.valuePtr();
  std::fill(values, values + sv.matrix.nonZeros(), 0.0);
  sv.kv.setZero();
  // A stuck node does not move within the tick: it enters with v = 0.
  auto velocity = [&](size_t i) {
    return hold[i] == kStuck ? Eigen::Vector3d::Zero() : Eigen::Vector3d(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  };
  for (size_t e = 0; e < s; ++e) {
    if (!w.spring_alive[e]) continue;
    const size_t a = mesh.springs[2 * e], b = mesh.springs[2 * e + 1];
    const Eigen::Vector3d d(x[3 * b] - x[3 * a], x[3 * b + 1] - x[3 * a + 1], x[3 * b + 2] - x[3 * a + 2]);
    SpringStiffness stiffness;
    if (!spring_stiffness(d, mesh.rest_lengths[e], stiffness)) continue;
    const Eigen::Matrix3d ke = stiffness_block(k, stiffness);
    const Eigen::Vector3d relative = ke * (velocity(a) - velocity(b));
    sv.kv.segment<3>(3 * a) += relative;
    sv.kv.segment<3>(3 * b) -= relative;
    const bool free_a = hold[a] != kStuck, free_b = hold[b] != kStuck;
    if (free_a) add_block(values, &sv.diag[3 * a], ke, h * h);
    if (free_b) add_block(values, &sv.diag[3 * b], ke, h * h);
    if (free_a && free_b) {
      add_block(values, &sv.upper[3 * e], ke, -h * h);
      add_block(values, &sv.lower[3 * e], ke, -h * h);
    }
  }
  compute_spring_forces(w);
  for (size_t i = 0; i < n; ++i) {
    const bool stuck = hold[i] == kStuck;
    const double diagonal = stuck ? 1.0 : w.masses[i] + h * w.damping[i];
    double f[3];
    node_force(w, i, f);
    for (int r = 0; r < 3; ++r) {
      values[sv.diag[3 * i + r] + r] += diagonal;
      sv.rhs[3 * i + r] = stuck ? 0.0 : h * (f[r] - w.damping[i] * v[3 * i + r] - h * sv.kv[3 * i + r]);
    }
  }
  for (const Contact& c : w.contacts)
    if (c.hold == kSliding) sv.rhs.segment<3>(3 * size_t(c.node)) += h * c.slide_force;

  sv.cg.compute(sv.matrix);
  Eigen::Map<Eigen::VectorXd> dv(w.implicit_warm_start.data(), Eigen::Index(3 * n));
  dv = sv.cg.solveWithGuess(sv.rhs, dv);
  if (sv.cg.info() != Eigen::Success || !std::isfinite(sv.cg.error()))
    return fail(TOFU_E_UNSTABLE, "implicit Euler: conjugate gradient did not converge in %ld iterations "
                "(relative residual %g, tolerance %g)", long(sv.cg.iterations()), sv.cg.error(), sv.cg.tolerance());
  double* xw = w.positions.data();
  for (size_t i = 0; i < n; ++i) {
    if (hold[i] == kStuck) continue;
    for (int r = 0; r < 3; ++r) {
      v[3 * i + r] += dv[3 * i + r];
      xw[3 * i + r] += h * v[3 * i + r];
    }
  }
  return TOFU_OK;
}

}  // namespace tofu
