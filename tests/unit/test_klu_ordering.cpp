// The sparse LU choices (solver/sundials_handles.cpp, solver/umfpack_solver.cpp; solver.sparse_lu and
// solver.klu_ordering): every package and ordering must solve the same system.
// A 3D grid of 8 x 8 x 8 nodes with a 3 x 3 block per node (the shape of the particles' position blocks), the
// matrix M = I + L (x) B with L the grid graph Laplacian (7-point) and B a fixed non-symmetric 3 x 3 block, so M is
// non-symmetric with a symmetric pattern, like the Newton matrices. For KLU with amd, colamd, natural and metis
// (METIS nested dissection through CHOLMOD as KLU's user ordering) and UMFPACK with amd and metis: the solution of
// M x = b equals KLU-amd's to 1e-10 relative, and its residual is below 1e-10 of |b|. The factor sizes (lnz + unz)
// are printed, not asserted. UMFPACK's own behaviour as a SUNLinearSolver: a refactorisation with new values reuses
// the symbolic analysis and solves the new system; a matrix of another pattern is analysed afresh; x may be b; a
// singular matrix is a recoverable setup failure (SUNLS_LUFACT_FAIL, as KLU's), an invalid one an unrecoverable
// failure that the timed solver describes (lastSetupFailure: size, flag, UMFPACK's status). The automatic choices
// (chooseSparseLu, on the equations of the factorised matrix): package auto is UMFPACK from kUmfpackAutoEquations
// equations on, KLU below (and KLU when the ordering is KLU-only); ordering auto is METIS from kMetisAutoEquations
// on, AMD below; explicit choices are kept.
// KLU's refactorisation policy (makeKlu): on the grid matrix with its columns scaled by 1e-12..1e12 (a condition
// number that SUNDIALS' own KLU setup answers with a fresh factorisation at every setup, checked as a
// precondition) a second setup with new values keeps the pivots and still gives the unscaled system's solution to
// 1e-10; a 2 x 2 matrix whose kept pivot becomes 1e-14 (pivot growth 1e14) is factorised afresh and solved to
// 1e-12.
#include <gtest/gtest.h>

#include <klu.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <array>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "solver/sparse_lu.hpp"
#include "solver/sparse_pattern.hpp"
#include "solver/sundials_handles.hpp"
#include "solver/umfpack_solver.hpp"

