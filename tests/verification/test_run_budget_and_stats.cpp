// The scaling benchmark's counters and run control (scripts/bench, variant "scaling"; issue 5, benchmark 3):
//  - solver_stats.json's "klu_factor" (the largest KLU factor of the integrator: KLU's lnz + unz and the entries of
//    the off-diagonal blocks of its block-triangular form), "memory" (peak RSS of the process, bytes),
//    time_s.cpu_user / cpu_system, the relaxations' time_s.relaxation_factorization / relaxation_solve and
//    integrator_counters.linear_convergence_failures (none without GMRES) exist and
//    are plausible: the factor holds at least every entry of the matrix it factorises (klu_factor's
//    factorised_matrix_nnz: the Schur complement of the Newton matrix on the fast components, schur_lu.hpp, of
//    fewer equations than the system and at most nnz(J) entries; without solver.schur_reduction J - c I on the
//    Jacobian's pattern itself), on the KLU path (with and without the reduction) and on the KLU-preconditioned
//    GMRES path; the RSS
//    and CPU time are positive; the relaxations' LU time is booked iff they factorised and lies within the wall
//    time; steps.csv's wall time never decreases;
//  - the wall-time budget (runCase's wall_time_limit_s, `ibond run --wall-time-limit-s`): a budget that is spent
//    before the run starts stops it cleanly after its first step, with the state reached as the last sample, the
//    protocol cut there and wall_time_limit.stopped = true; every sample before the stop equals the unlimited run's
//    (the same computation up to there); a budget far beyond the run changes nothing.
// No wall-time limits are asserted (the machine may be shared).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/outputs.hpp"
#include "solver/case_run.hpp"

