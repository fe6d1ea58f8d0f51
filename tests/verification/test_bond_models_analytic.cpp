// Verification of the Zener and elastic–perfectly-plastic bond laws (models/zener_bond.hpp,
// models/elastic_plastic_bond.hpp) through the full ODE system (System + Integrator), on the rig of
// test_maxwell_analytic.cpp: two bonded spheres, walls off, both particles prescribed (particle 0 at rest, particle 1
// with a constant velocity along the bond axis n0 or angular velocity about n0 / t0), quasi-static mode, CVODES with
// rtol 1e-9. The measures of that motion are u_n = v t (exact) and u_t = u_b = sin(Omega t).
//
// Zener (per mode f = K_inf u + K (u - w), tau dw/dt = u - w, K_inf = r K):
//   held stretch u0:      f(t) = (K_inf + K e^{-t/tau}) u0
//   constant rate u = v t: f(t) = K_inf v t + K v tau (1 - e^{-t/tau})
// Tolerance 1e-4 relative on every sample over 5 tau (the brief). What else separates the numbers from the closed
// forms: the integrator (rtol 1e-9, the Maxwell test sees < 1e-7 on the same rig) and, for the rotational modes, the
// measure sin(Omega t) instead of Omega t at a total rotation of 1e-3 rad, a relative difference (Omega t)^2 / 6 <=
// 1.7e-7. A wrong K_inf (r off by 1 %: 0.33 % of the force here) or tau (1 %: up to 1e-3) would fail.
//
// Elastic–plastic, load–unload of one mode group: load at constant rate v to u_max, reverse to -v until u has come
// back by e_y. Exact solution of the regularised law (x = |e| - e_y >= 0 the overstress, dx/dt = v - x / tau_p while
// flowing): yield at t_y = e_y / v; x(s) = v tau_p (1 - e^{-s/tau_p}), s = t - t_y; at reversal x = delta; during the
// unloading dx/dt = -v - x / tau_p, the flow stops after tau_p ln(1 + delta / (v tau_p)) and leaves
//     w_perm = u_max - e_y - v tau_p ln(1 + delta / (v tau_p))   (= u_max - e_y - v tau_p ln 2 for s >> tau_p),
// after which the unloading is elastic (w constant). Checks:
//   (1) the rate-independent permanent strain u_max - e_y within v tau_p (the overstress bound: the regularised
//       w_perm differs from it by v tau_p ln 2 < v tau_p; this is the error of the regularisation, 1e-3 e_y here);
//   (2) the exact regularised w_perm within 1e-5 of w_perm (resolves the ln 2 correction, 3.5e-4 of w_perm, to 3 %;
//       the integrator error at rtol 1e-9 is far below);
//   (3) w constant (1e-6 relative, see there) over the second half of the unloading: the unloading is elastic.
// For a rotational group (bending, Omega about t0) the rate of u_b = sin(theta) is Omega cos(theta), so v above is
// Omega cos(theta_max) at the reversal (its change over the flow time tau_p ln 2 is O(Omega^2 tau_p theta) ~ 1e-9 of v).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "models/elastic_plastic_bond.hpp"
#include "models/registry.hpp"
#include "solver/integrator.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"
#include "tests/verification/bond_pair_fixture.hpp"

