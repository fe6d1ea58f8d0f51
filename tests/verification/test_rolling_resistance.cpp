// Verification of the rolling resistance of the Hertz–Mindlin contact (models/rolling_resistance.hpp: Ai et al. 2011
// type C, k_r = k_t R*^2, |M_r| <= mu_r R* F_n) in the full system, inertial mode.
//
// One sphere (r = 10 um, 3000 kg/m^3, 5 GPa) on the pin's flat end face (radius 1 mm, steel; R* = r) under a
// constant normal load F_n = m g (body force, g = 1e6 m/s^2, a test value) and an applied torque T about +y;
// mu = 0.3 (the tangential spring sticks: rolling without slip needs |f_t| = (T - M_r) / (1.4 r) < 0.3 F_n),
// mu_r = 0.1, damping ratio 0.5, slip time 1e-13 s (the plastic flow's overstress k_t tau_s v is < 1e-3 of the
// limit at the speeds reached). With rolling resistance the rebase angle is 2 degrees (system_friction.cpp).
// Closed forms (I = 2/5 m r^2):
//  1. T = 0.5 mu_r r F_n, started seated at rest: the sphere holds; its rolling angle is T / k_r (within 1e-3),
//     k_r = k_t(delta) r^2, delta the Hertz overlap of F_el = F_n - 1/2 k_t' |e_r|^2 (the rolling spring's normal
//     push, ~1e-4 of F_n; solved for); rotation between 20 and 40 us < 1e-4 of that angle; no hold/roll event.
//  2. T = 2 mu_r r F_n: it rolls with the moment at the limit: (I + m r^2) domega/dt = T - mu_r r F_n, within 1 %;
//     the plastic rolling dissipates mu_r F_n per metre rolled (friction_loss = mu_r F_n dx within 1 %), and the
//     energy balance (work of torque and load = kinetic + stored + friction + dashpot losses) closes within 1e-3;
//     the tangential spring reports no slip after seating.
//  3. T = 0, started rolling (v = 2 m/s, omega = v / r) at the seated overlap: it decelerates at
//     dv/dt = -mu_r r^2 F_n / (I + m r^2) = -5/7 mu_r g, within 1 %.
//  4. mu_r = 0 (the default): no rolling states and no rolling roots (the layout of the model without the option).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "models/registry.hpp"
#include "models/rolling_resistance.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"
#include "tests/verification/inertial_friction_settings.hpp"

