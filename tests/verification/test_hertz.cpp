// Verification of the Hertz wall contacts (models/hertz_contact.hpp) in the full system and run loop.
//
// Analytic solution (Hertz 1882; Johnson, Contact Mechanics, eq. 4.22): F = 4/3 E* sqrt(R) delta^{3/2},
// 1/E* = (1 - nu_p^2)/E_p + (1 - nu_w^2)/E_w, R = sphere radius (wall: infinite radius).
// 1. A sphere (R = 2.5e-6 m) prescribed at rest, touching the pin face and the plate; the plate moves down at
//    constant speed: delta = d(t), the sampled plate force equals the formula (tolerance 1e-3 relative, the
//    brief; the measured error is round-off).
// 2. The same sphere free (quasi-static, overdamped) between pin and plate: two Hertz contacts in series carry
//    the same force, d = delta_pin + delta_plate, so F = (d / (k_pin^{-2/3} + k_plate^{-2/3}))^{3/2},
//    k = 4/3 E* sqrt(R). The plate is slow (1e-7 m/s) so that the drag lag c v / F stays < 1e-4 for
//    d >= 5 % of the final displacement; tolerance 1e-3 relative.
// 3. Rim of the pin face (sphere centre outside the pin radius, above the face): the contact point is the
//    nearest rim point, e = ((rho - R_pin) e_rho, z - z_top), delta = r - |e|, F = 4/3 E* sqrt(r) delta^{3/2}
//    along e/|e|; side (below the face): along e_rho with delta = r - (rho - R_pin); face: along e_z.
//    The force vector is read from the overdamped rhs, F = c dx/dt with the documented drag
//    c = m / t_d, t_d = explicitCriticalStep()^2 / relaxation_time_s (system.hpp). Tolerance 1e-10 relative
//    (closed form, no integration); the position Jacobian is checked against central differences (1e-5).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "models/registry.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"
#include "tests/verification/sphere_between_walls.hpp"
#include "tests/verification/tight_run_settings.hpp"