namespace ibond {
namespace {

using namespace bond_pair;

struct Trace {
  std::vector<double> t;
  std::vector<Vec6> f, w;  // spring forces and internal variables of bond 0
  std::vector<double> y_end;
};

/// CVODES from y over [0, t_end], n equidistant samples from the interpolant.
Trace integrate(System& sys, std::vector<double> y, double t_end, int n) {
  const Integrator::Callbacks cb = bond_pair::systemCallbacks(sys);
  Integrator::Options o = bond_pair::tightOptions(sys, t_end);
  const auto ip = makeIntegrator(IntegratorKind::Cvode, sys.pattern(), cb, o, 0.0, y.data());
  ip->setStopTime(t_end);
  Trace tr;
  bond_pair::sampleUniformly(*ip, sys.size(), t_end, n, y.data(), [&](double ts, const double* ys) {
    tr.t.push_back(ts);
    tr.f.push_back(sys.bondSpringForces(0, ys));
    tr.w.push_back(Eigen::Map<const Vec6>(ys + sys.internalOffset(0)));
  });
  tr.y_end = y;
  return tr;
}

// ------------------------------------------------------------------------------------------------------- Zener

constexpr double kRatio = 0.5;  // K_inf / K

TEST(ZenerAnalytic, HeldStretchRelaxesToTheRelaxedSpring) {
  for (int k : {0, 3, 4}) {
    Pair p = makePair("zener", {{"viscosity_Pa_s", kEta}, {"relaxed_modulus_ratio", kRatio}});
    const double tau = relaxTime(k), K = stiffness(k), Kinf = kRatio * K, t_end = 5 * tau;
    System sys(p.agg, p.cfg);
    EXPECT_NEAR(sys.bondLaw(0).Kinf[k], Kinf, 1e-12 * Kinf);
    std::vector<double> y0(sys.size());
    sys.initialState(y0.data());
    const Vec3 dir = modeDirection(p, k);
    const int D = sys.dofs();
    double u0;
    if (k < 3) {
      const double d = 1e-3 * kL0;
      for (int c = 0; c < 3; ++c) y0[D + c] += d * dir[c];
      u0 = d;
    } else {
      for (int c = 0; c < 3; ++c) y0[D + 3 + c] = std::tan(0.5e-3) * dir[c];  // Gibbs vector of 1e-3 rad
      u0 = std::sin(1e-3);
    }
    ASSERT_NEAR(sys.bondSpringForces(0, y0.data())[k], (K + Kinf) * u0, 1e-9 * K * u0) << modeName(k);
    const Trace tr = integrate(sys, y0, t_end, 200);
    double err = 0;
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
      const double exact = (Kinf + K * std::exp(-tr.t[i] / tau)) * u0;
      err = std::max(err, std::abs(tr.f[i][k] - exact) / exact);
    }
    std::cout << "[zener hold] " << modeName(k) << ": max rel. error " << err << ", F(5 tau) / (K u0) = "
              << tr.f.back()[k] / (K * u0) << " (exact " << kRatio + std::exp(-5.0) << ")\n";
    EXPECT_LT(err, 1e-4) << modeName(k);
    EXPECT_NEAR(tr.f.back()[k] / (K * u0), kRatio + std::exp(-5.0), 1e-6) << modeName(k);
  }
}

TEST(ZenerAnalytic, ConstantRate) {
  for (int k : {0, 3, 4}) {
    Pair p = makePair("zener", {{"viscosity_Pa_s", kEta}, {"relaxed_modulus_ratio", kRatio}});
    const double tau = relaxTime(k), K = stiffness(k), Kinf = kRatio * K, t_end = 5 * tau;
    const bool angular = k >= 3;
    const double rate = 1e-3 * (angular ? 1.0 : kL0) / t_end;
    (angular ? p.cfg.prescribed_angular_velocity : p.cfg.prescribed_velocity)[1] = rate * modeDirection(p, k);
    System sys(p.agg, p.cfg);
    std::vector<double> y0(sys.size());
    sys.initialState(y0.data());
    const Trace tr = integrate(sys, y0, t_end, 200);
    double err = 0;
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
      const double t = tr.t[i], exact = Kinf * rate * t + K * rate * tau * (1 - std::exp(-t / tau));
      err = std::max(err, std::abs(tr.f[i][k] - exact) / exact);
    }
    std::cout << "[zener rate] " << modeName(k) << ": max rel. error " << err << "\n";
    EXPECT_LT(err, 1e-4) << modeName(k);
  }
}

