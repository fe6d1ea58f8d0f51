// Creep of the Kelvin–Voigt and Burgers bonds (models/kelvin_voigt_bond.hpp, models/burgers_bond.hpp) through the full
// ODE system (System + CVODES, rtol 1e-9), against their closed-form creep functions.
//
// Rig (bond_pair_fixture.hpp): two bonded spheres, walls off, quasi-static mode; particle 0 clamped, particle 1 free
// under a dead load conjugate to one mode k (applyModeLoad): a constant generalised force F in that mode. Exact
// solutions for a constant F (with u measured from the positions and orientations, bond_kinematics.hpp):
//   kelvin_voigt:  u(t) = F / (r_g K) + F / K (1 - e^{-t/tau})
//   burgers:       u(t) = F / K1 + F t / (K1 tau1) + F / K2 (1 - e^{-t/tau2})
//   burgers, unloaded at t1 (F -> 0, s = t - t1):  u = F t1 / (K1 tau1) + F / K2 (1 - e^{-t1/tau2}) e^{-s/tau2}
// with K, tau of the mode from the fixture (independent of makeBondLaw), K2 = r K1, tau2 = eta2 / (r E) (normal,
// bending), eta2 / (r G) (shear, twist). Tolerance 1e-4 relative on every sample over 5 tau (the brief). What else
// separates the numbers from the closed forms:
//   * the load is a pure mode force only to O(u^2): at |u| <= 1e-3 (L0 or rad) the geometric terms (twist and
//     bending f = F / cos(theta), shear f_s = F L / L0 and the normal force F u_s / L0 it brings) are <= 1e-6;
//   * the overdamped particle lags its equilibrium by t_p du/dt, t_p ~ relaxation_time_s (here 1e-12 s, up to 6.4x
//     that for the rotational modes); relative to u that is <= t_p r_g / tau ~ 1e-7;
//   * the integrator (rtol 1e-9).
// A wrong r_g (10 %: 3 % at the first sample), tau (1 %: up to 4e-3) or K2 / tau2 would fail.
// Energy: for the normal mode the dead-load work is W = F (x_1 - x_1(0)).n0 exactly, and the System's stored energy,
// internal dissipation and drag quadratures (the energy-balance terms of a run) must add up to it; their split has a
// closed form too (see EnergyBalance below).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "models/bond_law.hpp"
#include "solver/integrator.hpp"
#include "solver/system.hpp"
#include "tests/verification/bond_pair_fixture.hpp"