namespace ibond {
namespace {

using namespace sphere_walls_test;

double hertz(double delta) { return delta > 0 ? 4.0 / 3.0 * estarWall() * std::sqrt(kR) * std::pow(delta, 1.5) : 0; }

RunSettings tightSettings() { return tightRunSettings(100); }

/// Sphere at the origin, pin face at z = -R (touching), plate face at z = +R (touching).
Agglomerate oneSphere() {
  Agglomerate a;
  a.particles = {{7, Vec3(0, 0, 0), kR}};
  return a;
}

TEST(HertzContact, PrescribedSpherePressedByPlate) {
  SystemConfig c = wallConfig();
  c.pin.top_z_m = -kR;
  c.plate_z0_m = kR;
  c.prescribed = {1};
  System sys(oneSphere(), c);
  const double d_max = 0.01 * kR, v = 1e-5;
  const RunResult r = runSimulation(sys, {{"load", 0.0, d_max / v, 0.0, v}}, tightSettings());
  ASSERT_EQ(r.samples.size(), 101u);
  double err = 0;
  for (const Sample& s : r.samples) {
    EXPECT_NEAR(s.displacement, v * s.t, 1e-12 * d_max);
    if (s.displacement <= 0) {
      EXPECT_EQ(s.m.plate_force_N, 0.0);
      continue;
    }
    const double F = hertz(s.displacement);
    err = std::max(err, std::abs(s.m.plate_force_N - F) / F);
    EXPECT_EQ(s.m.pin_force_N, 0.0);  // the prescribed sphere only touches the pin face (delta = 0)
    EXPECT_NEAR(s.m.contact_energy_J, 8.0 / 15.0 * estarWall() * std::sqrt(kR) * std::pow(s.displacement, 2.5),
                1e-9 * F * s.displacement);
  }
  std::cout << "[hertz prescribed] max rel. error of the plate force " << err << "\n";
  EXPECT_LT(err, 1e-3);
  // 4/3 E* sqrt(R) d^1.5 at d = 1 % R, computed by hand: E* = 2.11282e9 Pa.
  EXPECT_NEAR(r.samples.back().m.plate_force_N, 4.0 / 3.0 * 2.11282e9 * std::sqrt(kR) * std::pow(d_max, 1.5),
              1e-4 * r.samples.back().m.plate_force_N);
}

TEST(HertzContact, FreeSphereBetweenPinAndPlateInSeries) {
  SystemConfig c = wallConfig();
  c.pin.top_z_m = -kR;
  c.plate_z0_m = kR;
  System sys(oneSphere(), c);
  const double d_max = 0.01 * kR, v = 1e-7;
  const RunResult r = runSimulation(sys, {{"load", 0.0, d_max / v, 0.0, v}}, tightSettings());
  const double k = 4.0 / 3.0 * estarWall() * std::sqrt(kR);  // pin and plate have the same E*, R here
  double err = 0, err_balance = 0;
  for (const Sample& s : r.samples) {
    if (s.displacement < 0.05 * d_max) continue;
    const double F = std::pow(s.displacement / (2 * std::pow(k, -2.0 / 3.0)), 1.5);
    err = std::max(err, std::abs(s.m.plate_force_N - F) / F);
    err_balance = std::max(err_balance, std::abs(s.m.pin_force_N - s.m.plate_force_N) / F);
    EXPECT_EQ(s.m.contacts, 2);
  }
  std::cout << "[hertz series] max rel. error of the plate force " << err << ", pin/plate imbalance "
            << err_balance << "\n";
  EXPECT_LT(err, 1e-3);
  EXPECT_LT(err_balance, 1e-3);
  // The sphere sits at the middle (equal stiffness): z = -d/2.
  EXPECT_NEAR(r.final_state[2], -d_max / 2, 1e-3 * d_max);
  // Contact onset is logged for both walls.
  int on = 0;
  for (const EventRecord& e : r.events) on += e.kind == "contact_on";
  EXPECT_GE(on, 1);
}

/// Force vector on a free sphere from the overdamped rhs: F = c dx/dt.
Vec3 contactForce(System& sys, double t_relax, const double* y) {
  std::vector<double> f(sys.size());
  sys.rhs(0.0, y, f.data());
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(kR, 3);
  const double tc = sys.explicitCriticalStep();
  const double c = m * t_relax / (tc * tc);
  return c * Vec3(f[0], f[1], f[2]);
}

TEST(HertzContact, PinRimSideAndFaceContactGeometry) {
  const double Rp = 40e-6, zt = 0, delta0 = 2e-3 * kR;
  SystemConfig c = wallConfig();
  c.pin.radius_m = Rp;
  c.pin.center_x_m = 3e-6;
  c.pin.center_y_m = -2e-6;
  c.pin.top_z_m = zt;
  c.plate_z0_m = 1e-3;  // far away
  struct Place {
    const char* name;
    Vec3 x, normal;
  };
  std::vector<Place> places;
  const Vec3 centre(c.pin.center_x_m, c.pin.center_y_m, zt);
  for (double alpha_deg : {10.0, 45.0, 80.0}) {  // rim: normal inclined by alpha above the horizontal
    const double a = alpha_deg * std::numbers::pi / 180, phi = 0.7;
    const Vec3 er(std::cos(phi), std::sin(phi), 0);
    const Vec3 n = std::cos(a) * er + std::sin(a) * Vec3::UnitZ();
    places.push_back({"rim", centre + Rp * er + (kR - delta0) * n, n});
  }
  {
    const Vec3 er(std::cos(2.0), std::sin(2.0), 0);  // side, below the face
    places.push_back({"side", centre + (Rp + kR - delta0) * er - 0.3 * kR * Vec3::UnitZ(), er});
    places.push_back({"face", centre + 0.5 * Rp * er + (kR - delta0) * Vec3::UnitZ(), Vec3::UnitZ()});
  }
  for (const Place& pl : places) {
    Agglomerate a;
    a.particles = {{1, pl.x, kR}};
    System sys(a, c);
    std::vector<double> y(sys.size());
    sys.initialState(y.data());
    const Vec3 F = contactForce(sys, c.relaxation_time_s, y.data());
    const double F0 = hertz(delta0);
    EXPECT_NEAR((F - F0 * pl.normal).norm(), 0.0, 1e-10 * F0) << pl.name << " F = " << F.transpose();
    const Measures m = sys.measure(0.0, y.data());
    EXPECT_NEAR(m.pin_force_N, F0 * pl.normal.z(), 1e-10 * F0) << pl.name;
    EXPECT_EQ(m.contacts, 1) << pl.name;

    // Position Jacobian of the contact force (drives CVODE's Newton) against central differences of the rhs.
    std::vector<double> jac(sys.pattern().nnz());
    sys.jacobian(0.0, y.data(), jac.data());
    const auto& cp = sys.pattern().colPtr();
    const auto& ri = sys.pattern().rowIdx();
    const double h = 1e-6 * delta0;
    std::vector<double> fp(sys.size()), fm(sys.size());
    double jmax = 0, jerr = 0;
    for (int col = 0; col < 3; ++col) {
      std::vector<double> yp = y, ym = y;
      yp[col] += h, ym[col] -= h;
      sys.rhs(0.0, yp.data(), fp.data());
      sys.rhs(0.0, ym.data(), fm.data());
      for (int row = 0; row < 3; ++row) {
        double a_ = 0;
        for (Index k = cp[col]; k < cp[col + 1]; ++k)
          if (ri[k] == row) a_ = jac[k];
        const double fd = (fp[row] - fm[row]) / (2 * h);
        jmax = std::max(jmax, std::abs(fd));
        jerr = std::max(jerr, std::abs(a_ - fd));
      }
    }
    EXPECT_LT(jerr, 1e-5 * jmax) << pl.name << ": analytic vs finite-difference Jacobian";
  }
}

}  // namespace
}  // namespace ibond
