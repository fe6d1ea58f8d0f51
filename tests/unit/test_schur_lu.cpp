// The Schur-reduced Newton solve (src/solver/schur_lu.hpp) against the sparse LU of the whole Newton matrix:
//  - on the N = 150 scaling-template agglomerate (the default case's: Maxwell bonds, 6 internal variables per
//    bond) at its start state, in the quasi-static mode with IDAS' matrix M = J - c_j I (c_j = 1e4 1/s: order 1
//    at h = 1e-4 s) and in the inertial mode with CVODES' M = I - gamma J (gamma = 1e-8 s): for a random right-hand
//    side, the solution through S (with KLU and with UMFPACK under it) has a normwise backward error
//    |b - M x|_inf / (|M|_inf |x|_inf + |b|_inf) below 1e-12 on the FULL matrix (a backward-stable LU gives a few
//    1e-16), and agrees with KLU's solve of M itself to 1e-8 of |x|_inf; S has ns equations and the entries of
//    A's block (the bond products add none); the right-hand side vector may be the solution vector;
//  - schurApplies: true for Maxwell bonds, false without internal variables (elastic bonds) and for Burgers
//    bonds (two coupled internal variables per mode: a W that is not diagonal) — there the integrators factorise
//    the whole matrix;
//  - a zero W_kk makes the setup fail recoverably (SUNLS_LUFACT_FAIL), as a zero pivot does;
//  - the symmetric preconditioner (symmetric_preconditioner.hpp) under the same reduction: at the start state, where
//    the loads balance and L S is symmetric, its Cholesky solve is the exact solve (the same 1e-12 backward error
//    and 1e-8 agreement with KLU on M); with M = J + c I (c = 1e4 1/s, so -L S = Hess U - c L is indefinite) the
//    Cholesky factorisation fails and the setup falls back to the sparse LU of S, again exact; and
//    System::symmetrisable holds for the quasi-static Maxwell system only (not inertial, not with friction).
#include <gtest/gtest.h>

#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <vector>

#include "../scaling_template_case.hpp"
#include "io/agglomerate_input.hpp"
#include "io/setup.hpp"
#include "solver/schur_lu.hpp"
#include "solver/symmetric_preconditioner.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

struct NewtonSystem {
  Case c;
  Agglomerate a;
  std::unique_ptr<System> sys;
};

NewtonSystem makeSystem(std::vector<CaseOverride> o) {
  const Case base = scalingTemplateCase(150, "test");
  std::vector<CaseOverride> all = base.overrides;
  all.insert(all.end(), o.begin(), o.end());
  NewtonSystem s{readCase(base.file, all), {}, nullptr};
  s.a = loadAgglomerate(s.c);
  const ibond::Setup setup = makeSetup(s.c, s.a);
  s.sys = std::make_unique<System>(s.a, setup.config);
  const Segment& first = setup.segments.front();
  s.sys->plate() = {first.t_start, first.d_start, first.v};
  return s;
}

/// M = diag_scale * (alpha I + beta J) on J's pattern, at the start state.
MatrixPtr newtonMatrix(System& sys, double alpha, double beta, SUNContext ctx) {
  std::vector<double> y(sys.size());
  sys.initialState(y.data());
  std::vector<double> jac(sys.pattern().nnz());
  sys.jacobian(0.0, y.data(), jac.data());
  MatrixPtr M = makeSparseMatrix(sys.pattern(), ctx);
  double* v = SUNSparseMatrix_Data(M.get());
  const auto diag = sys.pattern().diagonalSlots();
  for (std::size_t k = 0; k < jac.size(); ++k) v[k] = beta * jac[k];
  for (Index d : diag) v[d] += alpha;
  return M;
}

double backwardError(SUNMatrix M, const std::vector<double>& x, const std::vector<double>& b) {
  const Index n = SUNSparseMatrix_Columns(M);
  const sunindextype* cp = SUNSparseMatrix_IndexPointers(M);
  const sunindextype* ri = SUNSparseMatrix_IndexValues(M);
  const double* v = SUNSparseMatrix_Data(M);
  std::vector<double> r(b), rowsum(n, 0.0);
  for (Index c = 0; c < n; ++c)
    for (Index k = cp[c]; k < cp[c + 1]; ++k) r[ri[k]] -= v[k] * x[c], rowsum[ri[k]] += std::abs(v[k]);
  const auto inf = [](const std::vector<double>& u) {
    double m = 0;
    for (double e : u) m = std::max(m, std::abs(e));
    return m;
  };
  return inf(r) / (inf(rowsum) * inf(x) + inf(b));
}

/// n values uniform in [-1, 1] (a right-hand side).
std::vector<double> randomVector(Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> b(n);
  for (double& e : b) e = u(rng);
  return b;
}

