// Verification: the two linear solvers of the quasi-static IDAS integrator (solver.linear_solver) give the same
// run. "klu" factorises the Newton matrix J - c_j I at every linear setup; "gmres" solves the same Newton
// systems by GMRES on the exact operator, preconditioned by a KLU factorisation kept across steps
// (ida_integrator.cpp). Both converge Newton to the same tolerance, so their curves may differ only at the level
// of the integration error (rtol 1e-6 on the Maxwell variables, different step sequences): on
// tests/input/qs_vs_inertial.toml (load, Maxwell hold, unload) the plate-force curves must agree within 1e-3 of
// the peak force at every sample, the accuracy asked of the quasi-static formulation itself
// (test_qs_vs_inertial.cpp; measured here: 7e-5, printed), and the gmres run must factorise less often than
// there are steps (the point of it; measured 16 factorisations for 103 steps, against 32 for 126 with klu).
// The sparse LU (solver.sparse_lu): UMFPACK in place of KLU, on both paths, factorises the same matrices, so the
// run may differ only by round-off and its consequences on the step sequence: the same 1e-3 of the peak (measured:
// 9.4e-6 on the klu path, 9.6e-5 on the gmres path), and the run records the package it used. The symmetric
// preconditioner of the gmres path (solver.preconditioner) against the LU one: the same 1e-3 of the peak.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "io/agglomerate_input.hpp"
#include "io/case.hpp"
#include "io/setup.hpp"
#include "solver/settle.hpp"
#include "solver/simulation.hpp"