namespace ibond {
namespace {

constexpr double kR = 10e-6, kRho = 3000, kG = 1e6, kMu = 0.3, kMuR = 0.1;
const double kMass = kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
const double kFn = kMass * kG;
const double kLimit = kMuR * kR * kFn;           // mu_r R* F_n [N m]
const double kIc = 1.4 * kMass * kR * kR;         // I + m r^2 [kg m^2]

SystemConfig config(double mu_r, double torque) {
  SystemConfig c;
  c.mode = SolverMode::Inertial;
  c.material.density_kg_m3 = kRho;
  c.material.youngs_modulus_Pa = 5e9;
  c.material.poisson_ratio = 0.25;
  c.bond = resolveModelParams(*findModel("bond", "elastic"), {{"youngs_modulus_Pa", 5e9}}, "test_rolling");
  std::map<std::string, double> p{{"damping_ratio", 0.5}, {"friction_coefficient", kMu}, {"slip_time_s", 1e-13}};
  if (mu_r >= 0) p["rolling_friction_coefficient"] = mu_r;  // < 0: not given (the default)
  c.contact = resolveModelParams(*findModel("contact", "hertz_mindlin"), p, "test_rolling");
  c.pin.radius_m = 1e-3;
  c.pin.top_z_m = 0.0;
  c.plate_z0_m = 1.0;  // far above: never touched
  c.walls = true;
  c.external_force.assign(1, Vec3(0, 0, -kFn));
  c.external_torque.assign(1, Vec3(0, torque, 0));
  return c;
}

Agglomerate sphere() {
  Agglomerate a;
  a.particles.push_back({1, Vec3(0, 0, kR), kR});
  return a;
}

RunSettings settings() { return friction_test::inertialSettings(); }

/// The sphere–pin-face laws of the system (E*, G* from the material and the pin's defaults).
MindlinLaw faceLaw(const SystemConfig& c) {
  const double Es = effectiveModulus(c.material.youngs_modulus_Pa, c.material.poisson_ratio,
                                     c.pin.youngs_modulus_Pa, c.pin.poisson_ratio);
  const double Gs = effectiveShearModulus(c.material.youngs_modulus_Pa, c.material.poisson_ratio,
                                          c.pin.youngs_modulus_Pa, c.pin.poisson_ratio);
  return {Gs, kMu, 1e13, Es, kR, kMass, 0.5};
}

/// Overlap delta with F_el(delta) + 1/2 k_t'(delta) |e_r|^2 = F_n for the elastic rolling displacement of moment M.
double seatedOverlap(const MindlinLaw& law, double M) {
  double delta = std::pow(kFn / (4.0 / 3.0 * law.Estar * std::sqrt(kR)), 2.0 / 3.0);
  for (int it = 0; it < 50; ++it) {
    const double er = M / (kR * mindlinStiffness(law, delta));
    const double Fel = kFn - 0.5 * mindlinStiffnessSlope(law, delta) * er * er;
    delta = std::pow(Fel / (4.0 / 3.0 * law.Estar * std::sqrt(kR)), 2.0 / 3.0);
  }
  return delta;
}

struct RollRun {
  RunResult r;
  std::vector<double> y0;
  double work = 0;  // of the load and the torque (torque: T dx / r, rolling without slip)
};

RollRun run(double mu_r, double torque, double t_end, const std::vector<double>& start = {}) {
  const Agglomerate a = sphere();
  const SystemConfig c = config(mu_r, torque);
  System sys(a, c);
  RollRun out;
  out.y0.resize(sys.size());
  sys.initialState(out.y0.data());
  RunSettings rs = settings();
  if (!start.empty()) out.y0 = rs.start_state = start;
  out.r = runSimulation(sys, {{"roll", 0.0, t_end, 0.0, 0.0}}, rs);
  const std::vector<double>& y = out.r.final_state;
  out.work = -kFn * (y[2] - out.y0[2]) + torque * (y[0] - out.y0[0]) / kR;
  return out;
}

double rollingAngleY(const std::vector<double>& y) { return 2 * std::atan(y[4]); }  // g = tan(theta/2) e_y

int rollingEventsAfter(const RunResult& r, double t, const char* a, const char* b) {
  int n = 0;
  for (const EventRecord& e : r.events) n += e.t > t && (e.kind == a || e.kind == b);
  return n;
}

/// Start state at rest, seated at the overlap of F_n with the rolling spring carrying M (pin face at z = 0).
std::vector<double> seatedStart(double M) {
  System sys(sphere(), config(kMuR, 0));
  std::vector<double> y(sys.size());
  sys.initialState(y.data());
  y[2] = kR - seatedOverlap(faceLaw(config(kMuR, 0)), M);
  return y;
}

TEST(RollingResistance, SphereHoldsBelowTheLimitAtTheElasticRollingAngle) {
  // Started seated (F_n carried from t = 0; from a touching start the cone mu_r R* F_n is ~0 while the sphere
  // seats, and the torque rolls it plastically first): under the step torque the rolling spring rings (damped,
  // overshoot < 2 T < mu_r R* F_n) and holds.
  const double T = 0.5 * kLimit;
  const std::vector<double> y0 = seatedStart(T);
  const RollRun a = run(kMuR, T, 20e-6, y0), b = run(kMuR, T, 40e-6, y0);
  const MindlinLaw law = faceLaw(config(kMuR, T));
  const double delta = seatedOverlap(law, T), kr = mindlinStiffness(law, delta) * kR * kR;
  const double expect = T / kr, got = rollingAngleY(b.r.final_state);
  std::cout << "[ rolling ] held: angle " << got << " rad, T / k_r = " << expect << " (relative "
            << got / expect - 1 << "); moved " << rollingAngleY(b.r.final_state) - rollingAngleY(a.r.final_state)
            << " rad between 20 and 40 us; x = " << b.r.final_state[0] << " m\n";
  EXPECT_NEAR(got / expect, 1.0, 1e-3);
  // held: the angle changes by less than 1e-4 of itself (the solver's atol_angle 1e-10 rad is 4e-6 of it) where
  // rolling at the limit would turn it by 1.4 rad in these 20 us
  EXPECT_LT(std::abs(rollingAngleY(b.r.final_state) - rollingAngleY(a.r.final_state)), 1e-4 * expect);
  EXPECT_EQ(rollingEventsAfter(b.r, 0.0, "hold", "roll"), 0) << "the rolling spring never reaches its limit";
}

TEST(RollingResistance, SphereRollsAboveTheLimitWithTheMomentAtTheLimit) {
  const double T = 2 * kLimit, t1 = 20e-6, t2 = 40e-6;
  const RollRun a = run(kMuR, T, t1), b = run(kMuR, T, t2);
  const double alpha = (b.r.final_state[10] - a.r.final_state[10]) / (t2 - t1), expect = (T - kLimit) / kIc;
  std::cout << "[ rolling ] rolling: domega/dt = " << alpha << " rad/s^2, type C " << expect << " (relative "
            << alpha / expect - 1 << "); omega(t2) = " << b.r.final_state[10] << " rad/s, v = " << b.r.final_state[6]
            << " m/s (r omega = " << kR * b.r.final_state[10] << ")\n";
  EXPECT_NEAR(alpha / expect, 1.0, 1e-2);
  EXPECT_NEAR(b.r.final_state[6] / (kR * b.r.final_state[10]), 1.0, 1e-3) << "rolling without slip";
  EXPECT_EQ(rollingEventsAfter(b.r, 2e-6, "stick", "slip"), 0) << "the tangential spring sticks";
  const Sample& e = b.r.samples.back();
  const double dx = b.r.final_state[0] - b.y0[0];
  const double stored = e.m.bond_energy_J + e.m.contact_energy_J + e.m.kinetic_energy_J;
  const double diss = e.damping_loss + e.friction_loss;
  std::cout << "[ rolling ] energy: work " << b.work << " J, kinetic " << e.m.kinetic_energy_J << ", friction "
            << e.friction_loss << " (mu_r F_n dx = " << kMuR * kFn * dx << "), damping " << e.damping_loss
            << ", balance " << (b.work - stored - diss) / b.work << " of the work\n";
  EXPECT_NEAR(e.friction_loss / (kMuR * kFn * dx), 1.0, 1e-2) << "plastic rolling work = M_r x angle";
  EXPECT_NEAR((b.work - stored - diss) / b.work, 0.0, 1e-3);
}

TEST(RollingResistance, RollingSphereDeceleratesAtTheTypeCRate) {
  const double v0 = 2.0, t1 = 5e-6, t2 = 15e-6;
  const MindlinLaw law = faceLaw(config(kMuR, 0));
  std::vector<double> y0;
  {
    System sys(sphere(), config(kMuR, 0));
    y0.resize(sys.size());
    sys.initialState(y0.data());
  }
  y0[2] = kR - seatedOverlap(law, kLimit);  // seated (pin face at z = 0)
  y0[6] = v0, y0[10] = v0 / kR;             // rolling in +x without slip
  const RollRun a = run(kMuR, 0, t1, y0), b = run(kMuR, 0, t2, y0);
  const double acc = (b.r.final_state[6] - a.r.final_state[6]) / (t2 - t1);
  const double expect = -kMuR * kR * kR * kFn / kIc;
  std::cout << "[ rolling ] decelerating: dv/dt = " << acc << " m/s^2, type C -5/7 mu_r g = " << expect
            << " (relative " << acc / expect - 1 << "); v(t2) = " << b.r.final_state[6] << " m/s\n";
  EXPECT_NEAR(acc / expect, 1.0, 1e-2);
  EXPECT_NEAR(expect, -5.0 / 7.0 * kMuR * kG, 1e-9 * kG);
}

TEST(RollingResistance, OffByDefaultWithTheLayoutOfTheModelWithoutIt) {
  const Agglomerate a = sphere();
  System off(a, config(-1, 0)), zero(a, config(0, 0)), on(a, config(kMuR, 0));
  EXPECT_FALSE(off.rolling());
  EXPECT_FALSE(zero.rolling());
  EXPECT_TRUE(on.rolling());
  EXPECT_EQ(off.size(), 12 + 4) << "one sphere: 12 coordinates, 2 slip states each for pin and plate";
  EXPECT_EQ(zero.size(), off.size());
  EXPECT_EQ(zero.numRoots(), off.numRoots());
  EXPECT_EQ(on.size(), 12 + 8) << "with rolling: 4 states per contact";
  EXPECT_EQ(on.numRoots(), off.numRoots() + 2) << "a hold/roll root for pin and plate";
}

}  // namespace
}  // namespace ibond
