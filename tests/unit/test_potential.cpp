// The potential of the loads (System::rhsWithPotential), the merit of the event relaxation's energy variant
// (solver.relaxation_merit = "energy", relaxation.hpp): with the internal variables, contact states and plate held,
//   U = sum_bonds U_b(u, w) + sum_contacts U_c(delta) + U_rig - sum_p F_ext,p . x_p,
// and the particle loads are its negative gradient, F_p = -dU/dx_p and T_p = -dU/dtheta_p (theta_p: a rotation of
// particle p about a world axis). Checked by central differences on the N = 150 scaling-template agglomerate with
// the plate 2 um below and the pin face 1 um above their preload positions (Maxwell bonds, Hertz contacts with the
// pin and the plate), particles displaced at random by up to 2 nm
// and rotated by up to 2e-4 rad so that every bond mode is loaded, with a constant external force on every other
// particle. The loads are read from the inertial mode's rhs at rest (dv/dt = F/m, domega/dt = T/I, I = 2/5 m r^2;
// the dashpots carry no load at zero velocity). Steps: 1e-12 m and 1e-7 rad, central. Each of the 6 N load
// components (torques over the radius) must agree to 1e-6 of itself plus a floor of 1e-3 of the largest load
// (the FD round-off, ~eps U / h, is ~1e-10 of the largest load). The rig term (machine
// compliance, quasi-static mode only) is not in this check; the rig's energy balance test covers its energy.
// hasPotential: true for this system; false with friction (slip states) or an external torque.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "../scaling_template_case.hpp"
#include "io/agglomerate_input.hpp"
#include "io/setup.hpp"
#include "models/registry.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

struct Loaded {
  Agglomerate agg;
  SystemConfig cfg;
  Segment first;
};

Loaded templateOnThePin() {
  const Case c = scalingTemplateCase(150, "test_potential");
  Loaded l{loadAgglomerate(c), {}, {}};
  const Setup setup = makeSetup(c, l.agg);
  l.cfg = setup.config;
  l.first = setup.segments.front();
  return l;
}

TEST(Potential, LoadsAreItsNegativeGradient) {
  Loaded l = templateOnThePin();
  l.cfg.mode = SolverMode::Inertial;
  const int np = static_cast<int>(l.agg.particles.size());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto rand3 = [&](double s) { return Vec3(u(rng), u(rng), u(rng)) * s; };
  l.cfg.external_force.assign(np, Vec3::Zero());
  for (int p = 0; p < np; p += 2) l.cfg.external_force[p] = rand3(1e-5);
  l.cfg.pin.top_z_m = *l.cfg.pin.top_z_m + 1e-6;
  System sys(l.agg, l.cfg);
  ASSERT_TRUE(sys.hasPotential());
  sys.plate() = {l.first.t_start, l.first.d_start + 2e-6, 0.0};
  const int D = sys.dofs();
  ASSERT_EQ(D, 12);
  std::vector<double> y(sys.size()), ydot(sys.size());
  sys.initialState(y.data());
  for (int p = 0; p < np; ++p) {
    const Vec3 dx = rand3(2e-9), dg = rand3(1e-4);
    for (int k = 0; k < 3; ++k) y[p * D + k] += dx[k], y[p * D + 3 + k] += dg[k];
  }
  const double t = l.first.t_start;
  sys.rhsWithPotential(t, y.data(), ydot.data());
  const auto U = [&](const std::vector<double>& s) {
    std::vector<double> scratch(s.size());
    return sys.rhsWithPotential(t, s.data(), scratch.data());
  };
  const auto compose = [](const Vec3& g1, const Vec3& g2) {  // R(g1) R(g2) as a Gibbs vector
    return Vec3((g1 + g2 + g1.cross(g2)) / (1 - g1.dot(g2)));
  };
  struct Check {
    double load, minus_gradient;
  };
  std::vector<Check> checks;
  const double hx = 1e-12, ht = 1e-7;
  for (int p = 0; p < np; ++p) {
    const double m = sys.mass(p), I = 0.4 * m * sys.radius(p) * sys.radius(p);
    for (int k = 0; k < 3; ++k) {
      const double F = m * ydot[p * D + 6 + k], T = I * ydot[p * D + 9 + k];
      std::vector<double> yp = y, ym = y;
      yp[p * D + k] += hx, ym[p * D + k] -= hx;
      const double dUdx = (U(yp) - U(ym)) / (2 * hx);
      Vec3 axis = Vec3::Zero();
      axis[k] = 1;
      const Vec3 g(y[p * D + 3], y[p * D + 4], y[p * D + 5]);
      const Vec3 gp = compose(std::tan(0.5 * ht) * axis, g), gm = compose(-std::tan(0.5 * ht) * axis, g);
      yp = y, ym = y;
      for (int c = 0; c < 3; ++c) yp[p * D + 3 + c] = gp[c], ym[p * D + 3 + c] = gm[c];
      const double dUdtheta = (U(yp) - U(ym)) / (2 * ht);
      checks.push_back({F, -dUdx});
      checks.push_back({T / sys.radius(p), -dUdtheta / sys.radius(p)});
    }
  }
  double largest = 0, worst = 0;
  for (const Check& c : checks) largest = std::max(largest, std::abs(c.load));
  for (const Check& c : checks)
    worst = std::max(worst, std::abs(c.load - c.minus_gradient) / (std::abs(c.load) + 1e-3 * largest));
  const int contacts = sys.measure(t, y.data()).contacts;
  std::cout << checks.size() << " load components, largest " << largest << " N, " << contacts
            << " contacts; max |load + dU/dq| / (|load| + 1e-3 largest) = " << worst << "\n";
  ASSERT_GT(largest, 0.0);
  EXPECT_GE(contacts, 4);  // the contact terms are in the check
  EXPECT_LT(worst, 1e-6);
}

TEST(Potential, NoneWithFrictionOrAnExternalTorque) {
  Loaded l = templateOnThePin();
  SystemConfig torque = l.cfg;
  torque.external_torque.assign(l.agg.particles.size(), Vec3::Zero());
  EXPECT_TRUE(System(l.agg, torque).hasPotential());  // zero torques: still a potential
  torque.external_torque[3] = Vec3(0, 0, 1e-12);
  EXPECT_FALSE(System(l.agg, torque).hasPotential());
  SystemConfig friction = l.cfg;
  friction.contact =
      resolveModelParams(*findModel("contact", "hertz_mindlin"), {{"friction_coefficient", 0.4}}, "test_potential");
  EXPECT_FALSE(System(l.agg, friction).hasPotential());
}

}  // namespace
}  // namespace ibond