namespace ibond {
namespace {

const std::string kSmall = std::string(IBOND_SOURCE_DIR) + "/tests/input/valid_small.toml";

void expectPlausibleStats(const CaseRun& run) {
  const nlohmann::json s = runSummary(run.c, *run.sys, run.segments, run.result);
  const long nnz = s["jacobian_nnz"].get<long>();
  const long lu = s["klu_factor"]["lu_nnz_max"].get<long>(), off = s["klu_factor"]["offdiagonal_nnz_max"].get<long>();
  EXPECT_GT(s["time_s"]["integrator_klu_factorizations"].get<long>(), 0);
  // The factorised matrix: the Newton matrix, or (schur_reduction) its Schur complement on the fast components.
  const long fnnz = s["klu_factor"]["factorised_matrix_nnz"].get<long>();
  const long fn = s["klu_factor"]["factorised_equations"].get<long>();
  EXPECT_GE(lu + off, fnnz) << "L+U " << lu << ", off-diagonal " << off << ", nnz of the factorised matrix " << fnnz;
  if (run.c.solver.schur_reduction) {
    EXPECT_LT(fn, run.sys->size());
    EXPECT_GE(fn, run.sys->fastComponents());
  } else {
    EXPECT_EQ(fn, run.sys->size());
    EXPECT_EQ(fnnz, nnz);
  }
  EXPECT_LE(fnnz, nnz);
  EXPECT_GT(fnnz, 0);
  EXPECT_GE(off, 0);
  EXPECT_NEAR(s["klu_factor"]["fill_over_jacobian_nnz"].get<double>(), double(lu + off) / double(nnz), 1e-12);
  EXPECT_GT(s["memory"]["peak_rss_bytes"].get<long long>(), 0);
  EXPECT_GT(s["time_s"]["cpu_user"].get<double>() + s["time_s"]["cpu_system"].get<double>(), 0.0);
  // The relaxations' sparse LU time (settling and event relaxations): booked iff they factorised, within the wall.
  const double rf = s["time_s"]["relaxation_factorization"].get<double>();
  const double rsol = s["time_s"]["relaxation_solve"].get<double>();
  EXPECT_EQ(rf > 0, s["events"]["relaxation_factorizations"].get<long>() > 0);
  EXPECT_EQ(rsol > 0, s["events"]["relaxation_iterations"].get<long>() > 0);
  EXPECT_LE(rf + rsol, s["time_s"]["wall"].get<double>());
  // GMRES solves that did not converge: none without GMRES, at most one per Newton iteration with it.
  const long lcf = s["integrator_counters"]["linear_convergence_failures"].get<long>();
  EXPECT_GE(lcf, 0);
  EXPECT_LE(lcf, s["integrator_counters"]["newton_iterations"].get<long>());
  if (s["integrator_counters"]["linear_iterations"].get<long>() == 0) {
    EXPECT_EQ(lcf, 0);
  }
  double w = 0;
  for (const StepRecord& st : run.result.step_log) {
    EXPECT_GE(st.wall_s, w);
    w = st.wall_s;
  }
  EXPECT_LE(w, run.result.wall_s);
  EXPECT_FALSE(s["wall_time_limit"]["stopped"].get<bool>());
  EXPECT_TRUE(s["wall_time_limit"]["limit_s"].is_null());
  EXPECT_DOUBLE_EQ(s["wall_time_limit"]["protocol_time_fraction_reached"].get<double>(), 1.0);
}

TEST(RunStats, KluFactorMemoryAndCpuKeysOnTheKluPath) {
  const CaseRun run = runCase(readCase(kSmall, {{"solver.linear_solver", std::string("klu"), "test"}}), true);
  expectPlausibleStats(run);
}

TEST(RunStats, KluFactorOfTheWholeNewtonMatrixWithoutTheSchurReduction) {
  const CaseRun run = runCase(readCase(kSmall, {{"solver.linear_solver", std::string("klu"), "test"},
                                                {"solver.schur_reduction", std::string("false"), "test"}}),
                              true);
  expectPlausibleStats(run);
}

TEST(RunStats, KluFactorMemoryAndCpuKeysOnTheGmresPath) {
  const CaseRun run = runCase(readCase(kSmall, {{"solver.linear_solver", std::string("gmres"), "test"}}), true);
  ASSERT_GT(run.result.stats.linear_iters, 0);  // the GMRES path ran (its preconditioner is the KLU factor)
  expectPlausibleStats(run);
}

TEST(RunStats, RelaxationSparseLuTimeOfTheSettlingUnderAPreload) {
  // A preload makes the run settle (a relaxation) before the first step: its LU time is booked.
  const CaseRun run = runCase(readCase(kSmall, {{"plate.preload_displacement_m", 5e-8, "test"}}), true);
  ASSERT_GT(run.result.relax_iterations, 0);
  ASSERT_GT(run.result.relax_factorizations, 0);
  expectPlausibleStats(run);
}

TEST(RunBudget, ASpentBudgetStopsCleanlyAfterTheFirstStep) {
  const Case c = readCase(kSmall);
  const CaseRun full = runCase(c, true);
  // A budget of 1 ns from a start one second ago: spent before the first step.
  const CaseRun cut = runCase(c, true, std::numeric_limits<double>::infinity(), 1e-9, wallClock() - 1.0);
  const RunResult& r = cut.result;
  ASSERT_FALSE(std::isnan(r.stopped_at_s));
  EXPECT_EQ(r.stats.steps, 1);
  EXPECT_GT(r.stopped_at_s, 0.0);
  EXPECT_LT(r.stopped_at_s, full.segments.back().t_end);
  ASSERT_GE(r.samples.size(), 2u);
  EXPECT_EQ(r.samples.back().t, r.stopped_at_s);
  EXPECT_EQ(cut.segments.back().t_end, r.stopped_at_s);
  EXPECT_EQ(cut.segments.size(), 1u);
  // Every sample before the stop is the unlimited run's.
  for (std::size_t k = 0; k + 1 < r.samples.size(); ++k) {
    EXPECT_EQ(r.samples[k].t, full.result.samples[k].t);
    EXPECT_EQ(r.samples[k].m.plate_force_N, full.result.samples[k].m.plate_force_N);
  }
  const nlohmann::json s = runSummary(cut.c, *cut.sys, cut.segments, r);
  const nlohmann::json& w = s["wall_time_limit"];
  EXPECT_TRUE(w["stopped"].get<bool>());
  EXPECT_FALSE(w["stopped_inside_event"].get<bool>());  // valid_small's first step has no breakage
  EXPECT_DOUBLE_EQ(w["limit_s"].get<double>(), 1e-9);
  EXPECT_DOUBLE_EQ(w["reached_time_s"].get<double>(), r.stopped_at_s);
  EXPECT_DOUBLE_EQ(w["protocol_end_s"].get<double>(), full.segments.back().t_end);
  const double f = w["protocol_time_fraction_reached"].get<double>();
  EXPECT_GT(f, 0.0);
  EXPECT_LT(f, 1.0);
  EXPECT_DOUBLE_EQ(f, r.stopped_at_s / full.segments.back().t_end);
  // The largest commanded displacement of valid_small's protocol (load to 0.5 um, hold, unload).
  EXPECT_DOUBLE_EQ(w["protocol_max_plate_displacement_m"].get<double>(), 0.5e-6);
  EXPECT_DOUBLE_EQ(w["reached_plate_displacement_m"].get<double>(), r.samples.back().displacement);
}

TEST(RunBudget, AGenerousBudgetChangesNothing) {
  const Case c = readCase(kSmall);
  const CaseRun full = runCase(c, true);
  const CaseRun limited = runCase(c, true, std::numeric_limits<double>::infinity(), 1e6);
  EXPECT_TRUE(std::isnan(limited.result.stopped_at_s));
  ASSERT_EQ(limited.result.samples.size(), full.result.samples.size());
  for (std::size_t k = 0; k < full.result.samples.size(); ++k)
    EXPECT_EQ(limited.result.samples[k].m.plate_force_N, full.result.samples[k].m.plate_force_N);
  const nlohmann::json s = runSummary(limited.c, *limited.sys, limited.segments, limited.result);
  EXPECT_FALSE(s["wall_time_limit"]["stopped"].get<bool>());
  EXPECT_DOUBLE_EQ(s["wall_time_limit"]["limit_s"].get<double>(), 1e6);
}

}  // namespace
}  // namespace ibond
