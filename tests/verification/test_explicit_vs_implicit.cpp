// Issue 5's "equal accuracy" criterion on a small case: the explicit integrator (explicit_integrator.hpp) and
// CVODES integrate the same inertial equations of tests/input/explicit_vs_implicit.toml (5-sphere pyramid at
// 0.01 m/s, load / hold / unload, weak bonds); their plate-force curves must agree within 1 % RMS of the peak
// (measured 3e-8: the explicit step, ~0.5 ns, resolves the ringing that CVODES' error control follows), break the
// same bonds in the same order, and the explicit energy balance must close to 1e-3 of the plate work (the
// trapezoidal quadrature of the energy rates). Also the bookkeeping of `ibond compare` (io/compare.hpp): a
// quasi-static case compared with its inertial explicit run capped at until_s is flagged as such (modes_differ,
// "extrapolated" wall time = wall x T / t_cap) in compare.json and compare.md.
#include <gtest/gtest.h>

#include <iostream>

#include "io/compare.hpp"
#include "io/outputs.hpp"

namespace ibond {
namespace {

const std::string kInput = std::string(IBOND_SOURCE_DIR) + "/tests/input/";

std::vector<CaseOverride> explicitOverrides() {
  return {{"solver.integrator", std::string("explicit"), "test"}, {"solver.mode", std::string("inertial"), "test"}};
}

TEST(ExplicitVsImplicit, ForceCurvesAgreeWithinOnePercentRms) {
  const std::string file = kInput + "explicit_vs_implicit.toml";
  const CaseRun imp = runCase(readCase(file), true), exp = runCase(readCase(file, explicitOverrides()), true);
  ASSERT_EQ(imp.result.integrator, "cvodes");
  ASSERT_EQ(exp.result.integrator, "explicit");
  const nlohmann::json j = compareRuns(imp, exp);
  const double rms = j["difference"]["rms_force_over_implicit_peak"].get<double>();
  EXPECT_LT(rms, 0.01);
  EXPECT_FALSE(j["modes_differ"].get<bool>());
  const std::vector<long> oi = brokenBondOrder(imp.result), oe = brokenBondOrder(exp.result);
  EXPECT_GE(oi.size(), 2u);
  EXPECT_EQ(oi, oe);
  const nlohmann::json s = runSummary(exp.c, *exp.sys, exp.segments, exp.result);
  EXPECT_LT(std::abs(s["energy_J"]["balance_error_relative_to_max_plate_work"].get<double>()), 1e-3);
  std::cout << "[explicit] pyramid: RMS force difference " << rms << " of the peak, " << oe.size()
            << " bonds broken in the same order, explicit steps " << exp.result.stats.steps << ", CVODES steps "
            << imp.result.stats.steps << "\n";
}

TEST(ExplicitVsImplicit, CompareFlagsQuasiStaticAndExtrapolatedRuns) {
  const std::string file = kInput + "qs_vs_inertial.toml";
  const double t_cap = 2e-6;
  const CaseRun imp = runCase(readCase(file), true), exp = runCase(readCase(file, explicitOverrides()), true, t_cap);
  ASSERT_TRUE(exp.capped);
  EXPECT_NEAR(exp.segments.back().t_end, t_cap, 1e-15);
  const nlohmann::json j = compareRuns(imp, exp);
  EXPECT_TRUE(j["modes_differ"].get<bool>());
  EXPECT_TRUE(j["wall_time_ratio_extrapolated"].get<bool>());
  const double T = imp.segments.back().t_end;
  EXPECT_NEAR(j["explicit"]["wall_s_whole_protocol"].get<double>(), exp.result.wall_s * T / t_cap,
              1e-9 * exp.result.wall_s * T / t_cap);
  EXPECT_NEAR(j["difference"]["compared_until_s"].get<double>(), t_cap, 1e-15);
  const std::string md = compareMarkdown(j);
  EXPECT_NE(md.find("quasi-static"), std::string::npos) << md;
  EXPECT_NE(md.find("extrapolated"), std::string::npos) << md;
}

}  // namespace
}  // namespace ibond
