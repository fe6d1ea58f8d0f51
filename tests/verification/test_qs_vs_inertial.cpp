// Verification: the quasi-static mode (overdamped, IDAS) reproduces the inertial mode (Newton–Euler with the
// masses as given, CVODES) on a small case at the real test speed — the condition under which the default case
// may use the faster quasi-static mode (issue 2).
//
// Case: tests/input/qs_vs_inertial.toml, a 5-sphere Maxwell-bonded pyramid standing on the pin, settled under a
// 0.01 um preload (the inertial run starts at rest from the same equilibrium, settle.hpp), loaded at 10 um/s by
// 0.19 um, held 0.05 s (= tau, the Maxwell force relaxes by ~40 %), unloaded by 0.05 um.
//
// Why the curves must agree, and how closely. The two formulations differ only in what they neglect:
//  - quasi-static: inertia and the parallel dashpots, replaced by a drag that relaxes the stiffest mode in
//    t_relax = 1e-7 s; the drag force is ~ m v / t_d ~ K v t_relax, i.e. a force error of order v t_relax / d
//    ~ 1e-5 of the elastic force at d ~ 0.1 um (the plate moves 1e-12 m in t_relax);
//  - inertial: the dashpots (damping ratio 1) add c v ~ 2 sqrt(m K) v ~ 1e-8 N-scale forces, ~1e-5 of the force,
//    and the ringing after each plate-velocity jump decays within ~1e-7 s.
// Both are orders of magnitude below the stated tolerance of 1e-3 of the peak force (RMS over the whole curve,
// and at the peak and the end of the hold), so a failure means a formulation error, not a modelling one.
// Measured: RMS difference 1e-5 of the peak (scripts/test prints it).
// Breakage: with strengths of 2 MPa the first bond breaks during the load (t_b ~ 1.9e-3 s). Both modes must break
// the same bond first, in the same mode, at the same time within 1e-3 relative: during the load the force grows
// ~ linearly with t, so the force tolerance above is this time tolerance. The overdamped path lags the plate by
// the drag relaxation time of the loaded modes (>= t_relax = 1e-7 s); measured: 1.1e-7 s = 6e-5 of t_b. What
// follows differs by design and is not compared: the quasi-static cascade breaks the other base bonds in its
// relaxation, while in the inertial run the released energy rings through the pyramid and its dynamic overload
// also breaks apex bonds (measured: QS bonds {3, 1, 4, 2}, inertial {3, 1, 4, 6, 7}); see README, "Two
// formulations".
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

namespace fs = std::filesystem;
const fs::path kCase = fs::path(IBOND_SOURCE_DIR) / "tests" / "input" / "qs_vs_inertial.toml";

struct ModeRun {
  RunResult r;
  std::vector<EventRecord> breaks;
};

ModeRun runIn(Case c, SolverMode mode) {
  c.solver.mode = mode;
  const Agglomerate a = loadAgglomerate(c);
  const Setup setup = makeSetup(c, a);
  System sys(a, setup.config);
  RunSettings rs{c.solver, c.output.samples_per_segment, false, {}};
  if (mode == SolverMode::Inertial)
    rs.start_state = settledInertialStart(a, setup.config, sys, c.solver, setup.segments.front());
  ModeRun m{runSimulation(sys, setup.segments, rs), {}};
  for (const EventRecord& e : m.r.events)
    if (e.kind == "bond_tensile" || e.kind == "bond_shear") m.breaks.push_back(e);
  return m;
}

double peakForce(const RunResult& r) {
  double p = 0;
  for (const Sample& s : r.samples) p = std::max(p, s.m.plate_force_N);
  return p;
}

/// Largest |balance error| over the run, relative to the largest plate work.
double worstBalance(const RunResult& r) {
  double wmax = 0, e = 0;
  for (const Sample& s : r.samples) wmax = std::max(wmax, std::abs(s.plate_work));
  for (const Sample& s : r.samples) e = std::max(e, std::abs(energyBalance(s).error));
  return e / wmax;
}

