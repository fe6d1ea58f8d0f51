// Verification of the Hertz–Mindlin friction (models/hertz_mindlin_contact.hpp) in the full system, inertial mode.
//
// A rigid sled (three spheres r = 10 um in a touching equilateral triangle, joined by stiff elastic bonds) rests on
// the pin's flat end face (radius 1 mm, steel) under a constant body acceleration g tilted by theta from the face
// normal: F_p = m_p g (sin theta, 0, -cos theta) — an incline. Coulomb: the sled sticks for tan theta < mu and
// otherwise slides with the acceleration a = g (sin theta - mu cos theta) (no rolling: the bonds hold the spheres).
// g = 1e6 m/s^2 (a test value, not gravity) gives overlaps ~7e-9 m, far above the round-off of the positions.
// Regularisation: a sliding contact carries the overstress k_t tau_s v; with tau_s = 1e-13 s it is < 1e-3 of
// mu F_n at the speeds reached (v <= 10 m/s, k_t ~ 3e3 N/m, mu F_n ~ 4e-6 N), so the Coulomb values are the
// reference with tolerance 1e-2 (acceleration) — the measured error is printed.
// Checks:
//  1. theta above atan(mu): a from the x velocity at two times, within 1 % of g (sin theta - mu cos theta); every
//     contact reports exactly one stick (when it touches) and then one slip event, and nothing after (no
//     chattering; the hysteresis rule of system_friction.cpp); energy: work of the body force = kinetic + stored +
//     dissipated (friction slip work, dashpots) within 1e-3 of the work.
//  2. theta below atan(mu): the sled stays (displacement between the two times < 1e-6 of the distance it would
//     slide frictionless), and no stick/slip event is reported after it has seated (t > 2 us).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <vector>

#include "models/registry.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"
#include "tests/verification/inertial_friction_settings.hpp"