namespace ibond {
namespace {

using namespace bond_pair;

constexpr double kRelaxTime = 1e-12;  // relaxation_time_s: the particle's lag, see the header
constexpr double kRg = 100;           // instantaneous_stiffness_ratio: the default
constexpr double kR2 = 0.5, kEta2 = 2e6;  // burgers: K2 / K1 and eta2 (tau2 = 2 ms normal, 5 ms shear)

double modeScale(int k) { return k < 3 ? kL0 : 1.0; }
double tau2(int k) { return kEta2 / (kR2 * ((k == 0 || k >= 4) ? kE : kG)); }

struct CreepRun {
  std::vector<double> t;
  std::vector<Vec6> u, f;
  std::vector<double> y_end, q_end;
};

/// CVODES from y over [0, t_end] with the energy quadratures; n equidistant samples of u and f from the interpolant.
CreepRun integrate(System& sys, const Pair& p, std::vector<double> y, double t_end, int n) {
  const Integrator::Callbacks cb = bond_pair::systemCallbacks(sys, /*quadratures=*/true);
  Integrator::Options o = bond_pair::tightOptions(sys, t_end);
  o.num_quadratures = kNumQuadratures;
  o.quadrature_rtol = 1e-10;
  o.quadrature_atol = 1e-30;  // J; the energies here are ~1e-14 J
  const auto ip = makeIntegrator(IntegratorKind::Cvode, sys.pattern(), cb, o, 0.0, y.data());
  ip->setStopTime(t_end);
  CreepRun r;
  bond_pair::sampleUniformly(*ip, sys.size(), t_end, n, y.data(), [&](double ts, const double* ys) {
    r.t.push_back(ts);
    r.u.push_back(measures(p, ys, sys.dofs()));
    r.f.push_back(sys.bondSpringForces(0, ys));
  });
  r.y_end = y;
  r.q_end.resize(kNumQuadratures);
  ip->interpolateQuadratures(t_end, r.q_end.data());
  return r;
}

Pair kelvinVoigtPair() {
  Pair p = makePair("kelvin_voigt", {{"viscosity_Pa_s", kEta}});
  p.cfg.relaxation_time_s = kRelaxTime;
  return p;
}
Pair burgersPair() {
  Pair p = makePair("burgers", {{"viscosity_Pa_s", kEta}, {"kelvin_modulus_ratio", kR2}, {"kelvin_viscosity_Pa_s", kEta2}});
  p.cfg.relaxation_time_s = kRelaxTime;
  return p;
}

/// Largest relative deviation of sample k of u from exact(t) over the run; largest |f_k / F - 1| and the largest
/// other-mode measure relative to u_k (printed: how pure the loading is).
struct Deviation {
  double err = 0, force = 0, cross = 0;
};
template <class Exact>
Deviation deviation(const CreepRun& r, int k, double F, Exact exact) {
  Deviation d;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double e = exact(r.t[i]);
    d.err = std::max(d.err, std::abs(r.u[i][k] - e) / std::abs(e));
    if (F != 0) d.force = std::max(d.force, std::abs(r.f[i][k] / F - 1));
    for (int j = 0; j < 6; ++j)
      if (j != k) d.cross = std::max(d.cross, std::abs(r.u[i][j] / modeScale(j)) / std::abs(r.u[i][k] / modeScale(k)));
  }
  return d;
}

TEST(KelvinVoigtCreep, ConstantLoadFollowsTheCreepFunction) {
  for (int k : {0, 1, 3, 4}) {
    Pair p = kelvinVoigtPair();
    const double K = stiffness(k), tau = relaxTime(k), t_end = 5 * tau;
    const double F = 1e-3 * modeScale(k) * K / (1 + 1 / kRg);  // u(inf) = 1e-3 L0 or 1e-3 rad
    applyModeLoad(p, k, F);
    System sys(p.agg, p.cfg);
    ASSERT_EQ(sys.internalCount(0), 6);
    EXPECT_NEAR(sys.bondLaw(0).K2[k], kRg * K, 1e-12 * kRg * K) << modeName(k);
    std::vector<double> y0(sys.size());
    sys.initialState(y0.data());
    const CreepRun r = integrate(sys, p, y0, t_end, 200);
    const Deviation d =
        deviation(r, k, F, [&](double t) { return F / (kRg * K) + F / K * (1 - std::exp(-t / tau)); });
    std::cout << "[kelvin_voigt creep] " << modeName(k) << ": max rel. error " << d.err << ", |f/F - 1| <= " << d.force
              << ", other modes / u_k <= " << d.cross << ", u(5 tau) K / F = " << r.u.back()[k] * K / F << " (exact "
              << 1 / kRg + 1 - std::exp(-5.0) << ")\n";
    EXPECT_LT(d.err, 1e-4) << modeName(k);
  }
}

TEST(BurgersCreep, ConstantLoadFollowsTheCreepFunction) {
  for (int k : {0, 1, 3, 4}) {
    Pair p = burgersPair();
    const double K1 = stiffness(k), K2 = kR2 * K1, tau1 = relaxTime(k), t2 = tau2(k), t_end = 5 * tau1;
    const double F = 1e-3 * modeScale(k) * K1 / (6 + 1 / kR2);  // u(5 tau1) <= 1e-3
    applyModeLoad(p, k, F);
    System sys(p.agg, p.cfg);
    ASSERT_EQ(sys.internalCount(0), 12);
    EXPECT_NEAR(sys.bondLaw(0).K2[k], K2, 1e-12 * K2) << modeName(k);
    EXPECT_NEAR(sys.bondLaw(0).invTau2[k], 1 / t2, 1e-12 / t2) << modeName(k);
    std::vector<double> y0(sys.size());
    sys.initialState(y0.data());
    const CreepRun r = integrate(sys, p, y0, t_end, 200);
    auto exact = [&](double t) { return F / K1 + F * t / (K1 * tau1) + F / K2 * (1 - std::exp(-t / t2)); };
    const Deviation d = deviation(r, k, F, exact);
    std::cout << "[burgers creep] " << modeName(k) << ": max rel. error " << d.err << ", |f/F - 1| <= " << d.force
              << ", other modes / u_k <= " << d.cross << "\n";
    EXPECT_LT(d.err, 1e-4) << modeName(k);
  }
}

/// Load for t1 = tau1 (2.5 tau2 in the normal and bending modes), then remove the load and follow the recovery for
/// 5 tau2: the instantaneous F/K1 and the Kelvin–Voigt part come back, the Maxwell flow F t1 / (K1 tau1) stays.
TEST(BurgersRecovery, UnloadRecoversTheKelvinVoigtPartOnly) {
  for (int k : {0, 1, 4}) {
    const double K1 = stiffness(k), K2 = kR2 * K1, tau1 = relaxTime(k), t2 = tau2(k), t1 = tau1, s_end = 5 * t2;
    const double F = 1e-3 * modeScale(k) * K1 / (6 + 1 / kR2);
    Pair load = burgersPair(), unload = burgersPair();
    applyModeLoad(load, k, F);
    applyModeLoad(unload, k, 0.0);
    System sl(load.agg, load.cfg), su(unload.agg, unload.cfg);
    std::vector<double> y0(sl.size());
    sl.initialState(y0.data());
    const CreepRun a = integrate(sl, load, y0, t1, 20);
    const CreepRun b = integrate(su, unload, a.y_end, s_end, 200);
    const double w1 = F * t1 / (K1 * tau1), w2 = F / K2 * (1 - std::exp(-t1 / t2));
    const Deviation d = deviation(b, k, 0.0, [&](double s) { return w1 + w2 * std::exp(-s / t2); });
    // the internal variables: w1 (Maxwell dashpot) unchanged by the unloading, w2 (Kelvin–Voigt) decays
    const VecW wa = sl.internalState(0, a.y_end.data()), wb = su.internalState(0, b.y_end.data());
    const double u_before = a.u.back()[k], u_after = b.u.back()[k];
    std::cout << "[burgers recovery] " << modeName(k) << ": max rel. error of the recovery curve " << d.err
              << "; u before unloading " << u_before << ", after 5 tau2 " << u_after << " (permanent w1 = " << w1
              << "), w1 " << wa[k] << " -> " << wb[k] << ", w2 " << wa[6 + k] << " -> " << wb[6 + k] << "\n";
    EXPECT_LT(d.err, 1e-4) << modeName(k);
    EXPECT_NEAR(wa[k], w1, 1e-4 * w1) << modeName(k);
    EXPECT_NEAR(wa[6 + k], w2, 1e-4 * w2) << modeName(k);
    // dw1/dt = f / (K1 tau1) with f ~ 0 after the unloading: the Maxwell part stays (1e-6: the drag lag and the
    // integrator's error on a stationary component), while 1e-3 of w1 is what the recovery would move it otherwise
    EXPECT_NEAR(wb[k], wa[k], 1e-6 * w1) << modeName(k);
    EXPECT_NEAR(wb[6 + k], w2 * std::exp(-s_end / t2), 1e-4 * w2 * std::exp(-s_end / t2)) << modeName(k);
  }
}

/// Normal mode, creep over 5 tau: work of the dead load = stored energy + internal dissipation + drag, each from the
/// System (measure(), the kMaxwellLoss and kDragLoss quadratures), and the split against the closed forms:
///   kelvin_voigt: stored 1/2 F^2 / (r_g K) + 1/2 K w^2, dashpot F w - 1/2 K w^2 (w = F/K (1 - e^{-t/tau}))
///   burgers:      stored 1/2 F^2 / K1 + 1/2 K2 w2^2, dashpots F w1 + F w2 - 1/2 K2 w2^2
/// and in both the drag of the sudden load step, 1/2 F^2 / K_instantaneous (the overdamped jump dissipates half of
/// the work F u0). Tolerances: balance 1e-8 of W (quadratures at rtol 1e-10); split 1e-6 (the integrator's
/// rtol 1e-9 on w, and the particle lag); drag 1e-4 (its lag part is c (du/dt)^2 t ~ t_p / tau (K_inst / K)^2
/// of it, 2e-6 here, and it is 1 % of W).
TEST(CreepEnergy, WorkIsStoredPlusDissipated) {
  for (const std::string model : {"kelvin_voigt", "burgers"}) {
    const bool kv = model == "kelvin_voigt";
    Pair p = kv ? kelvinVoigtPair() : burgersPair();
    const double K = stiffness(0), tau = relaxTime(0), T = 5 * tau;
    const double F = 1e-3 * kL0 * K / 7;
    applyModeLoad(p, 0, F);
    System sys(p.agg, p.cfg);
    std::vector<double> y0(sys.size());
    sys.initialState(y0.data());
    const CreepRun r = integrate(sys, p, y0, T, 4);
    const int D = sys.dofs();
    const double W = F * p.n0.dot(Vec3(r.y_end[D] - y0[D], r.y_end[D + 1] - y0[D + 1], r.y_end[D + 2] - y0[D + 2]));
    const double E = sys.measure(T, r.y_end.data()).bond_energy_J;
    const double Dint = r.q_end[kMaxwellLoss], Ddrag = r.q_end[kDragLoss];
    double E_exact, D_exact, drag_exact;
    if (kv) {
      const double w = F / K * (1 - std::exp(-T / tau));
      E_exact = 0.5 * F * F / (kRg * K) + 0.5 * K * w * w;
      D_exact = F * w - 0.5 * K * w * w;
      drag_exact = 0.5 * F * F / (kRg * K);
    } else {
      const double K2 = kR2 * K, w1 = F * T / (K * tau), w2 = F / K2 * (1 - std::exp(-T / tau2(0)));
      E_exact = 0.5 * F * F / K + 0.5 * K2 * w2 * w2;
      D_exact = F * w1 + F * w2 - 0.5 * K2 * w2 * w2;
      drag_exact = 0.5 * F * F / K;
    }
    const double balance = std::abs(W - (E + Dint + Ddrag)) / W;
    std::cout << "[creep energy] " << model << ": W " << W << " J, stored " << E << ", internal dissipation " << Dint
              << ", drag " << Ddrag << "; balance error " << balance << " of W; stored vs exact "
              << std::abs(E - E_exact) / E_exact << ", dissipation vs exact " << std::abs(Dint - D_exact) / D_exact
              << ", drag vs exact " << std::abs(Ddrag - drag_exact) / drag_exact << "\n";
    EXPECT_LT(balance, 1e-8) << model;
    EXPECT_NEAR(E, E_exact, 1e-6 * E_exact) << model;
    EXPECT_NEAR(Dint, D_exact, 1e-6 * D_exact) << model;
    EXPECT_NEAR(Ddrag, drag_exact, 1e-4 * drag_exact) << model;
  }
}

}  // namespace
}  // namespace ibond