/// The stored energy the System reports is 1/2 K_inf u^2 + 1/2 K (u - w)^2 (normal mode, after a ramp).
TEST(ZenerAnalytic, StoredEnergyOfBothSprings) {
  Pair p = makePair("zener", {{"viscosity_Pa_s", kEta}, {"relaxed_modulus_ratio", kRatio}});
  const double K = stiffness(0), Kinf = kRatio * K, tau = relaxTime(0), rate = 1e-3 * kL0 / tau;
  p.cfg.prescribed_velocity[1] = rate * p.n0;
  System sys(p.agg, p.cfg);
  std::vector<double> y0(sys.size());
  sys.initialState(y0.data());
  const Trace tr = integrate(sys, y0, tau, 4);
  const double u = rate * tau, w = tr.w.back()[0];
  const double e = 0.5 * Kinf * u * u + 0.5 * K * (u - w) * (u - w);
  const double got = sys.measure(tau, tr.y_end.data()).bond_energy_J;
  EXPECT_NEAR(got, e, 1e-9 * e);
  EXPECT_GT(w, 0.1 * u);  // the dashpot has moved: the two terms differ from 1/2 (K + K_inf) u^2
}

// ------------------------------------------------------------------------------------------- elastic-plastic

constexpr double kSigmaY = 2e7;  // e_y,n = sigma_y L0 / E = 1e-2 L0; e_y,b = sigma_y L0 / (E R_b) = 0.04 rad

struct CycleResult {
  double w_perm, w_mid, u_max, ey, v;
};

/// Load group k at a constant (angular) velocity to u_max = 3 e_y, then reverse until u is back by e_y.
CycleResult loadUnload(int k, double tau_p_rel) {
  const bool angular = k >= 3;
  std::map<std::string, double> par{{"yield_stress_Pa", kSigmaY}, {"shear_yield_stress_Pa", kInf}};
  Pair p = makePair("elastic_plastic", par);
  System probe(p.agg, p.cfg);
  const double ey = probe.bondLaw(0).ey[k];
  const double ey_expected = angular ? kSigmaY * kL0 / (kE * kRb) : kSigmaY * kL0 / kE;
  EXPECT_NEAR(ey, ey_expected, 1e-12 * ey_expected) << modeName(k);
  // Normal: u = v t; bending: u = sin(Omega t), theta_max = asin(3 e_y), same loading time T_load = 3 ms.
  const double T = 1e-3;  // time to reach e_y
  const double theta_max = angular ? std::asin(3 * ey) : 3 * ey;
  const double omega = theta_max / (3 * T);
  const double v_rev = angular ? omega * std::cos(theta_max) : omega;  // du/dt at the reversal
  const double tau_p = tau_p_rel * ey / v_rev;                          // overstress v tau_p = tau_p_rel e_y
  par["plastic_regularisation_time_s"] = tau_p;
  const Vec3 dir = modeDirection(p, k);
  auto build = [&](double sign) {
    Pair q = makePair("elastic_plastic", par);
    (angular ? q.cfg.prescribed_angular_velocity : q.cfg.prescribed_velocity)[1] = sign * omega * dir;
    return q;
  };
  Pair load = build(1.0), unload = build(-1.0);
  System sl(load.agg, load.cfg), su(unload.agg, unload.cfg);
  std::vector<double> y0(sl.size());
  sl.initialState(y0.data());
  const Trace a = integrate(sl, y0, 3 * T, 60);
  const double u_max = a.f.back()[k] / sl.bondLaw(0).K[k] + a.w.back()[k];
  EXPECT_NEAR(u_max, angular ? std::sin(theta_max) : theta_max, 1e-9 * u_max) << modeName(k);
  // back by e_y in u: normal t = e_y / v; bending sin(theta_max) - sin(theta) = e_y
  const double t_back = angular ? (theta_max - std::asin(std::sin(theta_max) - ey)) / omega : ey / omega;
  const Trace b = integrate(su, a.y_end, t_back, 40);
  return {b.w.back()[k], b.w[b.w.size() / 2][k], u_max, ey, v_rev};
}

