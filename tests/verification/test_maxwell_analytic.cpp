// Verification of the Maxwell bond law (models/maxwell_bond.hpp) through the full ODE system (System + Integrator).
//
// Analytic solution. Each mode k of a Maxwell bond is a spring K_k in series with a dashpot:
//   f_k = K_k (u_k - w_k),  tau_k dw_k/dt = u_k - w_k,  w_k(0) = 0,
//   K = (E A, G A, G A, G J, E I, E I) / L0,  tau = eta/E (normal, bending), eta/G (shear, twist).
// - constant stretch rate u_k = r t:  f_k(t) = K_k r tau_k (1 - e^{-t/tau_k});
// - held stretch u_k = u0 from t = 0:   f_k(t) = K_k u0 e^{-t/tau_k};
// - elastic bond ("elastic" model, no dashpot): f_k = K_k u_k (held: constant; ramp: K_k r t).
// Two bonded spheres, walls off, both particles prescribed: particle 0 at rest, particle 1 with a constant
// velocity (normal: along the bond axis n0; shear: along t0 / s0) or angular velocity (twist: about n0; bending:
// about t0 / s0). The exact measures of that motion are u_n = v t, u_s = L0 v t / sqrt(L0^2 + v^2 t^2) and
// u_t = u_b = sin(Omega t); the total deformation is kept at 1e-3 (L0 or rad) over 5 tau, so u is linear to
// ~5e-7 and the closed forms above apply. The integration runs in the quasi-static mode with rtol 1e-9, by CVODES
// and (constant rate) by IDAS with the particle coordinates out of the error test, as the quasi-static default,
// with both of its linear solvers (KLU; GMRES preconditioned by a kept KLU factorisation).
// Tolerances: every sample (200 over 5 tau) within 1e-4 relative of the closed form (the brief), and within
// 1e-6 relative of the exact convolution f = K (u - w), w = 1/tau int_0^t e^{-(t-s)/tau} u(s) ds, evaluated by
// composite Simpson quadrature for the exact (slightly nonlinear) u(t).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <numbers>
#include <vector>

#include "models/registry.hpp"
#include "solver/integrator.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"
#include "tests/verification/bond_pair_fixture.hpp"