namespace ibond {
namespace {

constexpr int kG = 8, kB = 3;
constexpr Index kN = Index(kG) * kG * kG * kB;

int node(int i, int j, int k) { return (i * kG + j) * kG + k; }

std::vector<std::array<int, 2>> gridEdges() {
  std::vector<std::array<int, 2>> e;
  for (int i = 0; i < kG; ++i)
    for (int j = 0; j < kG; ++j)
      for (int k = 0; k < kG; ++k) {
        if (i + 1 < kG) e.push_back({node(i, j, k), node(i + 1, j, k)});
        if (j + 1 < kG) e.push_back({node(i, j, k), node(i, j + 1, k)});
        if (k + 1 < kG) e.push_back({node(i, j, k), node(i, j, k + 1)});
      }
  return e;
}

struct Solved {
  std::vector<double> x;
  double residual = 0;
  long lu_nnz = 0;
};

/// The grid matrix M above (shift: added to the diagonal), its pattern p and values.
struct GridSystem {
  SparsePattern p{kN};
  std::vector<double> vals;
};

GridSystem gridSystem(double shift = 1.0) {
  GridSystem g;
  SparsePattern& p = g.p;
  const auto edges = gridEdges();
  for (int v = 0; v < kG * kG * kG; ++v) p.addBlock(Index(v) * kB, kB, Index(v) * kB, kB);
  for (const auto& [a, b] : edges) p.addBlock(Index(a) * kB, kB, Index(b) * kB, kB), p.addBlock(Index(b) * kB, kB, Index(a) * kB, kB);
  p.finalize();
  const double B[kB][kB] = {{2.0, 0.3, -0.1}, {0.2, 1.5, 0.4}, {-0.3, 0.1, 1.8}};
  std::vector<double> vals(p.nnz(), 0.0);
  std::vector<int> degree(kG * kG * kG, 0);
  for (const auto& [a, b] : edges) ++degree[a], ++degree[b];
  auto add = [&](int va, int vb, double w) {  // w B into block (va, vb)
    for (int r = 0; r < kB; ++r)
      for (int c = 0; c < kB; ++c) vals[p.slot(Index(va) * kB + r, Index(vb) * kB + c)] += w * B[r][c];
  };
  for (int v = 0; v < kG * kG * kG; ++v) add(v, v, degree[v]);
  for (const auto& [a, b] : edges) add(a, b, -1.0), add(b, a, -1.0);
  for (Index d = 0; d < kN; ++d) vals[p.slot(d, d)] += shift;
  g.vals = std::move(vals);
  return g;
}

/// |b - M x| / |b|
double relativeResidual(const GridSystem& g, const double* x, const double* b) {
  std::vector<double> r(b, b + kN);
  double bnorm = 0, rnorm = 0;
  for (Index c = 0; c < kN; ++c)
    for (Index q = g.p.colPtr()[c]; q < g.p.colPtr()[c + 1]; ++q) r[g.p.rowIdx()[q]] -= g.vals[q] * x[c];
  for (Index k = 0; k < kN; ++k) bnorm += b[k] * b[k], rnorm += r[k] * r[k];
  return std::sqrt(rnorm / bnorm);
}

void fillRhs(N_Vector b) {
  double* bb = N_VGetArrayPointer(b);
  for (Index k = 0; k < kN; ++k) bb[k] = std::sin(0.37 * double(k)) + 0.1;
}

Solved solveWith(const SparseLu& lu) {
  const GridSystem g = gridSystem();
  const SparsePattern& p = g.p;
  const std::vector<double>& vals = g.vals;
  ContextPtr ctx = makeContext();
  MatrixPtr A = makeSparseMatrix(p, ctx.get());
  std::copy(vals.begin(), vals.end(), SUNSparseMatrix_Data(A.get()));
  VectorPtr x = makeVector(kN, ctx.get()), b = makeVector(kN, ctx.get());
  fillRhs(b.get());
  const double* bb = N_VGetArrayPointer(b.get());
  LinSolPtr ls = makeSparseLu(x.get(), A.get(), lu, ctx.get());
  check(SUNLinSolInitialize(ls.get()), "SUNLinSolInitialize");
  check(SUNLinSolSetup(ls.get(), A.get()), "SUNLinSolSetup");
  check(SUNLinSolSolve(ls.get(), A.get(), x.get(), b.get(), 0.0), "SUNLinSolSolve");
  Solved s;
  const double* xx = N_VGetArrayPointer(x.get());
  s.x.assign(xx, xx + kN);
  s.residual = relativeResidual(g, xx, bb);
  if (lu.package == "klu") {
    const sun_klu_numeric* num = SUNLinSol_KLUGetNumeric(ls.get());
    s.lu_nnz = num ? long(num->lnz + num->unz) : -1;
  } else {
    s.lu_nnz = umfpackFactorNonzeros(ls.get());
  }
  return s;
}

TEST(KluOrdering, EveryOrderingSolvesTheSameSystem) {
  const Solved ref = solveWith({"klu", "amd"});
  EXPECT_LT(ref.residual, 1e-10);
  for (const SparseLu& lu : std::vector<SparseLu>{{"klu", "amd"}, {"klu", "colamd"}, {"klu", "natural"},
                                                 {"klu", "metis"}, {"umfpack", "amd"}, {"umfpack", "metis"}}) {
    const std::string name = lu.package + "/" + lu.ordering;
    const Solved s = solveWith(lu);
    double diff = 0, norm = 0;
    for (Index k = 0; k < kN; ++k) diff += std::pow(s.x[k] - ref.x[k], 2), norm += ref.x[k] * ref.x[k];
    std::cout << "[sparse lu] " << name << ": L+U nnz " << s.lu_nnz << ", residual " << s.residual
              << ", |x - x_klu_amd| / |x_klu_amd| " << std::sqrt(diff / norm) << "\n";
    EXPECT_LT(s.residual, 1e-10) << name;
    EXPECT_LT(std::sqrt(diff / norm), 1e-10) << name;
    EXPECT_GT(s.lu_nnz, 0) << name;
  }
  ContextPtr ctx = makeContext();
  const GridSystem g = gridSystem();
  MatrixPtr A = makeSparseMatrix(g.p, ctx.get());
  EXPECT_THROW(makeSparseLu(nullptr, A.get(), {"umfpack", "colamd"}, ctx.get()), SolverError);
  EXPECT_THROW(makeSparseLu(nullptr, A.get(), {"mumps", "amd"}, ctx.get()), SolverError);
}

TEST(Umfpack, RefactorisesNewValuesAndReanalysesANewPattern) {
  ContextPtr ctx = makeContext();
  VectorPtr x = makeVector(kN, ctx.get()), b = makeVector(kN, ctx.get());
  fillRhs(b.get());
  const double* bb = N_VGetArrayPointer(b.get());
  const double* xx = N_VGetArrayPointer(x.get());
  const GridSystem g1 = gridSystem(1.0), g2 = gridSystem(-0.5);  // the same pattern, other values
  MatrixPtr A = makeSparseMatrix(g1.p, ctx.get());
  Timers timers;
  LinSolPtr ls = makeTimedSolver(makeUmfpack(A.get(), "amd", ctx.get()), &timers, ctx.get());
  check(SUNLinSolInitialize(ls.get()), "SUNLinSolInitialize");
  for (const GridSystem* g : {&g1, &g2}) {
    std::copy(g->vals.begin(), g->vals.end(), SUNSparseMatrix_Data(A.get()));
    check(SUNLinSolSetup(ls.get(), A.get()), "SUNLinSolSetup");
    check(SUNLinSolSolve(ls.get(), A.get(), x.get(), b.get(), 0.0), "SUNLinSolSolve");
    EXPECT_LT(relativeResidual(*g, xx, bb), 1e-10);
  }
  EXPECT_EQ(timers.klu_factorizations, 2);
  EXPECT_GT(timers.klu_lu_nnz_max, long(g1.p.nnz()));  // the factor of a 3-D grid fills in

  // x and b the same vector: the result is M^-1 b all the same
  VectorPtr xb = makeVector(kN, ctx.get());
  fillRhs(xb.get());
  check(SUNLinSolSolve(ls.get(), A.get(), xb.get(), xb.get(), 0.0), "SUNLinSolSolve (x = b)");
  for (Index k = 0; k < kN; ++k) ASSERT_EQ(N_VGetArrayPointer(xb.get())[k], xx[k]) << k;

  // another pattern (the diagonal only) on the same solver: analysed afresh, x = b / 2
  SparsePattern d(kN);
  for (Index k = 0; k < kN; ++k) d.addBlock(k, 1, k, 1);
  d.finalize();
  MatrixPtr D = makeSparseMatrix(d, ctx.get());
  std::fill(SUNSparseMatrix_Data(D.get()), SUNSparseMatrix_Data(D.get()) + d.nnz(), 2.0);
  check(SUNLinSolSetup(ls.get(), D.get()), "SUNLinSolSetup (diagonal)");
  check(SUNLinSolSolve(ls.get(), D.get(), x.get(), b.get(), 0.0), "SUNLinSolSolve (diagonal)");
  for (Index k = 0; k < kN; ++k) ASSERT_DOUBLE_EQ(xx[k], bb[k] / 2) << k;
}

TEST(Umfpack, ASingularMatrixIsARecoverableSetupFailure) {
  ContextPtr ctx = makeContext();
  GridSystem g = gridSystem();
  for (Index q = g.p.colPtr()[5]; q < g.p.colPtr()[6]; ++q) g.vals[q] = 0.0;  // column 5 zero
  MatrixPtr A = makeSparseMatrix(g.p, ctx.get());
  std::copy(g.vals.begin(), g.vals.end(), SUNSparseMatrix_Data(A.get()));
  LinSolPtr ls = makeUmfpack(A.get(), "metis", ctx.get());
  check(SUNLinSolInitialize(ls.get()), "SUNLinSolInitialize");
  EXPECT_EQ(SUNLinSolSetup(ls.get(), A.get()), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(umfpackFactorNonzeros(ls.get()), -1);  // no factorisation kept
}

TEST(Umfpack, AnUnrecoverableSetupFailureIsDescribedByTheTimedSolver) {
  // lastSetupFailure: what the integrators and the event relaxation add to SUNDIALS' "the linear solver setup failed
  // unrecoverably". Two row indices of one column swapped make the CSC matrix invalid for UMFPACK (its rows must be
  // sorted): status -8 at the symbolic analysis; a valid matrix after it clears the description, and a singular one
  // (recoverable, a smaller step helps) leaves none.
  ContextPtr ctx = makeContext();
  GridSystem g = gridSystem();
  MatrixPtr A = makeSparseMatrix(g.p, ctx.get());
  std::copy(g.vals.begin(), g.vals.end(), SUNSparseMatrix_Data(A.get()));
  Timers timers;
  LinSolPtr ls = makeTimedSolver(makeUmfpack(A.get(), "amd", ctx.get()), &timers, ctx.get());
  check(SUNLinSolInitialize(ls.get()), "SUNLinSolInitialize");
  sunindextype* ri = SUNSparseMatrix_IndexValues(A.get());
  const sunindextype q0 = SUNSparseMatrix_IndexPointers(A.get())[7];
  ASSERT_LT(ri[q0], ri[q0 + 1]);
  std::swap(ri[q0], ri[q0 + 1]);
  EXPECT_EQ(SUNLinSolSetup(ls.get(), A.get()), SUNLS_PACKAGE_FAIL_UNREC);
  const std::string why = lastSetupFailure(ls.get());
  EXPECT_NE(why.find("of " + std::to_string(kN) + " equations"), std::string::npos) << why;
  EXPECT_NE(why.find("SUNLS_PACKAGE_FAIL_UNREC"), std::string::npos) << why;
  EXPECT_NE(why.find("UMFPACK status -8 (invalid matrix)"), std::string::npos) << why;
  std::swap(ri[q0], ri[q0 + 1]);
  EXPECT_EQ(SUNLinSolSetup(ls.get(), A.get()), 0);
  EXPECT_EQ(lastSetupFailure(ls.get()), "");
  for (Index q = g.p.colPtr()[5]; q < g.p.colPtr()[6]; ++q) SUNSparseMatrix_Data(A.get())[q] = 0.0;
  EXPECT_EQ(SUNLinSolSetup(ls.get(), A.get()), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(lastSetupFailure(ls.get()), "");
  EXPECT_EQ(lastSetupFailure(nullptr), "");  // not a timed solver
}

/// x = M^-1 b for the grid matrix with `shift` on its diagonal: with `scaled`, A = M S with the columns scaled by
/// S = diag(10^(c mod 25 - 12)) (KLU's row scaling cannot undo that), solved for S^-1 x and mapped back. The
/// solver `ls` (on A) is set up again with these values. Returns x.
std::vector<double> setupAndSolve(SUNLinearSolver ls, SUNMatrix A, N_Vector x, N_Vector b, double shift, bool scaled) {
  const GridSystem g = gridSystem(shift);
  double* a = SUNSparseMatrix_Data(A);
  fillRhs(b);
  const auto scale = [&](Index r) { return scaled ? std::pow(10.0, double(r % 25) - 12.0) : 1.0; };
  for (Index c = 0; c < kN; ++c)
    for (Index q = g.p.colPtr()[c]; q < g.p.colPtr()[c + 1]; ++q) a[q] = g.vals[q] * scale(c);
  check(SUNLinSolSetup(ls, A), "SUNLinSolSetup");
  check(SUNLinSolSolve(ls, A, x, b, 0.0), "SUNLinSolSolve");
  const double* xx = N_VGetArrayPointer(x);
  std::vector<double> out(kN);
  for (Index k = 0; k < kN; ++k) out[k] = scale(k) * xx[k];
  return out;
}

double relativeDifference(const std::vector<double>& u, const std::vector<double>& v) {
  double d = 0, n = 0;
  for (std::size_t k = 0; k < u.size(); ++k) d += (u[k] - v[k]) * (u[k] - v[k]), n += v[k] * v[k];
  return std::sqrt(d / n);
}

TEST(KluSetup, KeepsItsPivotsOnABadlyScaledMatrix) {
  const GridSystem g = gridSystem();
  ContextPtr ctx = makeContext();
  MatrixPtr A = makeSparseMatrix(g.p, ctx.get());
  VectorPtr x = makeVector(kN, ctx.get()), b = makeVector(kN, ctx.get());
  LinSolPtr plain = makeKlu(x.get(), A.get(), "amd", ctx.get());  // the unscaled references
  check(SUNLinSolInitialize(plain.get()), "SUNLinSolInitialize");
  const std::vector<double> ref1 = setupAndSolve(plain.get(), A.get(), x.get(), b.get(), 1.0, false);
  LinSolPtr ls = makeKlu(x.get(), A.get(), "amd", ctx.get());
  check(SUNLinSolInitialize(ls.get()), "SUNLinSolInitialize");
  const std::vector<double> ref2 = setupAndSolve(plain.get(), A.get(), x.get(), b.get(), 1.3, false);
  const std::vector<double> x1 = setupAndSolve(ls.get(), A.get(), x.get(), b.get(), 1.0, true);
  EXPECT_EQ(kluFreshFactorizations(ls.get()), 1);
  const std::vector<double> x2 = setupAndSolve(ls.get(), A.get(), x.get(), b.get(), 1.3, true);
  // Precondition: SUNDIALS' setup would have factorised afresh here (rcond < eps^(2/3), condest > eps^(-2/3)).
  sun_klu_common* common = SUNLinSol_KLUGetCommon(ls.get());
  ASSERT_EQ(klu_l_rcond(SUNLinSol_KLUGetSymbolic(ls.get()), SUNLinSol_KLUGetNumeric(ls.get()), common), 1);
  const double eps23 = std::pow(2.220446049250313e-16, 2.0 / 3.0);
  ASSERT_LT(common->rcond, eps23);
  ASSERT_EQ(klu_l_condest(reinterpret_cast<SuiteSparse_long*>(SUNSparseMatrix_IndexPointers(A.get())),
                          SUNSparseMatrix_Data(A.get()), SUNLinSol_KLUGetSymbolic(ls.get()),
                          SUNLinSol_KLUGetNumeric(ls.get()), common), 1);
  ASSERT_GT(common->condest, 1.0 / eps23);
  EXPECT_EQ(kluFreshFactorizations(ls.get()), 1);  // the kept pivots
  EXPECT_EQ(kluFreshFactorizations(plain.get()), 1);
  EXPECT_LT(relativeDifference(x1, ref1), 1e-10);
  EXPECT_LT(relativeDifference(x2, ref2), 1e-10);
  std::cout << "[klu setup] scaled grid: rcond " << common->rcond << ", condest " << common->condest
            << ", solution differences " << relativeDifference(x1, ref1) << ", " << relativeDifference(x2, ref2)
            << "\n";
}

TEST(KluSetup, FactorisesAfreshWhenTheKeptPivotBreaksDown) {
  SparsePattern p{2};
  p.addBlock(0, 2, 0, 2);
  p.finalize();
  ContextPtr ctx = makeContext();
  MatrixPtr A = makeSparseMatrix(p, ctx.get());
  VectorPtr x = makeVector(2, ctx.get()), b = makeVector(2, ctx.get());
  LinSolPtr ls = makeKlu(x.get(), A.get(), "amd", ctx.get());
  check(SUNLinSolInitialize(ls.get()), "SUNLinSolInitialize");
  double* a = SUNSparseMatrix_Data(A.get());
  const auto set = [&](double a00, double a10, double a01, double a11) {
    a[p.slot(0, 0)] = a00, a[p.slot(1, 0)] = a10, a[p.slot(0, 1)] = a01, a[p.slot(1, 1)] = a11;
  };
  set(4, 1, 1, 3);  // diagonally dominant: pivots on the diagonal
  check(SUNLinSolSetup(ls.get(), A.get()), "SUNLinSolSetup");
  set(1e-14, 1, 1, 1);  // the kept pivot a00 = 1e-14 would make u11 = 1 - 1e14
  check(SUNLinSolSetup(ls.get(), A.get()), "SUNLinSolSetup");
  EXPECT_EQ(kluFreshFactorizations(ls.get()), 2);
  double* bb = N_VGetArrayPointer(b.get());
  bb[0] = 1, bb[1] = 2;  // x = (1, 1 - 1e-14) / (1 - 1e-14) ~ (1, 1)
  check(SUNLinSolSolve(ls.get(), A.get(), x.get(), b.get(), 0.0), "SUNLinSolSolve");
  const double* xx = N_VGetArrayPointer(x.get());
  const double det = 1e-14 - 1.0;
  EXPECT_NEAR(xx[0], (1.0 * 1 - 1.0 * 2) / det, 1e-12);
  EXPECT_NEAR(xx[1], (1e-14 * 2 - 1.0 * 1) / det, 1e-12);
}

TEST(SparseLuChoice, AutomaticPackageAndOrderingBySize) {
  static_assert(kUmfpackAutoEquations < kMetisAutoEquations);
  const long small = kUmfpackAutoEquations - 1, large = kMetisAutoEquations;
  const auto is = [](const SparseLu& lu, const char* package, const char* ordering) {
    return lu.package == package && lu.ordering == ordering;
  };
  EXPECT_TRUE(is(chooseSparseLu("auto", "auto", small), "klu", "amd"));
  EXPECT_TRUE(is(chooseSparseLu("auto", "auto", kUmfpackAutoEquations), "umfpack", "amd"));
  EXPECT_TRUE(is(chooseSparseLu("auto", "auto", kMetisAutoEquations - 1), "umfpack", "amd"));
  EXPECT_TRUE(is(chooseSparseLu("auto", "auto", large), "umfpack", "metis"));
  EXPECT_TRUE(is(chooseSparseLu("auto", "amd", large), "umfpack", "amd"));
  EXPECT_TRUE(is(chooseSparseLu("auto", "colamd", large), "klu", "colamd"));  // a KLU-only ordering keeps KLU
  EXPECT_TRUE(is(chooseSparseLu("klu", "auto", large), "klu", "metis"));
  EXPECT_TRUE(is(chooseSparseLu("klu", "auto", small), "klu", "amd"));
  EXPECT_TRUE(is(chooseSparseLu("umfpack", "auto", small), "umfpack", "amd"));
  EXPECT_TRUE(is(chooseSparseLu("umfpack", "metis", small), "umfpack", "metis"));
  EXPECT_TRUE(is(chooseSparseLu("klu", "natural", large), "klu", "natural"));
}

}  // namespace
}  // namespace ibond