namespace ibond {
namespace {

constexpr double kR = 10e-6, kRho = 3000, kG = 1e6, kMu = 0.3;

struct Sled {
  Agglomerate agg;
  SystemConfig cfg;
  double mass = 0;
};

Sled makeSled(double theta) {
  Sled s;
  const double zc = kR;  // sphere centres at z = r: touching the face z = 0
  for (int k = 0; k < 3; ++k) {
    const double phi = 2 * std::numbers::pi * k / 3;
    const double rc = 2 * kR / std::sqrt(3.0);  // circumradius of the triangle with side 2 r
    s.agg.particles.push_back({k + 1, Vec3(rc * std::cos(phi), rc * std::sin(phi), zc), kR});
  }
  s.agg.bonds = {{0, 1, 0.5 * kR}, {1, 2, 0.5 * kR}, {2, 0, 0.5 * kR}};
  SystemConfig& c = s.cfg;
  c.mode = SolverMode::Inertial;
  c.material.density_kg_m3 = kRho;
  c.material.youngs_modulus_Pa = 5e9;
  c.material.poisson_ratio = 0.25;
  c.bond = resolveModelParams(*findModel("bond", "elastic"),
                              {{"youngs_modulus_Pa", 5e9}, {"tensile_strength_Pa", kInf}, {"shear_strength_Pa", kInf},
                               {"damping_ratio", 0.5}},
                              "test_friction");
  c.contact = resolveModelParams(*findModel("contact", "hertz_mindlin"),
                                 {{"damping_ratio", 0.5}, {"friction_coefficient", kMu}, {"slip_time_s", 1e-13}},
                                 "test_friction");
  c.pin.radius_m = 1e-3;
  c.pin.top_z_m = 0.0;
  c.plate_z0_m = 1.0;  // far above: never touched
  c.walls = true;
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(kR, 3);
  s.mass = 3 * m;
  c.external_force.assign(3, m * kG * Vec3(std::sin(theta), 0, -std::cos(theta)));
  return s;
}

RunSettings settings() { return friction_test::inertialSettings(); }

struct SledRun {
  RunResult r;
  double vx = 0, x = 0;  // mean x velocity and position of the three spheres at the end
  double work = 0;       // work of the body force from the start
};

SledRun runSled(double theta, double t_end) {
  Sled s = makeSled(theta);
  System sys(s.agg, s.cfg);
  std::vector<double> y0(sys.size());
  sys.initialState(y0.data());
  SledRun out;
  out.r = runSimulation(sys, {{"incline", 0.0, t_end, 0.0, 0.0}}, settings());
  const int D = sys.dofs();
  for (int p = 0; p < 3; ++p) {
    out.vx += out.r.final_state[p * D + 6] / 3;
    out.x += out.r.final_state[p * D] / 3;
    for (int k = 0; k < 3; ++k)
      out.work += s.cfg.external_force[p][k] * (out.r.final_state[p * D + k] - y0[p * D + k]);
  }
  return out;
}

/// Friction events per contact (target pin, particle id) in time order.
std::map<long, std::vector<std::string>> frictionEvents(const RunResult& r, double after = 0) {
  std::map<long, std::vector<std::string>> ev;
  for (const EventRecord& e : r.events)
    if ((e.kind == "stick" || e.kind == "slip") && e.target == "pin") {
      if (e.t >= after) ev[e.id_a].push_back(e.kind);
    }
  return ev;
}

TEST(Friction, SledSlidesAboveTheFrictionAngleWithTheCoulombAcceleration) {
  const double theta = std::atan(kMu) + 0.15;
  const double t1 = 20e-6, t2 = 40e-6;
  const SledRun a = runSled(theta, t1), b = runSled(theta, t2);
  const double acc = (b.vx - a.vx) / (t2 - t1), expect = kG * (std::sin(theta) - kMu * std::cos(theta));
  std::cout << "[ friction ] sliding sled: a = " << acc << " m/s^2, Coulomb " << expect << ", relative error "
            << acc / expect - 1 << "; v(t2) = " << b.vx << " m/s, steps " << b.r.stats.steps << "\n";
  EXPECT_NEAR(acc / expect, 1.0, 1e-2);

  const auto ev = frictionEvents(b.r);
  ASSERT_EQ(ev.size(), 3u) << "each sphere's pin contact reports its transitions";
  for (const auto& [id, kinds] : ev) {
    EXPECT_EQ(kinds, (std::vector<std::string>{"stick", "slip"})) << "sphere " << id << ": one stick, then one slip";
  }
  const Sample& e = b.r.samples.back();
  const double stored = e.m.bond_energy_J + e.m.contact_energy_J + e.m.kinetic_energy_J;
  const double diss = e.damping_loss + e.friction_loss;
  std::cout << "[ friction ] energy: body-force work " << b.work << " J, kinetic " << e.m.kinetic_energy_J
            << ", friction " << e.friction_loss << ", damping " << e.damping_loss << ", balance "
            << (b.work - stored - diss) / b.work << " of the work\n";
  EXPECT_GT(e.friction_loss, 0.1 * b.work) << "the slip work is the friction force times the distance";
  EXPECT_NEAR((b.work - stored - diss) / b.work, 0.0, 1e-3);
}

TEST(Friction, SledSticksBelowTheFrictionAngle) {
  const double theta = std::atan(kMu) - 0.05;
  const double t1 = 20e-6, t2 = 40e-6;
  const SledRun a = runSled(theta, t1), b = runSled(theta, t2);
  const double free_slide = 0.5 * kG * std::sin(theta) * (t2 * t2 - t1 * t1);
  std::cout << "[ friction ] sticking sled: moved " << b.x - a.x << " m between t1 and t2 (frictionless: "
            << free_slide << " m), x velocity " << b.vx << " m/s\n";
  EXPECT_LT(std::abs(b.x - a.x), 1e-6 * free_slide);
  // While the sled seats (normal and tangential ringing, damped within ~1 us), contacts may slip and re-stick
  // (the front sphere carries the tipping moment and ends on its cone: flagged "slip" with zero slip rate); after
  // that nothing switches any more.
  EXPECT_EQ(frictionEvents(b.r, 2e-6).size(), 0u) << "stick/slip events after the sled has seated";
  EXPECT_EQ(frictionEvents(b.r).size(), 3u) << "every sphere's pin contact reports its seating";
}

}  // namespace
}  // namespace ibond
