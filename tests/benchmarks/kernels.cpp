// Google Benchmark kernels of the implicit solver (issue 5: "Google Benchmark for kernels"), each on the scaling
// template's agglomerate (scripts/bench_scaling.toml: the default case's materials and models, N primary particles,
// agglomerate radius 50 um (N/150)^(1/3), rig scaled with it) at its generated start state:
//   Rhs/N            System::rhs, the quasi-static right-hand side f(t, y)
//   Jacobian/N       System::jacobian, the analytic sparse Jacobian J = df/dy (CSC values)
//   Factorise/P/N    one factorisation of the IDAS Newton matrix M = J - c_j I (c_j = 1e4 1/s: order 1 at h = 1e-4 s,
//                    the default case's median step) by the sparse LU P (solver.sparse_lu: klu, umfpack), after a
//                    first factorisation outside the timing: KLU's refactorisation with its kept pivots (and its
//                    pivot-growth check, makeKlu), UMFPACK's numeric factorisation with its kept symbolic analysis, i.e. what the
//                    integrator pays per linear setup. Counter lu_nnz = nnz(L) + nnz(U).
//   Factorise/umfpack_mmap/N   the same with glibc's default allocator settings (blocks above its mmap threshold
//                    mapped and unmapped at every factorisation), i.e. before keepLargeBlocksInTheHeap: the
//                    before/after of that setting from one run.
//   Solve/P/N        one solve M x = b with that factorisation; its normwise backward error
//                    |b - M x|_inf / (|M|_inf |x|_inf + |b|_inf) must be below 1e-12 (a backward-stable LU gives a
//                    few times 1e-16), or the benchmark reports an error (so the CTest smoke run checks the
//                    solution, not a time).
//   Schur/N, Factorise/umfpack_reduced/N, Solve/umfpack_reduced/N   the same matrix reduced to its particle block
//                    (schur_reduction.hpp: S = A - B W^-1 C, the bonds' internal variables eliminated): forming S,
//                    UMFPACK's refactorisation of S, and the solve of the FULL system M x = b through S (reduced
//                    right-hand side, S solve, back-substitution of the internal variables), with the same
//                    backward-error check on M. Against Factorise/umfpack and Solve/umfpack of the same run: what
//                    the reduction buys the sparse LU.
//   Factorise/symmetric_reduced/N, Solve/symmetric_reduced/N   the same S by the symmetric preconditioner
//                    (symmetric_preconditioner.hpp: CHOLMOD's supernodal Cholesky of the symmetrised, row-scaled S,
//                    with the row scaling at the start state, where L S is symmetric and the solve exact; the
//                    same backward-error check on M): against the umfpack_reduced pair, what the symmetric
//                    factorisation buys. Counter lu_nnz = 2 nnz(R) - n (R the Cholesky factor, as L + U).
//   Precond/K/N      restarted GMRES on the same matrix (symmetrically scaled to a unit diagonal) with the
//                    preconditioner K: block_jacobi (per particle), boomeramg or boomeramg_systems (hypre's
//                    algebraic multigrid, scalar or with one function per kind of component), ilu (SuperLU's
//                    threshold incomplete LU); to a relative residual of 1e-8 (preconditioners.hpp): one solve,
//                    with counters setup_ms, gmres_iterations and converged (at most 1 000 iterations). Against
//                    Factorise/umfpack + Solve/umfpack of the same run: what a preconditioner without a sparse LU would buy
//                    (block_jacobi and scalar boomeramg at N = 150 and 1000 only, ilu at 150 only;
//                    boomeramg_systems, the systems form of the AMG, also at 10^4).
//   Precond/boomeramg_symmetric_reduced/N   the same GMRES and boomeramg_systems on the matrix the symmetric
//                    preconditioner factorises (A = -(L S + (L S)^T) / 2 of the reduced S, scaled to a unit
//                    diagonal): against Factorise|Solve/symmetric_reduced of the same run, what the AMG would buy
//                    there (N = 150, 1000, 10^4).
// N = 150 (the default case's agglomerate), 1000 and 10^4 (UMFPACK only: one KLU factorisation of the N = 10^4
// matrix did not end within 6 minutes, README "Linear algebra"). OPENBLAS_NUM_THREADS sets UMFPACK's BLAS threads.
// scripts/bench (variant kernels) runs this and reports the ratios umfpack / klu per N from one run.
#include <benchmark/benchmark.h>
#include <fmt/core.h>
#include <mpi.h>

