// The explicit integrator (solver/explicit_integrator.hpp) against analytic solutions and conservation laws, on the
// one-bond pair of bond_pair_fixture.hpp (no walls, elastic bond, no dashpots unless stated):
//  - harmonic oscillation: particle 0 clamped, particle 1 released from a stretch u0 along the axis: the normal
//    force passes through the centres, so u(t) = u0 cos(omega t), omega^2 = K_n / m; the period from the zero
//    crossings over 10 periods must match 2 pi sqrt(m / K_n). Velocity Verlet's own period error is
//    (omega h)^2 / 24 (sin(omega_h h / 2) = omega h / 2; omega h = 0.744 S here, the damping factor of the default
//    contact zeta = 0.3 being part of the step), so the test allows (0.2)^2 / 12, and the error must fall by
//    4 (3 to 5) when h is halved: second order;
//  - energy conservation: both particles free, particle 1 launched with a generic velocity and angular velocity
//    (every mode rings): kinetic + bond energy is conserved up to an oscillating O(h^2) error (Verlet conserves a
//    shadow energy; the amplitude is ~(omega h)^2 / 8 of the mode's energy); its largest deviation over 20 normal
//    periods must be below 1e-2 of E0 at S = 0.2 ((omega h)^2 / 8 at omega h = 0.28; the step includes the
//    damping factor of the default contact zeta = 0.3, 0.744, and the free pair's fastest, shear-rotation mode is
//    faster than its normal mode) and fall by 3 to 5 when h is halved;
//  - stability: the same launch at S = 0.2 stays bounded (covered above), at S = 1.9 (omega_n h = 2.7 > 2, the
//    central-difference limit) the energy grows by more than 1e3 within 400 steps;
//  - breakage at step granularity: particle 1 pulled at constant speed v from the clamped particle 0: sigma =
//    E u / L0 reaches sigma_max at t_b = sigma_max L0 / (E v); the run loop must break the bond at the first step
//    end at or after t_b, i.e. 0 <= t_event - t_b < h.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "bond_pair_fixture.hpp"
#include "solver/explicit_integrator.hpp"
#include "solver/simulation.hpp"

