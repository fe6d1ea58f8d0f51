// Verification: an event relaxation cut short by solver.relaxation_max_iterations keeps the state as far as it
// relaxed and hands the rest of the transient to the integrator (simulation.cpp, topologyChange; README "Two
// formulations"). Limiting case: with a cap of one iteration every relaxation of the cascade is cut short, yet the
// quasi-static run must reach the same equilibria as the run whose relaxations converge, because the integrator's
// Newton iteration converges the (slaved) particle coordinates at every step and the overloaded bonds of the
// partly relaxed state are broken in the cascade, as in a relaxed one.
//
// Case: tests/input/qs_vs_inertial.toml (a 5-sphere Maxwell-bonded pyramid on the pin, load 0.19 um at 10 um/s,
// hold 0.05 s, unload 0.05 um) with strengths of 2 MPa: bond 3 breaks during the load (t ~ 1.9e-3 s) and the
// cascade breaks bonds 1, 4 and 2 at the same instant (test_qs_vs_inertial.cpp).
// Checked, capped (1 iteration) against the default (50):
//  - the cap is hit (relaxation failures > 0) where the default run converges every relaxation (none);
//  - the same bonds break, in the same order and mode, at the same time (1e-9 relative: the same root, located
//    before any relaxation, and the same instant for the cascade);
//  - the plate-force curves agree within 1e-3 of the peak force at every sample (the tolerance of the
//    quasi-static vs inertial test: what is left of the transient decays on the drag time t_relax = 1e-7 s, far
//    below the 3.8e-5 s sampling interval; measured 3.5e-5 of the peak, at the first sample after the cascade);
//  - the energy balance closes within 1e-3 of the plate work in both (the relaxation's energy change is booked as
//    event_relaxation_loss whether it converged or not).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "io/outputs.hpp"
#include "solver/case_run.hpp"

namespace ibond {
namespace {

const std::string kCase = std::string(IBOND_SOURCE_DIR) + "/tests/input/qs_vs_inertial.toml";

CaseRun runWithCap(int max_iterations) {
  return runCase(readCase(kCase, {{"bond.tensile_strength_Pa", 2e6, "test"},
                                  {"bond.shear_strength_Pa", 2e6, "test"},
                                  {"solver.relaxation_max_iterations", double(max_iterations), "test"}}),
                 true);
}

std::vector<EventRecord> breakages(const RunResult& r) {
  std::vector<EventRecord> b;
  for (const EventRecord& e : r.events)
    if (e.kind == "bond_tensile" || e.kind == "bond_shear") b.push_back(e);
  return b;
}

double balanceOverPlateWork(const CaseRun& run) {
  const nlohmann::json s = runSummary(run.c, *run.sys, run.segments, run.result);
  return s["energy_J"]["balance_error_relative_to_max_plate_work"].get<double>();
}

TEST(RelaxationCutShort, TheIntegratorReachesTheSameEquilibria) {
  const CaseRun full = runWithCap(50), cut = runWithCap(1);
  ASSERT_EQ(full.c.solver.mode, SolverMode::QuasiStatic);
  EXPECT_EQ(full.result.relax_failures, 0) << "the default run's relaxations converge on this case";
  EXPECT_GT(cut.result.relax_failures, 0) << "a cap of one iteration must cut the relaxations short";
  const std::vector<EventRecord> a = breakages(full.result), b = breakages(cut.result);
  ASSERT_GE(a.size(), 2u) << "the case must break a bond and cascade";
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].id_a, b[k].id_a) << "breakage " << k;
    EXPECT_EQ(a[k].kind, b[k].kind) << "breakage " << k;
    EXPECT_NEAR(a[k].t, b[k].t, 1e-9 * a[k].t) << "breakage " << k;
  }
  const std::vector<Sample>&fs = full.result.samples, &cs = cut.result.samples;
  ASSERT_EQ(fs.size(), cs.size());
  double peak = 0, worst = 0;
  for (const Sample& s : fs) peak = std::max(peak, s.m.plate_force_N);
  ASSERT_GT(peak, 0.0);
  for (std::size_t k = 0; k < fs.size(); ++k) {
    ASSERT_NEAR(fs[k].t, cs[k].t, 1e-12) << "sample " << k;
    worst = std::max(worst, std::abs(fs[k].m.plate_force_N - cs[k].m.plate_force_N) / peak);
  }
  const double bf = balanceOverPlateWork(full), bc = balanceOverPlateWork(cut);
  std::cout << "[relaxation cut short] " << a.size() << " bonds broken in both; relaxation failures "
            << full.result.relax_failures << " / " << cut.result.relax_failures << "; largest force difference "
            << worst << " of the peak; energy balance " << bf << " / " << bc << " of the plate work\n";
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(std::abs(bf), 1e-3);
  EXPECT_LT(std::abs(bc), 1e-3);
}

}  // namespace
}  // namespace ibond