/// x with M x = b by the solver ls (initialised and set up on M here).
std::vector<double> solveBy(SUNLinearSolver ls, SUNMatrix M, const std::vector<double>& b, SUNContext ctx) {
  const Index n = Index(b.size());
  VectorPtr xv = makeVector(n, ctx), bv = makeVector(n, ctx);
  std::copy(b.begin(), b.end(), N_VGetArrayPointer(bv.get()));
  EXPECT_EQ(SUNLinSolInitialize(ls), 0);
  EXPECT_EQ(SUNLinSolSetup(ls, M), 0);
  EXPECT_EQ(SUNLinSolSolve(ls, M, xv.get(), bv.get(), 0.0), 0);
  const double* x = N_VGetArrayPointer(xv.get());
  return {x, x + n};
}

/// The reference solution of M x = b: KLU on the whole matrix.
std::vector<double> kluSolve(SUNMatrix M, const std::vector<double>& b, SUNContext ctx) {
  VectorPtr tmpl = makeVector(Index(b.size()), ctx);
  LinSolPtr full = makeSparseLu(tmpl.get(), M, {"klu", "amd"}, ctx);
  return solveBy(full.get(), M, b, ctx);
}

void expectSchurSolvesTheFullSystem(System& sys, double alpha, double beta) {
  ContextPtr ctx = makeContext();
  const Index n = sys.size(), ns = sys.fastComponents();
  ASSERT_TRUE(schurApplies(sys.pattern(), ns));
  MatrixPtr M = newtonMatrix(sys, alpha, beta, ctx.get());
  const std::vector<double> b = randomVector(n, 11);
  const std::vector<double> xref = kluSolve(M.get(), b, ctx.get());
  VectorPtr xv = makeVector(n, ctx.get());
  double xmax = 0;
  for (double e : xref) xmax = std::max(xmax, std::abs(e));
  for (const SparseLu& lu : {SparseLu{"klu", "amd"}, SparseLu{"umfpack", "metis"}}) {
    LinSolPtr schur = makeSchurLu(M.get(), ns, lu, ctx.get());
    ASSERT_EQ(SUNLinSolInitialize(schur.get()), 0);
    ASSERT_EQ(SUNLinSolSetup(schur.get(), M.get()), 0) << lu.package;
    const SUNMatrix S = schurReducedMatrix(schur.get());
    ASSERT_NE(S, nullptr);
    EXPECT_EQ(SUNSparseMatrix_Columns(S), ns);
    Index block_nnz = 0;  // entries of A, the fast block of M
    for (Index c = 0; c < ns; ++c)
      for (Index k = sys.pattern().colPtr()[c]; k < sys.pattern().colPtr()[c + 1]; ++k) block_nnz += sys.pattern().rowIdx()[k] < ns;
    EXPECT_EQ(SUNSparseMatrix_IndexPointers(S)[ns], block_nnz);
    // in place: x and b the same vector
    std::copy(b.begin(), b.end(), N_VGetArrayPointer(xv.get()));
    ASSERT_EQ(SUNLinSolSolve(schur.get(), M.get(), xv.get(), xv.get(), 0.0), 0) << lu.package;
    const double* xs = N_VGetArrayPointer(xv.get());
    const std::vector<double> x(xs, xs + n);
    const double be = backwardError(M.get(), x, b);
    double dmax = 0;
    for (Index k = 0; k < n; ++k) dmax = std::max(dmax, std::abs(x[k] - xref[k]));
    std::cout << "[schur " << lu.package << "] n = " << n << ", ns = " << ns << ", backward error " << be
              << ", |x - x_full|_inf / |x|_inf = " << dmax / xmax << "\n";
    EXPECT_LT(be, 1e-12) << lu.package;
    EXPECT_LT(dmax, 1e-8 * xmax) << lu.package;
  }
}

TEST(SchurLu, SolvesTheQuasiStaticNewtonSystem) {
  NewtonSystem s = makeSystem({});
  ASSERT_EQ(s.sys->size() - s.sys->fastComponents(), 6 * Index(s.sys->numBonds()));
  expectSchurSolvesTheFullSystem(*s.sys, -1e4, 1.0);  // IDAS: J - c_j I
}

TEST(SchurLu, SolvesTheInertialNewtonSystem) {
  NewtonSystem s = makeSystem({{"solver.mode", std::string("inertial"), "test"}});
  expectSchurSolvesTheFullSystem(*s.sys, 1.0, -1e-8);  // CVODES: I - gamma J
}

