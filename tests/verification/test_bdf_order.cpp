// The automatic BDF order of the implicit integrators (solver.max_order = 0; bdfMaxOrder, simulation.hpp): 2 in the
// inertial mode from rtol 1e-3, else 5. BDF of order 3-5 is not A-stable; at loose tolerances its steps stride over
// the inertial mode's damped oscillations where it is unstable, and the run creates energy. Checked by the energy
// balance (plate work = stored + kinetic + dissipated energy, solver_stats.json) of cases/explicit_comparison.toml
// at loose tolerances, with the automatic order: within 1e-2 of the plate work, the criterion of the equal-accuracy
// benchmark (scripts/bench_report.py). Measured (MEASUREMENTS.md "The BDF order of the inertial mode"): at its 0.05
// m/s and rtol 1e-1 order 2 closes to -2.0e-3 and order 5 ends at -0.10; at 0.01 m/s and rtol 3e-2 order 2 closes to
// 1.1e-4 and order 5 ends at -80 (setting solver.max_order = 5 here fails both, checked).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "io/outputs.hpp"
#include "solver/case_run.hpp"

namespace ibond {
namespace {

double balanceError(const std::vector<CaseOverride>& overrides) {
  const std::string file = std::string(IBOND_SOURCE_DIR) + "/cases/explicit_comparison.toml";
  const CaseRun run = runCase(readCase(file, overrides), true);
  const nlohmann::json s = runSummary(run.c, *run.sys, run.segments, run.result);
  EXPECT_EQ(s["bdf_max_order"].get<int>(), 2);
  return s["energy_J"]["balance_error_relative_to_max_plate_work"].get<double>();
}

TEST(BdfOrder, AutomaticRule) {
  SolverInput s;
  EXPECT_EQ(s.max_order, 0);
  s.mode = SolverMode::QuasiStatic, s.rtol = 1e-1;
  EXPECT_EQ(bdfMaxOrder(s), 5);
  s.mode = SolverMode::Inertial, s.rtol = 1e-6;
  EXPECT_EQ(bdfMaxOrder(s), 5);
  s.rtol = kLooseInertialRtol;
  EXPECT_EQ(bdfMaxOrder(s), 2);
  s.max_order = 4;  // a set order is kept
  EXPECT_EQ(bdfMaxOrder(s), 4);
}

TEST(BdfOrder, LooseInertialRunsKeepTheirEnergyAtTheAutomaticOrder) {
  const double fast = balanceError({{"solver.rtol", 1e-1, "test"}});
  EXPECT_LT(std::abs(fast), 1e-2);
  const double slow = balanceError({{"solver.rtol", 3e-2, "test"},
                                    {"protocol[1].speed_m_per_s", 0.01, "test"},
                                    {"protocol[2].speed_m_per_s", 0.01, "test"}});
  EXPECT_LT(std::abs(slow), 1e-2);
  std::cout << "[bdf order] explicit_comparison at the automatic order 2: balance error " << fast
            << " (0.05 m/s, rtol 1e-1), " << slow << " (0.01 m/s, rtol 3e-2) of the plate work\n";
}

}  // namespace
}  // namespace ibond