#include <sunmatrix/sunmatrix_sparse.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/agglomerate_input.hpp"
#include "io/case.hpp"
#include "io/setup.hpp"
#include "solver/sundials_handles.hpp"
#include "solver/system.hpp"
#include "solver/symmetric_preconditioner.hpp"
#include "solver/umfpack_solver.hpp"
#include "../scaling_template_case.hpp"
#include "preconditioners.hpp"
#include "schur_reduction.hpp"

namespace ibond {
namespace {

constexpr double kCj = 1e4;  // 1/s

/// The scaling template with N particles, its system and start state (built once per N).
struct Fixture {
  Agglomerate agglomerate;
  std::unique_ptr<System> sys;
  double t0 = 0;
  std::vector<double> y, f, jac;
};

Fixture& fixture(int n) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[n];
  if (slot) return *slot;
  const Case c = scalingTemplateCase(n, "kernels");
  auto fx = std::make_unique<Fixture>();
  fx->agglomerate = loadAgglomerate(c);
  const Setup setup = makeSetup(c, fx->agglomerate);
  fx->sys = std::make_unique<System>(fx->agglomerate, setup.config);
  const Segment& first = setup.segments.front();
  fx->t0 = first.t_start;
  fx->sys->plate() = {first.t_start, first.d_start, first.v};  // the plate at the preload, as Simulation sets it
  fx->y.resize(fx->sys->size());
  fx->f.resize(fx->sys->size());
  fx->jac.resize(fx->sys->pattern().nnz());
  fx->sys->initialState(fx->y.data());
  slot = std::move(fx);
  return *slot;
}

void setCounters(benchmark::State& st, const Fixture& fx) {
  st.counters["particles"] = double(fx.sys->numParticles());
  st.counters["equations"] = double(fx.sys->size());
  st.counters["jacobian_nnz"] = double(fx.sys->pattern().nnz());
}

void Rhs(benchmark::State& st) {
  Fixture& fx = fixture(int(st.range(0)));
  for (auto _ : st) {
    fx.sys->rhs(fx.t0, fx.y.data(), fx.f.data());
    benchmark::DoNotOptimize(fx.f.data());
  }
  setCounters(st, fx);
}

void Jacobian(benchmark::State& st) {
  Fixture& fx = fixture(int(st.range(0)));
  for (auto _ : st) {
    fx.sys->jacobian(fx.t0, fx.y.data(), fx.jac.data());
    benchmark::DoNotOptimize(fx.jac.data());
  }
  setCounters(st, fx);
}

/// The Newton matrix M = J - c_j I of the fixture, its sparse LU (factorised once) and a right-hand side.
struct Factored {
  Timers timers;  // the timed solver books into it (it must outlive the solver)
  ContextPtr ctx = makeContext();
  MatrixPtr A;
  VectorPtr x, b;
  LinSolPtr ls;
  long lu_nnz = -1;
};

/// M = J - c_j I of the fixture into F->A, and the right-hand side F->b (not factorised).
void newtonMatrix(Fixture& fx, Factored& F) {
  const SparsePattern& p = fx.sys->pattern();
  fx.sys->jacobian(fx.t0, fx.y.data(), fx.jac.data());
  F.A = makeSparseMatrix(p, F.ctx.get());
  double* v = SUNSparseMatrix_Data(F.A.get());
  std::copy(fx.jac.begin(), fx.jac.end(), v);
  for (Index c = 0; c < p.size(); ++c) v[p.slot(c, c)] -= kCj;
  F.x = makeVector(p.size(), F.ctx.get());
  F.b = makeVector(p.size(), F.ctx.get());
  double* bb = N_VGetArrayPointer(F.b.get());
  for (Index k = 0; k < p.size(); ++k) bb[k] = std::sin(0.37 * double(k)) + 0.1;
}

std::unique_ptr<Factored> factored(Fixture& fx, const std::string& package, benchmark::State& st) {
  auto F = std::make_unique<Factored>();
  newtonMatrix(fx, *F);
  F->ls = makeTimedSolver(makeSparseLu(F->x.get(), F->A.get(), {package, "amd"}, F->ctx.get()), &F->timers,
                          F->ctx.get());
  if (SUNLinSolInitialize(F->ls.get()) != 0 || SUNLinSolSetup(F->ls.get(), F->A.get()) != 0) {
    st.SkipWithError("the first factorisation failed");
    return nullptr;
  }
  F->lu_nnz = F->timers.klu_lu_nnz_max;
  return F;
}

/// The normwise backward error |b - M x|_inf / (|M|_inf |x|_inf + |b|_inf) of the solve in F.
double backwardError(const Factored& F) {
  const SUNMatrix A = F.A.get();
  const Index n = SUNSparseMatrix_Columns(A);
  const sunindextype* cp = SUNSparseMatrix_IndexPointers(A);
  const sunindextype* ri = SUNSparseMatrix_IndexValues(A);
  const double* v = SUNSparseMatrix_Data(A);
  const double* x = N_VGetArrayPointer(F.x.get());
  const double* b = N_VGetArrayPointer(F.b.get());
  std::vector<double> r(b, b + n), row_sum(n, 0.0);
  for (Index c = 0; c < n; ++c)
    for (sunindextype k = cp[c]; k < cp[c + 1]; ++k) r[ri[k]] -= v[k] * x[c], row_sum[ri[k]] += std::abs(v[k]);
  double rn = 0, mn = 0, xn = 0, bn = 0;
  for (Index k = 0; k < n; ++k)
    rn = std::max(rn, std::abs(r[k])), mn = std::max(mn, row_sum[k]), xn = std::max(xn, std::abs(x[k])),
    bn = std::max(bn, std::abs(b[k]));
  return rn / (mn * xn + bn);
}

void Factorise(benchmark::State& st, const std::string& package) {
  Fixture& fx = fixture(int(st.range(0)));
  const bool mmap = package == "umfpack_mmap";
  auto F = factored(fx, mmap ? "umfpack" : package, st);
  if (!F) return;
  if (mmap) keepLargeBlocksInTheHeap(false);  // glibc's defaults for this variant (makeUmfpack set the heap)
  for (auto _ : st)
    if (SUNLinSolSetup(F->ls.get(), F->A.get()) != 0) st.SkipWithError("factorisation failed");
  if (mmap) keepLargeBlocksInTheHeap(true);
  setCounters(st, fx);
  st.counters["lu_nnz"] = double(F->lu_nnz);
}

void Solve(benchmark::State& st, const std::string& package) {
  Fixture& fx = fixture(int(st.range(0)));
  auto F = factored(fx, package, st);
  if (!F) return;
  for (auto _ : st)
    if (SUNLinSolSolve(F->ls.get(), F->A.get(), F->x.get(), F->b.get(), 0.0) != 0) st.SkipWithError("solve failed");
  const double r = backwardError(*F);
  if (!(r < 1e-12)) st.SkipWithError(("backward error " + fmt::format("{:.3g}", r) + " above 1e-12").c_str());
  setCounters(st, fx);
  st.counters["lu_nnz"] = double(F->lu_nnz);
  st.counters["backward_error"] = r;
}

/// The full Newton matrix (F.A, F.x, F.b) and its reduction to the particle block, S factorised by UMFPACK.
struct ReducedFactored {
  Factored full;  // A = M, x, b of the full system (M itself is not factorised)
  SymmetricScaling scaling;  // symmetric: the row scaling at the fixture's state
  std::unique_ptr<SchurReduction> R;
  Timers timers;
  MatrixPtr S;
  VectorPtr xs, bs;
  LinSolPtr ls;
  long lu_nnz = -1;
  void copyValues() { std::copy(R->S.valuePtr(), R->S.valuePtr() + R->S.nonZeros(), SUNSparseMatrix_Data(S.get())); }
};

std::unique_ptr<ReducedFactored> reducedFactored(Fixture& fx, benchmark::State& st, bool symmetric = false) {
  auto F = std::make_unique<ReducedFactored>();
  newtonMatrix(fx, F->full);
  const SUNMatrix A = F->full.A.get();
  const Index n = SUNSparseMatrix_Columns(A), ns = fx.sys->fastComponents();
  F->R = std::make_unique<SchurReduction>(n, ns, SUNSparseMatrix_IndexPointers(A), SUNSparseMatrix_IndexValues(A),
                                          SUNSparseMatrix_Data(A));
  const auto& S = F->R->S;
  SUNContext ctx = F->full.ctx.get();
  F->S = makeSparseMatrix(SparsePattern(ns, {S.outerIndexPtr(), S.outerIndexPtr() + ns + 1},
                                        {S.innerIndexPtr(), S.innerIndexPtr() + S.nonZeros()}),
                          ctx);
  F->copyValues();
  F->xs = makeVector(ns, ctx);
  F->bs = makeVector(ns, ctx);
  if (symmetric) {
    F->scaling = {fx.sys->numParticles(), std::vector<double>(36 * std::size_t(fx.sys->numParticles()))};
    fx.sys->symmetricRowScaling(fx.y.data(), F->scaling.blocks.data());
  }
  const SparseLu lu{"umfpack", ns >= kMetisAutoEquations ? "metis" : "amd"};
  F->ls = makeTimedSolver(symmetric ? makeSymmetricPreconditioner(F->S.get(), &F->scaling, lu, ctx)
                                    : makeSparseLu(F->xs.get(), F->S.get(), lu, ctx),
                          &F->timers, ctx);
  if (SUNLinSolInitialize(F->ls.get()) != 0 || SUNLinSolSetup(F->ls.get(), F->S.get()) != 0) {
    st.SkipWithError("the first factorisation of S failed");
    return nullptr;
  }
  F->lu_nnz = F->timers.klu_lu_nnz_max;
  return F;
}

void Schur(benchmark::State& st) {
  Fixture& fx = fixture(int(st.range(0)));
  auto F = reducedFactored(fx, st);
  if (!F) return;
  for (auto _ : st) {
    F->R->assemble();
    F->copyValues();
    benchmark::DoNotOptimize(SUNSparseMatrix_Data(F->S.get()));
  }
  setCounters(st, fx);
  st.counters["reduced_equations"] = double(F->R->S.rows());
  st.counters["reduced_nnz"] = double(F->R->S.nonZeros());
}

void FactoriseReduced(benchmark::State& st, bool symmetric) {
  Fixture& fx = fixture(int(st.range(0)));
  auto F = reducedFactored(fx, st, symmetric);
  if (!F) return;
  for (auto _ : st)
    if (SUNLinSolSetup(F->ls.get(), F->S.get()) != 0) st.SkipWithError("factorisation of S failed");
  setCounters(st, fx);
  st.counters["lu_nnz"] = double(F->lu_nnz);
}

void SolveReduced(benchmark::State& st, bool symmetric) {
  Fixture& fx = fixture(int(st.range(0)));
  auto F = reducedFactored(fx, st, symmetric);
  if (!F) return;
  const double* b = N_VGetArrayPointer(F->full.b.get());
  double* x = N_VGetArrayPointer(F->full.x.get());
  double* bs = N_VGetArrayPointer(F->bs.get());
  const double* xs = N_VGetArrayPointer(F->xs.get());
  const Index ns = F->R->S.rows();
  for (auto _ : st) {
    F->R->forward(b, bs);
    if (SUNLinSolSolve(F->ls.get(), F->S.get(), F->xs.get(), F->bs.get(), 0.0) != 0) st.SkipWithError("solve failed");
    std::copy(xs, xs + ns, x);
    F->R->back(x);
  }
  const double r = backwardError(F->full);
  if (!(r < 1e-12)) st.SkipWithError(("backward error " + fmt::format("{:.3g}", r) + " above 1e-12").c_str());
  setCounters(st, fx);
  st.counters["lu_nnz"] = double(F->lu_nnz);
  st.counters["backward_error"] = r;
}

/// The timed GMRES solve of S z = c preconditioned by P (set up in setup_s seconds) and its counters. Reports an
/// error when the residual recomputed from z disagrees with SPGMR's (a wrong matrix-vector product or
/// preconditioner plumbing), not when GMRES does not converge: that is the measurement (counter converged).
void timeGmres(benchmark::State& st, const Fixture& fx, const ScaledSystem& S,
               std::function<void(const double*, double*)> P, double setup_s) {
  PreconditionedGmres gmres(S, std::move(P));
  KrylovResult r;
  for (auto _ : st) r = gmres.solve();
  if (!(r.true_residual <= 10 * std::max(r.reported_residual, PreconditionedGmres::kTol)))
    st.SkipWithError(fmt::format("GMRES residual {:.3g} recomputed, {:.3g} reported ({} iterations, flag {})",
                                 r.true_residual, r.reported_residual, r.iterations, r.flag).c_str());
  setCounters(st, fx);
  st.counters["setup_ms"] = 1e3 * setup_s;
  st.counters["gmres_iterations"] = double(r.iterations);
  st.counters["converged"] = r.converged ? 1.0 : 0.0;
  st.counters["relative_residual"] = r.true_residual;
}

/// GMRES on the scaled Newton matrix with the preconditioner `kind` (preconditioners.hpp); the timing is one
/// solve from z = 0 with the preconditioner set up once (its setup time is the counter setup_ms); a failing
/// preconditioner is reported as an error (Precond).
void PrecondRun(benchmark::State& st, const std::string& kind) {
  Fixture& fx = fixture(int(st.range(0)));
  Factored F;
  newtonMatrix(fx, F);
  const SUNMatrix A = F.A.get();
  const ScaledSystem S(SUNSparseMatrix_Columns(A), SUNSparseMatrix_IndexPointers(A),
                       SUNSparseMatrix_IndexValues(A), SUNSparseMatrix_Data(A), N_VGetArrayPointer(F.b.get()));
  std::unique_ptr<BlockJacobi> bj;
  std::unique_ptr<BoomerAmg> amg;
  std::unique_ptr<SuperluIlu> ilu;
  std::function<void(const double*, double*)> P;
  const auto t0 = std::chrono::steady_clock::now();
  if (kind == "block_jacobi") {
    bj = std::make_unique<BlockJacobi>(S, fx.sys->numParticles(), fx.sys->dofs());
    P = [&bj](const double* r, double* z) { bj->apply(r, z); };
  } else if (kind == "ilu") {
    ilu = std::make_unique<SuperluIlu>(S);
    P = [&ilu](const double* r, double* z) { ilu->apply(r, z); };
  } else if (kind == "boomeramg_systems") {
    const Index np6 = Index(fx.sys->numParticles()) * fx.sys->dofs();
    std::vector<HYPRE_Int> fn(S.n);
    for (Index k = 0; k < S.n; ++k) fn[k] = HYPRE_Int((k < np6 ? k : k - np6) % 6);
    amg = std::make_unique<BoomerAmg>(S, 6, fn);
    P = [&amg](const double* r, double* z) { amg->apply(r, z); };
  } else if (kind == "boomeramg") {
    amg = std::make_unique<BoomerAmg>(S);
    P = [&amg](const double* r, double* z) { amg->apply(r, z); };
  } else {
    throw std::invalid_argument("Precond: no preconditioner '" + kind + "'");
  }
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  timeGmres(st, fx, S, P, setup_s);
  if (ilu) st.counters["lu_nnz"] = double(ilu->luNnz());
}

/// The Precond measurement on the particle block, symmetrised: A = -(L S + (L S)^T) / 2, with S = M_xx -
/// M_xw M_ww^-1 M_wx the Schur complement of M (schur_reduction.hpp; the matrix the integrator factorises) and L
/// the block-diagonal row scaling of the symmetric preconditioner (System::symmetricRowScaling,
/// symmetric_preconditioner.hpp): the matrix that preconditioner factorises by CHOLMOD (kernels
/// Factorise|Solve/symmetric_reduced). Right-hand side: the particle rows of M's. Preconditioner: boomeramg_systems
/// on A (6 functions: x, y, z, g1, g2, g3 of a particle). Measured and not kept (README "Linear algebra"): the
/// V-cycle on the unsymmetric S itself (GMRES's recursive and recomputed residuals 200x apart at N = 150), and
/// nodal coarsening with the three rigid rotations as interpolation vectors (HYPRE_BoomerAMGSetInterpVectors, GM-2,
/// q_max 4: 26 / 30 iterations instead of 32 / 40 at N = 150 / 1 000, NaN at N = 10^4).
void PrecondReducedRun(benchmark::State& st) {
  Fixture& fx = fixture(int(st.range(0)));
  Factored F;
  newtonMatrix(fx, F);
  const SUNMatrix M = F.A.get();
  const Index n = SUNSparseMatrix_Columns(M), ns = fx.sys->fastComponents();
  const int np = fx.sys->numParticles();
  if (fx.sys->dofs() != 6 || ns != Index(np) * 6)
    throw std::invalid_argument("Precond/boomeramg_symmetric_reduced: needs the quasi-static layout");
  const SchurReduction R(n, ns, SUNSparseMatrix_IndexPointers(M), SUNSparseMatrix_IndexValues(M),
                         SUNSparseMatrix_Data(M));
  std::vector<double> blocks(36 * std::size_t(np));
  fx.sys->symmetricRowScaling(fx.y.data(), blocks.data());
  std::vector<Eigen::Triplet<double, std::int64_t>> tl;
  for (int p = 0; p < np; ++p)
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) tl.emplace_back(6 * p + i, 6 * p + j, blocks[36 * std::size_t(p) + 6 * i + j]);
  SchurReduction::Sparse L(ns, ns);
  L.setFromTriplets(tl.begin(), tl.end());
  const SchurReduction::Sparse LS = L * R.S;
  // -A, so that ScaledSystem (which negates, for M's negative diagonal) holds D^-1/2 A D^-1/2.
  SchurReduction::Sparse negA = 0.5 * (SchurReduction::Sparse(LS.transpose()) + LS);
  negA.makeCompressed();
  const ScaledSystem S(ns, negA.outerIndexPtr(), negA.innerIndexPtr(), negA.valuePtr(), N_VGetArrayPointer(F.b.get()));
  std::vector<HYPRE_Int> fn(ns);
  for (Index k = 0; k < ns; ++k) fn[k] = HYPRE_Int(k % 6);
  const auto t0 = std::chrono::steady_clock::now();
  BoomerAmg amg(S, 6, fn);
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  timeGmres(st, fx, S, [&amg](const double* r, double* z) { amg.apply(r, z); }, setup_s);
  st.counters["reduced_equations"] = double(ns);
}