namespace ibond {
namespace {

RunResult runWith(const std::string& linear_solver, const std::string& sparse_lu = "auto",
                  const std::string& preconditioner = "auto") {
  Case c = readCase(std::filesystem::path(IBOND_SOURCE_DIR) / "tests" / "input" / "qs_vs_inertial.toml");
  c.solver.linear_solver = linear_solver;
  c.solver.sparse_lu = sparse_lu;
  c.solver.preconditioner = preconditioner;
  const Agglomerate a = loadAgglomerate(c);
  const ibond::Setup setup = makeSetup(c, a);
  System sys(a, setup.config);
  return runSimulation(sys, setup.segments, RunSettings{c.solver, c.output.samples_per_segment, false, {}});
}

TEST(LinearSolvers, GmresMatchesKlu) {
  const RunResult k = runWith("klu"), g = runWith("gmres");
  ASSERT_EQ(k.samples.size(), g.samples.size());
  double peak = 0, worst = 0;
  for (const Sample& s : k.samples) peak = std::max(peak, s.m.plate_force_N);
  ASSERT_GT(peak, 0);
  for (std::size_t i = 0; i < k.samples.size(); ++i) {
    ASSERT_NEAR(k.samples[i].t, g.samples[i].t, 1e-12);
    worst = std::max(worst, std::abs(k.samples[i].m.plate_force_N - g.samples[i].m.plate_force_N));
  }
  std::cout << "[linear solvers] worst plate-force difference " << worst / peak << " of the peak; steps "
            << k.stats.steps
            << " / " << g.stats.steps << ", KLU factorisations " << k.timers.klu_factorizations << " / "
            << g.timers.klu_factorizations << ", GMRES iterations " << g.stats.linear_iters << "\n";
  EXPECT_LT(worst, 1e-3 * peak);
  EXPECT_GT(g.stats.linear_iters, 0);
  EXPECT_LT(g.timers.klu_factorizations, g.stats.steps);
}

/// The largest plate-force difference of two runs with the same samples, over the peak of the first.
double worstOverPeak(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.samples.size(), b.samples.size());
  double peak = 0, worst = 0;
  for (const Sample& s : a.samples) peak = std::max(peak, s.m.plate_force_N);
  for (std::size_t i = 0; i < std::min(a.samples.size(), b.samples.size()); ++i)
    worst = std::max(worst, std::abs(a.samples[i].m.plate_force_N - b.samples[i].m.plate_force_N));
  return worst / peak;
}

TEST(LinearSolvers, UmfpackMatchesKlu) {
  for (const std::string ls : {"klu", "gmres"}) {
    const RunResult k = runWith(ls, "klu"), u = runWith(ls, "umfpack");
    EXPECT_EQ(k.sparse_lu.package, "klu");
    EXPECT_EQ(u.sparse_lu.package, "umfpack");
    const double d = worstOverPeak(k, u);
    std::cout << "[linear solvers] " << ls << ": umfpack vs klu worst plate-force difference " << d
              << " of the peak; steps " << k.stats.steps << " / " << u.stats.steps << "\n";
    EXPECT_LT(d, 1e-3) << ls;
    EXPECT_GT(u.timers.klu_lu_nnz_max, 0) << ls;  // UMFPACK's factor size is booked like KLU's
  }
  // auto: KLU below kUmfpackAutoEquations equations of the factorised matrix (the pyramid's Schur complement)
  EXPECT_EQ(runWith("klu").sparse_lu.package, "klu");
}

// The GMRES path's preconditioner (solver.preconditioner): the symmetric Cholesky one (symmetric_preconditioner.hpp)
// against the LU of the kept Newton matrix. GMRES runs on the exact operator with either, so the curves may differ
// only at the level of the integration error (the 1e-3 of the peak above; measured 5.2e-5), and the symmetric run
// must have factorised by Cholesky (the pyramid is symmetrisable: quasi-static, Maxwell, frictionless Hertz).
TEST(LinearSolvers, SymmetricPreconditionerMatchesLu) {
  const RunResult l = runWith("gmres", "auto", "lu"), s = runWith("gmres", "auto", "symmetric");
  const double d = worstOverPeak(l, s);
  std::cout << "[linear solvers] symmetric vs lu preconditioner: worst plate-force difference " << d
            << " of the peak; GMRES iterations " << l.stats.linear_iters << " / " << s.stats.linear_iters
            << ", Cholesky factorisations " << s.timers.cholesky_factorizations << " (fallbacks "
            << s.timers.cholesky_fallbacks << ")\n";
  EXPECT_LT(d, 1e-3);
  EXPECT_EQ(l.timers.cholesky_factorizations, 0);
  EXPECT_GT(s.timers.cholesky_factorizations, 0);
}

/// The same case in the inertial mode (CVODES), from the settled start, with the given linear solver.
RunResult runInertialWith(const std::string& linear_solver) {
  Case c = readCase(std::filesystem::path(IBOND_SOURCE_DIR) / "tests" / "input" / "qs_vs_inertial.toml");
  c.solver.mode = SolverMode::Inertial;
  c.solver.linear_solver = linear_solver;
  const Agglomerate a = loadAgglomerate(c);
  const ibond::Setup setup = makeSetup(c, a);
  System sys(a, setup.config);
  RunSettings rs{c.solver, c.output.samples_per_segment, false, {}};
  rs.start_state = settledInertialStart(a, setup.config, sys, c.solver, setup.segments.front());
  return runSimulation(sys, setup.segments, rs);
}

// CVODES with GMRES preconditioned by a kept KLU factorisation of I - gamma_f J (cvode_integrator.cpp) against
// CVODES with KLU at every linear setup: the same Newton tolerance, so the curves may differ only at the level of
// the integration error (the 1e-3 of the peak above), and the GMRES run must factorise less often than the KLU
// run sets up (the point of it).
TEST(LinearSolvers, GmresMatchesKluUnderCvodes) {
  const RunResult k = runInertialWith("klu"), g = runInertialWith("gmres");
  EXPECT_EQ(k.integrator, "cvodes");
  EXPECT_EQ(g.integrator, "cvodes");
  const double d = worstOverPeak(k, g);
  std::cout << "[linear solvers] cvodes: gmres vs klu worst plate-force difference " << d << " of the peak; steps "
            << k.stats.steps << " / " << g.stats.steps << ", KLU factorisations " << k.timers.klu_factorizations
            << " / " << g.timers.klu_factorizations << ", GMRES iterations " << g.stats.linear_iters << "\n";
  EXPECT_LT(d, 1e-3);
  EXPECT_EQ(k.stats.linear_iters, 0);
  EXPECT_GT(g.stats.linear_iters, 0);
  EXPECT_LT(g.timers.klu_factorizations, k.timers.klu_factorizations);
}

}  // namespace
}  // namespace ibond