TEST(SchurLu, AppliesOnlyToADiagonalInternalBlock) {
  NewtonSystem maxwell = makeSystem({});
  EXPECT_TRUE(schurApplies(maxwell.sys->pattern(), maxwell.sys->fastComponents()));
  NewtonSystem elastic = makeSystem({{"bond.model", std::string("elastic"), "test"}});
  EXPECT_EQ(elastic.sys->fastComponents(), elastic.sys->size());
  EXPECT_FALSE(schurApplies(elastic.sys->pattern(), elastic.sys->fastComponents()));
  NewtonSystem burgers = makeSystem({{"bond.model", std::string("burgers"), "test"}});
  EXPECT_LT(burgers.sys->fastComponents(), burgers.sys->size());
  EXPECT_FALSE(schurApplies(burgers.sys->pattern(), burgers.sys->fastComponents()));
  ContextPtr ctx = makeContext();
  MatrixPtr M = newtonMatrix(*burgers.sys, -1e4, 1.0, ctx.get());
  EXPECT_THROW(makeSchurLu(M.get(), burgers.sys->fastComponents(), {"klu", "amd"}, ctx.get()), SolverError);
}

TEST(SchurLu, AZeroInternalDiagonalIsARecoverableFailure) {
  NewtonSystem s = makeSystem({});
  ContextPtr ctx = makeContext();
  MatrixPtr M = newtonMatrix(*s.sys, -1e4, 1.0, ctx.get());
  const Index ns = s.sys->fastComponents();
  LinSolPtr schur = makeSchurLu(M.get(), ns, {"klu", "amd"}, ctx.get());
  ASSERT_EQ(SUNLinSolInitialize(schur.get()), 0);
  ASSERT_EQ(SUNLinSolSetup(schur.get(), M.get()), 0);
  SUNSparseMatrix_Data(M.get())[s.sys->pattern().diagonalSlots()[ns + 3]] = 0.0;
  EXPECT_EQ(SUNLinSolSetup(schur.get(), M.get()), SUNLS_LUFACT_FAIL);
}

/// Solves M x = b for a random b through the Schur reduction with the symmetric preconditioner under it; returns
/// its fallbacks. Expects the exact solution (KLU on the whole M) to 1e-8 of |x|_inf and a backward error < 1e-12.
long expectSymmetricSolve(System& sys, double alpha) {
  ContextPtr ctx = makeContext();
  const Index n = sys.size(), ns = sys.fastComponents();
  EXPECT_TRUE(sys.symmetrisable());
  MatrixPtr M = newtonMatrix(sys, alpha, 1.0, ctx.get());
  std::vector<double> y(n);
  sys.initialState(y.data());
  SymmetricScaling scaling{sys.numParticles(), std::vector<double>(36 * std::size_t(sys.numParticles()))};
  sys.symmetricRowScaling(y.data(), scaling.blocks.data());
  const std::vector<double> b = randomVector(n, 5);
  const std::vector<double> xref = kluSolve(M.get(), b, ctx.get());
  LinSolPtr sym = makeSchurLu(M.get(), ns, {"umfpack", "amd"}, ctx.get(), &scaling);
  const std::vector<double> x = solveBy(sym.get(), M.get(), b, ctx.get());
  double xmax = 0, dmax = 0;
  for (Index k = 0; k < n; ++k) {
    xmax = std::max(xmax, std::abs(xref[k]));
    dmax = std::max(dmax, std::abs(x[k] - xref[k]));
  }
  const SUNLinearSolver inner = schurInnerSolver(sym.get());
  const double be = backwardError(M.get(), x, b);
  std::cout << "[schur symmetric] alpha " << alpha << ": backward error " << be << ", |x - x_full|_inf / |x|_inf = "
            << dmax / xmax << ", nnz(R) " << symmetricFactorNonzeros(inner) << ", fallbacks "
            << symmetricFallbacks(inner) << "\n";
  EXPECT_LT(be, 1e-12);
  EXPECT_LT(dmax, 1e-8 * xmax);
  return symmetricFallbacks(inner);
}

TEST(SchurLu, SymmetricPreconditionerIsExactAtEquilibrium) {
  NewtonSystem s = makeSystem({});
  EXPECT_EQ(expectSymmetricSolve(*s.sys, -1e4), 0);  // IDAS: J - c_j I, by Cholesky
}

TEST(SchurLu, SymmetricPreconditionerFallsBackWhereNotPositiveDefinite) {
  NewtonSystem s = makeSystem({});
  EXPECT_EQ(expectSymmetricSolve(*s.sys, +1e4), 1);  // J + c I: the LU of S
}

TEST(SchurLu, SymmetrisableOnlyWhereTheLawsAllow) {
  EXPECT_TRUE(makeSystem({}).sys->symmetrisable());
  EXPECT_FALSE(makeSystem({{"solver.mode", std::string("inertial"), "test"}}).sys->symmetrisable());
  EXPECT_FALSE(makeSystem({{"contact.model", std::string("hertz_mindlin"), "test"},
                           {"solver.remove_loose_particles", std::string("false"), "test"}})
                   .sys->symmetrisable());
}

}  // namespace
}  // namespace ibond