namespace ibond {
namespace {

using namespace bond_pair;

Pair makePair(const std::string& model) {
  return bond_pair::makePair(model, model == "maxwell" ? std::map<std::string, double>{{"viscosity_Pa_s", kEta}}
                                                       : std::map<std::string, double>{});
}

struct Trace {
  std::vector<double> t;
  std::vector<Vec6> f;  // spring forces of bond 0
};

/// Integrates the system from y0 over [0, t_end] with CVODES or IDAS and samples the spring forces at n equidistant
/// times (the integrator's interpolant, as runSimulation samples). IDAS runs as in the quasi-static mode: the
/// particle coordinates out of the local error test, the Maxwell variables in it.
Trace integrate(System& sys, std::vector<double> y, double t_end, int n, IntegratorKind kind = IntegratorKind::Cvode,
                bool krylov = false) {
  const Integrator::Callbacks cb = bond_pair::systemCallbacks(sys);
  Integrator::Options o = bond_pair::tightOptions(sys, t_end);
  if (kind == IntegratorKind::Ida) o.error_controlled = sys.slavedCoordinatesMask();
  o.krylov = krylov;
  const auto ip = makeIntegrator(kind, sys.pattern(), cb, o, 0.0, y.data());
  Integrator& integ = *ip;
  integ.setStopTime(t_end);
  Trace tr;
  bond_pair::sampleUniformly(integ, sys.size(), t_end, n, y.data(), [&](double ts, const double* ys) {
    tr.t.push_back(ts);
    tr.f.push_back(sys.bondSpringForces(0, ys));
  });
  return tr;
}

/// Exact Maxwell force K (u(t) - w(t)) for a given u(s), w(0) = 0, at the times ts (ascending), by the exact
/// recursion w(t + h) = e^{-h/tau} w(t) + 1/tau int e^{-(t+h-s)/tau} u(s) ds with composite Simpson (m panels).
std::vector<double> exactMaxwell(const std::function<double(double)>& u, double K, double tau,
                                 const std::vector<double>& ts, int m = 40) {
  std::vector<double> out;
  double w = 0, t0 = 0;
  for (double t1 : ts) {
    const double h = (t1 - t0) / (2 * m);
    double s = 0;
    for (int i = 0; i <= 2 * m; ++i) {
      const double si = t0 + i * h, wt = (i == 0 || i == 2 * m) ? 1 : (i % 2 ? 4 : 2);
      s += wt * std::exp(-(t1 - si) / tau) * u(si);
    }
    w = std::exp(-(t1 - t0) / tau) * w + s * h / 3 / tau;
    out.push_back(K * (u(t1) - w));
    t0 = t1;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------------

TEST(MaxwellAnalytic, LawConstantsMatchSection) {
  Pair p = makePair("maxwell");
  System sys(p.agg, p.cfg);
  const BondLaw& law = sys.bondLaw(0);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(law.K[k], stiffness(k), 1e-12 * stiffness(k)) << modeName(k);
    EXPECT_NEAR(law.invTau[k], 1 / relaxTime(k), 1e-12 / relaxTime(k)) << modeName(k);
  }
  EXPECT_NEAR(relaxTime(0), 5e-3, 1e-15);
}

/// Constant stretch rate, one mode at a time: f_k = K r tau (1 - e^{-t/tau}) over 5 tau.
TEST(MaxwellAnalytic, ConstantRateAllModes) {
  for (int variant = 0; variant < 3; ++variant)  // CVODES, IDAS with KLU, IDAS with KLU-preconditioned GMRES
  for (int k = 0; k < 6; ++k) {
    const IntegratorKind kind = variant == 0 ? IntegratorKind::Cvode : IntegratorKind::Ida;
    const bool krylov = variant == 2;
    const char* iname = variant == 0 ? " (CVODES)" : variant == 1 ? " (IDAS)" : " (IDAS, GMRES)";
    Pair p = makePair("maxwell");
    const double tau = relaxTime(k), K = stiffness(k), t_end = 5 * tau;
    const bool angular = k >= 3;
    const double rate = 1e-3 * (angular ? 1.0 : kL0) / t_end;  // total deformation 1e-3 (rad or L0)
    const Vec3 dir = (k == 0 || k == 3) ? p.n0 : ((k == 1 || k == 4) ? p.t0 : p.s0);
    (angular ? p.cfg.prescribed_angular_velocity : p.cfg.prescribed_velocity)[1] = rate * dir;
    System sys(p.agg, p.cfg);
    std::vector<double> y0(sys.size());
    sys.initialState(y0.data());
    const Trace tr = integrate(sys, y0, t_end, 200, kind, krylov);

    std::function<double(double)> u;
    if (k == 0) u = [rate](double t) { return rate * t; };
    else if (!angular) u = [rate](double t) { return kL0 * rate * t / std::hypot(kL0, rate * t); };
    else u = [rate](double t) { return std::sin(rate * t); };
    const std::vector<double> exact = exactMaxwell(u, K, tau, tr.t);

    double err_closed = 0, err_exact = 0, err_other = 0;
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
      const double closed = K * rate * tau * (1 - std::exp(-tr.t[i] / tau));
      const double f = tr.f[i][k];
      err_closed = std::max(err_closed, std::abs(f - closed) / closed);
      err_exact = std::max(err_exact, std::abs(f - exact[i]) / exact[i]);
      // A pure normal / twist motion loads no other mode (shear and bending couple with each other only).
      if (k == 0 || k == 3)
        for (int j = 0; j < 6; ++j)
          if (j != k) err_other = std::max(err_other, std::abs(tr.f[i][j]) / closed);
    }
    std::cout << "[maxwell rate] " << modeName(k) << iname << ": max rel. error vs closed form " << err_closed
              << ", vs exact convolution " << err_exact << "\n";
    EXPECT_LT(err_closed, 1e-4) << modeName(k) << iname;
    EXPECT_LT(err_exact, 1e-6) << modeName(k) << iname;
    EXPECT_LT(err_other, 1e-9) << modeName(k) << iname;
    // Sanity: the force approaches the plateau K r tau (1 - e^{-5}).
    EXPECT_NEAR(tr.f.back()[k], K * rate * tau * (1 - std::exp(-5.0)), 1e-4 * K * rate * tau) << modeName(k) << iname;
  }
}

/// Held stretch: particle 1 displaced / rotated at t = 0 with w = 0, everything at rest: f_k = K u0 e^{-t/tau}.
TEST(MaxwellAnalytic, HeldStretchRelaxationAllModes) {
  for (int k = 0; k < 6; ++k) {
    Pair p = makePair("maxwell");
    const double tau = relaxTime(k), K = stiffness(k), t_end = 5 * tau;
    System sys(p.agg, p.cfg);
    std::vector<double> y0(sys.size());
    sys.initialState(y0.data());
    const Vec3 dir = (k == 0 || k == 3) ? p.n0 : ((k == 1 || k == 4) ? p.t0 : p.s0);
    const int D = sys.dofs();
    double u0;
    if (k < 3) {
      const double d = 1e-3 * kL0;
      for (int c = 0; c < 3; ++c) y0[D + c] += d * dir[c];
      u0 = k == 0 ? d : kL0 * d / std::hypot(kL0, d);
    } else {
      const double angle = 1e-3;
      for (int c = 0; c < 3; ++c) y0[D + 3 + c] = std::tan(angle / 2) * dir[c];  // Gibbs vector
      u0 = std::sin(angle);
    }
    ASSERT_NEAR(sys.bondSpringForces(0, y0.data())[k], K * u0, 1e-9 * K * u0) << modeName(k);
    const Trace tr = integrate(sys, y0, t_end, 200);
    double err = 0;
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
      const double exact = K * u0 * std::exp(-tr.t[i] / tau);
      err = std::max(err, std::abs(tr.f[i][k] - exact) / exact);
    }
    std::cout << "[maxwell hold] " << modeName(k) << ": max rel. error " << err << " (F(5 tau)/F0 = "
              << tr.f.back()[k] / (K * u0) << ")\n";
    EXPECT_LT(err, 1e-4) << modeName(k);
    EXPECT_NEAR(tr.f.back()[k] / (K * u0), std::exp(-5.0), 1e-6) << modeName(k);
  }
}

/// Elastic bond: a held stretch keeps its force, a constant rate gives f = K r t (no relaxation).
TEST(MaxwellAnalytic, ElasticBondHoldsForce) {
  for (int k : {0, 1, 3, 4}) {
    const double t_end = 25e-3;
    // held
    {
      Pair p = makePair("elastic");
      System sys(p.agg, p.cfg);
      EXPECT_EQ(sys.size(), Index(2 * sys.dofs())) << "elastic bond has no internal state";
      std::vector<double> y0(sys.size());
      sys.initialState(y0.data());
      const Vec3 dir = (k == 0 || k == 3) ? p.n0 : p.t0;
      const int D = sys.dofs();
      if (k < 3)
        for (int c = 0; c < 3; ++c) y0[D + c] += 1e-3 * kL0 * dir[c];
      else
        for (int c = 0; c < 3; ++c) y0[D + 3 + c] = std::tan(0.5e-3) * dir[c];
      const double f0 = sys.bondSpringForces(0, y0.data())[k];
      const double u0 = k == 0 ? 1e-3 * kL0 : (k < 3 ? kL0 * 1e-3 * kL0 / std::hypot(kL0, 1e-3 * kL0) : std::sin(1e-3));
      EXPECT_NEAR(f0, stiffness(k) * u0, 1e-9 * std::abs(f0)) << modeName(k);
      const Trace tr = integrate(sys, y0, t_end, 50);
      double err = 0;
      for (const Vec6& f : tr.f) err = std::max(err, std::abs(f[k] - f0) / f0);
      EXPECT_LT(err, 1e-9) << "elastic hold " << modeName(k);
    }
    // ramp
    {
      Pair p = makePair("elastic");
      const bool angular = k >= 3;
      const double rate = 1e-3 * (angular ? 1.0 : kL0) / t_end;
      const Vec3 dir = (k == 0 || k == 3) ? p.n0 : p.t0;
      (angular ? p.cfg.prescribed_angular_velocity : p.cfg.prescribed_velocity)[1] = rate * dir;
      System sys(p.agg, p.cfg);
      std::vector<double> y0(sys.size());
      sys.initialState(y0.data());
      const Trace tr = integrate(sys, y0, t_end, 50);
      double err = 0;
      for (std::size_t i = 0; i < tr.t.size(); ++i) {
        const double f = stiffness(k) * rate * tr.t[i];
        err = std::max(err, std::abs(tr.f[i][k] - f) / f);
      }
      EXPECT_LT(err, 1e-4) << "elastic ramp " << modeName(k);
    }
  }
}

/// The same normal-mode ramp through runSimulation (the production loop): the sampled bond energy equals
/// f^2 / (2 K) with f = K r tau (1 - e^{-t/tau}) (only the normal mode is loaded).
TEST(MaxwellAnalytic, ConstantRateThroughRunSimulation) {
  Pair p = makePair("maxwell");
  const double tau = relaxTime(0), K = stiffness(0), t_end = 5 * tau, rate = 1e-3 * kL0 / t_end;
  p.cfg.prescribed_velocity[1] = rate * p.n0;
  System sys(p.agg, p.cfg);
  RunSettings rs;
  rs.solver.rtol = 1e-9;
  rs.solver.atol_position_m = 1e-21;
  rs.solver.atol_angle_rad = 1e-16;
  rs.solver.relax_at_events = false;
  rs.samples_per_segment = 100;
  const RunResult r = runSimulation(sys, {{"hold", 0.0, t_end, 0.0, 0.0}}, rs);
  ASSERT_EQ(r.samples.size(), 101u);
  double err = 0;
  for (const Sample& s : r.samples) {
    if (s.t <= 0) continue;
    const double f = K * rate * tau * (1 - std::exp(-s.t / tau));
    err = std::max(err, std::abs(s.m.bond_energy_J - f * f / (2 * K)) / (f * f / (2 * K)));
  }
  std::cout << "[maxwell runSimulation] normal: max rel. error of the bond energy " << err << "\n";
  EXPECT_LT(err, 2e-4);  // energy ~ f^2: twice the relative force error
  EXPECT_EQ(r.samples.back().m.intact_bonds, 1);
  const Vec3 x1 = Eigen::Map<const Vec3>(r.final_state.data() + sys.dofs());
  EXPECT_NEAR((x1 - Vec3(kL0, 0, 0) - rate * t_end * p.n0).norm(), 0.0, 1e-6 * rate * t_end);
}

}  // namespace
}  // namespace ibond