TEST(ElasticPlasticAnalytic, LoadUnloadLeavesThePermanentStrain) {
  for (int k : {0, 4}) {
    const double tau_p_rel = 1e-3;  // v tau_p = 1e-3 e_y
    const CycleResult r = loadUnload(k, tau_p_rel);
    const double vtp = tau_p_rel * r.ey;
    const double rate_independent = r.u_max - r.ey;
    const double exact = r.u_max - r.ey - vtp * std::log(2.0);  // s = 2 e_y / v = 2000 tau_p: delta = v tau_p
    std::cout << "[plastic cycle] " << modeName(k) << ": permanent " << r.w_perm << (k < 3 ? " m" : " rad")
              << ", u_max - e_y = " << rate_independent << ", difference / (v tau_p) "
              << (r.w_perm - rate_independent) / vtp << " (exact -ln 2 = " << -std::log(2.0)
              << "), rel. error vs regularised solution " << std::abs(r.w_perm - exact) / exact << "\n";
    EXPECT_LT(std::abs(r.w_perm - rate_independent), vtp) << modeName(k);
    EXPECT_LT(std::abs(r.w_perm - exact), 1e-5 * exact) << modeName(k);
    // Elastic unloading: dw/dt = 0 exactly once the flow has stopped; the BDF history from before that kink still
    // moves w by the local error (~rtol, 1e-8 of w measured), while any flow in the second half of the unloading
    // (u moves by e_y / 2 = 0.25 w_perm there) would change w by a fraction of that: 1e-6 w_perm separates the two.
    EXPECT_NEAR(r.w_mid, r.w_perm, 1e-6 * r.w_perm) << modeName(k) << ": unloading not elastic";
  }
}

/// Through runSimulation: the yield onset is a root event at t_y = e_y / v, and the failure plastic strain
/// eps_f = e_y / L0 breaks the bond (event bond_plastic) when w_n = e_y, i.e. at
///   t_f = t_y + e_y / v + tau_p (1 - e^{-(t_f - t_y) / tau_p}) = 2 e_y / v + tau_p  (the transient is e^{-1000}).
/// Tolerances: the event times come from the integrator's root finding on its interpolant (rtol 1e-9): 1e-9
/// relative for the yield onset (u is exact there, w = 0), 1e-6 for the failure time (the tau_p term is 5e-4 of it).
TEST(ElasticPlasticAnalytic, YieldRootAndPlasticFailureThroughRunSimulation) {
  const double ey = kSigmaY * kL0 / kE, T = 1e-3, v = ey / T, tau_p = 1e-3 * T;
  Pair p = makePair("elastic_plastic", {{"yield_stress_Pa", kSigmaY},
                                        {"shear_yield_stress_Pa", kInf},
                                        {"plastic_regularisation_time_s", tau_p},
                                        {"failure_plastic_strain", ey / kL0}});
  p.cfg.prescribed_velocity[1] = v * p.n0;
  System sys(p.agg, p.cfg);
  RunSettings rs;
  rs.solver.rtol = 1e-9;
  rs.solver.atol_position_m = 1e-21;
  rs.solver.atol_angle_rad = 1e-16;
  rs.solver.relax_at_events = false;
  rs.samples_per_segment = 20;
  const RunResult r = runSimulation(sys, {{"hold", 0.0, 3 * T, 0.0, 0.0}}, rs);
  const EventRecord *yield = nullptr, *fail = nullptr;
  for (const EventRecord& e : r.events) {
    if (e.kind == "yield_on" && e.target == "normal" && !yield) yield = &e;
    if (e.kind == "bond_plastic") fail = &e;
    EXPECT_NE(e.kind, "bond_tensile");
    EXPECT_NE(e.kind, "bond_shear");
  }
  ASSERT_TRUE(yield) << "no yield_on event";
  ASSERT_TRUE(fail) << "no bond_plastic event";
  const double t_y = ey / v, t_f = 2 * ey / v + tau_p;
  std::cout << "[plastic events] yield_on at " << yield->t << " (exact " << t_y << "), bond_plastic at " << fail->t
            << " (exact " << t_f << ")\n";
  EXPECT_NEAR(yield->t, t_y, 1e-9 * t_y);
  EXPECT_NEAR(fail->t, t_f, 1e-6 * t_f);
  EXPECT_EQ(r.bond_break_mode[0], "plastic");
  EXPECT_FALSE(sys.bondAlive(0));
}

}  // namespace
}  // namespace ibond