/// A kernel whose set-up or preconditioner throws reports the message as the benchmark's error.
void Precond(benchmark::State& st, const std::string& kind) {
  try {
    if (kind == "boomeramg_symmetric_reduced")
      PrecondReducedRun(st);
    else
      PrecondRun(st, kind);
  } catch (const std::exception& e) {
    st.SkipWithError(e.what());
  }
}

BENCHMARK(Rhs)->Arg(150)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(Jacobian)->Arg(150)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Factorise, klu, std::string("klu"))->Arg(150)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Factorise, umfpack, std::string("umfpack"))
    ->Arg(150)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Factorise, umfpack_mmap, std::string("umfpack_mmap"))->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Solve, klu, std::string("klu"))->Arg(150)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Solve, umfpack, std::string("umfpack"))
    ->Arg(150)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(Schur)->Arg(150)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FactoriseReduced, umfpack, false)->Name("Factorise/umfpack_reduced")->Arg(150)->Arg(1000)
    ->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(SolveReduced, umfpack, false)->Name("Solve/umfpack_reduced")->Arg(150)->Arg(1000)->Arg(10000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(FactoriseReduced, symmetric, true)->Name("Factorise/symmetric_reduced")->Arg(150)->Arg(1000)
    ->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(SolveReduced, symmetric, true)->Name("Solve/symmetric_reduced")->Arg(150)->Arg(1000)
    ->Arg(10000)->Unit(benchmark::kMillisecond);
// Not at N = 10^4: neither converged there in 1 000 iterations (59.6 s and 90.0 s, README "Linear algebra").
BENCHMARK_CAPTURE(Precond, block_jacobi, std::string("block_jacobi"))->Arg(150)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Precond, boomeramg, std::string("boomeramg"))->Arg(150)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Precond, boomeramg_systems, std::string("boomeramg_systems"))
    ->Arg(150)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Precond, boomeramg_symmetric_reduced, std::string("boomeramg_symmetric_reduced"))
    ->Arg(150)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
// At N = 150 only: at N = 1000 the ILU is unstable (GMRES's recursive residual reached 0 after 432 iterations while
// the recomputed one was 2.2, which this benchmark reports as an error), README "Linear algebra".
BENCHMARK_CAPTURE(Precond, ilu, std::string("ilu"))->Arg(150)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ibond

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);  // hypre's BoomerAMG (Precond/boomeramg) runs on MPI_COMM_WORLD, here one process
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    MPI_Finalize();
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  MPI_Finalize();
  return 0;
}