namespace ibond {
namespace {

using namespace bond_pair;

double particleMass() { return 3000 * 4.0 / 3.0 * std::numbers::pi * std::pow(kR, 3); }

bond_pair::Pair elasticPair(bool clamp0, std::map<std::string, double> extra = {}) {
  extra.emplace("damping_ratio", 0.0);
  Pair p = makePair("elastic", extra);
  p.cfg.mode = SolverMode::Inertial;
  p.cfg.prescribed = {char(clamp0 ? 1 : 0), 0};
  return p;
}

/// Steps sys from y0 to t_end with safety factor S; calls f(t, y) after every step.
template <class F>
double integrate(System& sys, std::vector<double> y, double S, double t_end, F&& f) {
  Integrator::Options o;
  auto integ = makeExplicitIntegrator(sys, o, {S}, 0.0, y.data());
  integ->setStopTime(t_end);
  double t = 0;
  for (;;) {
    const auto st = integ->step(t, y.data());
    f(t, y);
    if (st == Integrator::Status::StopTime) break;
  }
  return integ->lastStep();
}

/// Period of the clamped pair's normal oscillation from the zero crossings of u (10 periods), relative error.
double periodError(double S) {
  Pair p = elasticPair(true);
  System sys(p.agg, p.cfg);
  std::vector<double> y(sys.size());
  sys.initialState(y.data());
  const double u0 = 1e-9, T = 2 * std::numbers::pi * std::sqrt(particleMass() / stiffness(0));
  y[12] += u0;  // particle 1: x
  std::vector<double> crossings;
  double u_prev = u0, t_prev = 0;
  integrate(sys, y, S, 10.2 * T, [&](double t, const std::vector<double>& s) {
    const double u = s[12] - kL0;
    if ((u_prev > 0) != (u > 0)) crossings.push_back(t_prev + (t - t_prev) * u_prev / (u_prev - u));
    u_prev = u, t_prev = t;
  });
  EXPECT_EQ(crossings.size(), 20u);
  const double T_meas = 2 * (crossings.back() - crossings.front()) / (crossings.size() - 1);
  return std::abs(T_meas / T - 1);
}

TEST(ExplicitIntegrator, BondOscillatesWithTheAnalyticPeriodToSecondOrder) {
  const double e1 = periodError(0.2), e2 = periodError(0.1);
  // omega h <= S here (K_max = K_n, m_min = m): Verlet's period error is below S^2 / 24
  EXPECT_LT(e1, 2 * 0.2 * 0.2 / 24);
  EXPECT_GT(e1 / e2, 3.0);
  EXPECT_LT(e1 / e2, 5.0);
  std::cout << "[explicit] period error " << e1 << " (S = 0.2), " << e2 << " (S = 0.1): ratio " << e1 / e2 << "\n";
}

/// Largest |E - E0| / E0 of the free pair launched in every mode, over 20 normal periods (or n_steps steps).
double energyDrift(double S, double periods, long* steps = nullptr) {
  Pair p = elasticPair(false);
  System sys(p.agg, p.cfg);
  std::vector<double> y(sys.size());
  sys.initialState(y.data());
  y[12 + 6] = 1e-3, y[12 + 7] = 0.6e-3, y[12 + 8] = -0.4e-3;  // particle 1: v [m/s]
  y[12 + 9] = 100, y[12 + 10] = -50, y[12 + 11] = 70;        // omega [rad/s]
  auto energy = [&](double t, const std::vector<double>& s) {
    const Measures m = sys.measure(t, s.data());
    return m.kinetic_energy_J + m.bond_energy_J;
  };
  const double E0 = energy(0, y);
  const double T = 2 * std::numbers::pi * std::sqrt(0.5 * particleMass() / stiffness(0));
  double worst = 0;
  long n = 0;
  integrate(sys, y, S, periods * T, [&](double t, const std::vector<double>& s) {
    worst = std::max(worst, std::abs(energy(t, s) - E0) / E0);
    ++n;
  });
  if (steps) *steps = n;
  return worst;
}

TEST(ExplicitIntegrator, UndampedEnergyIsConservedToSecondOrder) {
  const double e1 = energyDrift(0.2, 20), e2 = energyDrift(0.1, 20);
  EXPECT_LT(e1, 1e-2);
  EXPECT_GT(e1 / e2, 3.0);
  EXPECT_LT(e1 / e2, 5.0);
  std::cout << "[explicit] energy error over 20 periods " << e1 << " (S = 0.2), " << e2 << " (S = 0.1): ratio "
            << e1 / e2 << "\n";
}

TEST(ExplicitIntegrator, BlowsUpAboveTheCriticalStep) {
  long steps = 0;
  const double T = 2 * std::numbers::pi * std::sqrt(0.5 * particleMass() / stiffness(0));
  const double h = 1.9 * std::sqrt(particleMass() / stiffness(0));
  const double periods = 400 * h / T;
  const double e = energyDrift(1.9, periods, &steps);
  EXPECT_TRUE(!(e < 1e3)) << "energy error " << e << " after " << steps << " steps at S = 1.9";
  std::cout << "[explicit] S = 1.9: energy error " << e << " after " << steps << " steps\n";
}

TEST(ExplicitIntegrator, BondBreaksAtTheAnalyticTimeWithinOneStep) {
  const double sigma_max = 1e7, v = 0.01;
  Pair p = elasticPair(true, {{"tensile_strength_Pa", sigma_max}});
  p.cfg.prescribed = {1, 1};
  p.cfg.prescribed_velocity = {Vec3::Zero(), Vec3(v, 0, 0)};
  System sys(p.agg, p.cfg);
  const double t_b = sigma_max * kL0 / (kE * v);
  RunSettings rs;
  rs.solver.mode = SolverMode::Inertial;
  rs.solver.integrator = IntegratorChoice::Explicit;
  rs.samples_per_segment = 10;
  const RunResult r = runSimulation(sys, {{"pull", 0.0, 2 * t_b, 0.0, 0.0}}, rs);
  ASSERT_TRUE(r.explicit_stats.has_value());
  const double h = r.explicit_stats->step_max_s;
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].kind, "bond_tensile");
  EXPECT_GE(r.events[0].t - t_b, -1e-12 * t_b);
  EXPECT_LT(r.events[0].t - t_b, h);
  std::cout << "[explicit] breakage at " << r.events[0].t << " s, analytic " << t_b << " s, step " << h << " s\n";
}

}  // namespace
}  // namespace ibond