TEST(QuasiStaticVsInertial, LoadHoldUnloadCurvesAgree) {
  const Case c = readCase(kCase);
  const ModeRun q = runIn(c, SolverMode::QuasiStatic), in = runIn(c, SolverMode::Inertial);
  ASSERT_EQ(q.r.integrator, "idas");
  ASSERT_EQ(in.r.integrator, "cvodes");
  EXPECT_TRUE(q.breaks.empty() && in.breaks.empty()) << "no bond may break at 1e12 Pa strength";
  ASSERT_EQ(q.r.samples.size(), in.r.samples.size());
  const double peak = peakForce(q.r);
  ASSERT_GT(peak, 1e-4) << "the plate must load the pyramid";
  double sq = 0, worst = 0;
  for (std::size_t k = 0; k < q.r.samples.size(); ++k) {
    const Sample &a = q.r.samples[k], &b = in.r.samples[k];
    ASSERT_NEAR(a.t, b.t, 1e-12) << "sample " << k;
    const double d = a.m.plate_force_N - b.m.plate_force_N;
    sq += d * d;
    worst = std::max(worst, std::abs(d));
    EXPECT_NEAR(b.m.pin_force_N, b.m.plate_force_N, 1e-3 * peak) << "inertial: pin and plate balance, t = " << b.t;
  }
  const double rms = std::sqrt(sq / q.r.samples.size()) / peak;
  // End of the hold: the relaxed force (Maxwell signature) must agree as well.
  const auto endOfHold = [](const RunResult& r) {  // the last sample at the largest plate displacement
    double dmax = 0, f = 0;
    for (const Sample& s : r.samples) dmax = std::max(dmax, s.displacement);
    for (const Sample& s : r.samples)
      if (s.displacement >= dmax - 1e-15) f = s.m.plate_force_N;
    return f;
  };
  const double fq = endOfHold(q.r), fi = endOfHold(in.r);
  std::cout << "[qs vs inertial] peak " << peak << " N, RMS difference " << rms << " of peak, worst "
            << worst / peak << ", end of hold " << fq << " vs " << fi << " N; steps " << q.r.stats.steps << " vs "
            << in.r.stats.steps << "; energy balance " << worstBalance(q.r) << " / " << worstBalance(in.r) << "\n";
  EXPECT_LT(rms, 1e-3);
  EXPECT_LT(std::abs(peak - peakForce(in.r)), 1e-3 * peak);
  EXPECT_LT(fq, 0.8 * peak) << "the hold must relax the force (tau = hold time)";
  EXPECT_LT(std::abs(fq - fi), 1e-3 * peak);
  EXPECT_LT(worstBalance(q.r), 1e-3);
  EXPECT_LT(worstBalance(in.r), 1e-3);
}

TEST(QuasiStaticVsInertial, FirstBreakageAgrees) {
  Case c = readCase(kCase);
  c.bond.values["tensile_strength_Pa"] = 2e6;
  c.bond.values["shear_strength_Pa"] = 2e6;
  c.protocol.resize(1);  // load only, 3e-8 m: just past the first breakage (~2.9e-3 s)
  c.protocol[0].to_displacement_m = 3.0e-8;
  const ModeRun q = runIn(c, SolverMode::QuasiStatic), in = runIn(c, SolverMode::Inertial);
  ASSERT_FALSE(q.breaks.empty());
  ASSERT_FALSE(in.breaks.empty());
  const EventRecord &a = q.breaks.front(), &b = in.breaks.front();
  std::cout << "[qs vs inertial] first breakage: bond " << a.id_a << " " << a.kind << " at " << a.t << " s vs bond "
            << b.id_a << " " << b.kind << " at " << b.t << " s (rel. " << std::abs(a.t - b.t) / a.t
            << "); bonds broken "
            << q.breaks.size() << " vs " << in.breaks.size() << "\n";
  EXPECT_EQ(a.id_a, b.id_a);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.generation, 0);
  EXPECT_EQ(b.generation, 0);
  EXPECT_LT(std::abs(a.t - b.t), 1e-3 * a.t);
  // Before the first breakage the curves agree as in the unbroken case.
  const double peak = peakForce(q.r);
  for (std::size_t k = 0; k < std::min(q.r.samples.size(), in.r.samples.size()); ++k)
    if (q.r.samples[k].t < std::min(a.t, b.t)) {
      EXPECT_NEAR(q.r.samples[k].m.plate_force_N, in.r.samples[k].m.plate_force_N, 1e-3 * peak)
          << "t = " << q.r.samples[k].t;
    }
}

}  // namespace
}  // namespace ibond
