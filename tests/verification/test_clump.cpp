// Multi-sphere clumps in the System (src/solver/system_clump.cpp) and the run loop.
// 1. A clump of one sphere (mass properties from the union quadrature) between pin and plate reproduces the plain
//    sphere of tests/verification/test_hertz.cpp (FreeSphereBetweenPinAndPlateInSeries): the same plate-force curve to
//    solver tolerance (1e-6 of F, the quadrature changes the mass by < 1e-4 and hence only the drag), and the analytic
//    series-Hertz curve F = (d / (2 k^(-2/3)))^(3/2) within 1e-3.
// 2. A two-sphere clump bouncing between a wide pin (floor) and the fixed plate (ceiling), inertial mode, elastic
//    Hertz, no damping: the total energy (kinetic, with the full inertia tensor, + contact) is conserved within 1e-4
//    relative over many bounces (a conservation law: there is no dissipation); flat (axis horizontal, both spheres hit
//    at once) it does not spin, tilted it does (|omega| at the end > 1 % of v0 / r).
// 3. The same two-sphere clump in hertz, thornton_ning, jkr, dmt (quasi-static, pressed by the plate): a run
//    completes and carries a positive plate force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "core/clump.hpp"
#include "models/registry.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

constexpr double kR = 2.5e-6;
constexpr double kEp = 2e9, kNup = 0.25, kRho = 3000;
constexpr double kEw = 200e9, kNuw = 0.3;

SystemConfig config(SolverMode mode, const std::string& contact = "hertz") {
  SystemConfig c;
  c.mode = mode;
  c.material = {kRho, kEp, kNup};
  c.bond = resolveModelParams(*findModel("bond", "elastic"), {}, "test");
  std::map<std::string, double> v;
  if (contact == "hertz") v["damping_ratio"] = 0.0;
  if (contact == "linear_spring_dashpot") v["normal_stiffness_N_per_m"] = 1e4;
  if (contact == "thornton_ning") v["yield_pressure_Pa"] = 1e8;
  c.contact = resolveModelParams(*findModel("contact", contact), v, "test");
  c.pin = {40e-6, 0, 0, {}, kEw, kNuw};
  c.plate.youngs_modulus_Pa = kEw;
  c.plate.poisson_ratio = kNuw;
  return c;
}

RunSettings tight(double rtol) {
  RunSettings rs;
  rs.solver.rtol = rtol;
  rs.solver.atol_position_m = 1e-18;
  rs.solver.atol_angle_rad = 1e-12;
  rs.solver.atol_velocity_m_per_s = 1e-14;
  rs.solver.atol_angular_velocity_rad_per_s = 1e-8;
  rs.samples_per_segment = 100;
  return rs;
}

TEST(Clump, OneSphereClumpReproducesTheSphereHertzCurve) {
  SystemConfig c = config(SolverMode::QuasiStatic);
  c.pin.top_z_m = -kR;
  c.plate_z0_m = kR;
  Agglomerate sphere;
  sphere.particles = {{7, Vec3(0, 0, 0), kR}};
  const Agglomerate clump = clumpAgglomerate(unionMassProperties({Vec3(0, 0, 0)}, {kR}));
  const double d_max = 0.01 * kR, v = 1e-7;
  const std::vector<Segment> seg = {{"load", 0.0, d_max / v, 0.0, v}};
  System s1(sphere, c), s2(clump, c);
  EXPECT_TRUE(s2.hasClumps());
  EXPECT_NEAR(s2.mass(0) / s1.mass(0), 1.0, 1e-4);
  RunSettings rs = tight(1e-9);
  const RunResult a = runSimulation(s1, seg, rs), b = runSimulation(s2, seg, rs);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  const double k = 4.0 / 3.0 * (1.0 / ((1 - kNup * kNup) / kEp + (1 - kNuw * kNuw) / kEw)) * std::sqrt(kR);
  double diff = 0, err = 0;
  for (std::size_t q = 0; q < a.samples.size(); ++q) {
    const double d = a.samples[q].displacement;
    if (d < 0.05 * d_max) continue;
    const double F = std::pow(d / (2 * std::pow(k, -2.0 / 3.0)), 1.5);
    diff = std::max(diff, std::abs(b.samples[q].m.plate_force_N - a.samples[q].m.plate_force_N) / F);
    err = std::max(err, std::abs(b.samples[q].m.plate_force_N - F) / F);
  }
  std::cout << "[clump one sphere] max difference from the sphere path " << diff << " of F, from the analytic curve "
            << err << "\n";
  EXPECT_LT(diff, 1e-6);
  EXPECT_LT(err, 1e-3);
}

struct Bounce {
  double energy_error = 0, omega_end = 0, v0 = 0;
  int impacts = 0;
};

/// Two spheres (radius r, centres 1.2 r apart along the axis tilted by `tilt` from the horizontal) between a wide
/// pin face (z = -gap) and the fixed plate (z = 2 r + gap above the lowest point), moving up at v0. With `run`, the
/// run with `snapshots` snapshots is returned there.
Bounce bounce(double tilt, RunResult* run = nullptr, int snapshots = 0) {
  const double r = kR, d = 1.2 * r, v0 = 0.05;
  const Vec3 axis(std::cos(tilt), 0, std::sin(tilt));
  const Clump k = unionMassProperties({-0.5 * d * axis, 0.5 * d * axis}, {r, r});
  const Agglomerate a = clumpAgglomerate(k);
  const double zlo = -0.5 * d * std::sin(tilt) - r, zhi = 0.5 * d * std::sin(tilt) + r, gap = 0.2 * r;
  SystemConfig c = config(SolverMode::Inertial);
  c.pin.radius_m = 1e-3;  // a wide pin: the floor
  c.pin.top_z_m = zlo - gap;
  c.plate_z0_m = zhi + gap;
  System sys(a, c);
  std::vector<double> y(sys.size());
  sys.initialState(y.data());
  y[8] = v0;  // upwards, towards the plate
  RunSettings rs = tight(1e-10);
  rs.start_state = y;
  rs.samples_per_segment = 2000;
  rs.snapshots_per_segment = snapshots;
  const double T = 24 * (2 * gap) / v0;  // about two dozen flights
  RunResult res = runSimulation(sys, {{"hold", 0.0, T, 0.0, 0.0}}, rs);
  Bounce b;
  b.v0 = v0;
  const Measures m0 = sys.measure(0.0, y.data());
  const double E0 = m0.kinetic_energy_J + m0.contact_energy_J;
  for (const Sample& s : res.samples)
    b.energy_error = std::max(b.energy_error, std::abs(s.m.kinetic_energy_J + s.m.contact_energy_J - E0) / E0);
  for (const EventRecord& e : res.events) b.impacts += e.kind == "contact_on";
  // |omega| at the end (after a dozen impacts)
  b.omega_end = Eigen::Map<const Vec3>(res.final_state.data() + 9).norm();
  if (run) *run = std::move(res);
  return b;
}

TEST(Clump, TwoSphereClumpBouncingConservesEnergyAndSpinsWhenTilted) {
  const Bounce flat = bounce(0.0), tilted = bounce(0.4);
  std::cout << "[clump bounce] flat: " << flat.impacts << " impacts, energy error " << flat.energy_error
            << ", |omega| " << flat.omega_end << " rad/s; tilted: " << tilted.impacts << " impacts, energy error "
            << tilted.energy_error << ", |omega| " << tilted.omega_end << " rad/s (v0 / r = "
            << tilted.v0 / kR << " rad/s)\n";
  EXPECT_GE(flat.impacts, 10);
  EXPECT_GE(tilted.impacts, 10);
  EXPECT_LT(flat.energy_error, 1e-4);
  EXPECT_LT(tilted.energy_error, 1e-4);
  EXPECT_LT(flat.omega_end, 1e-6 * flat.v0 / kR);
  EXPECT_GT(tilted.omega_end, 1e-2 * tilted.v0 / kR);
}

TEST(Clump, SnapshotsHoldTheMemberSpheresWhereTheBodyHasMovedThem) {
  // The tilted clump of the bounce, with 12 snapshots (System::spheres, io/snapshots.hpp): every snapshot holds the
  // two members (one body, radius r), 1.2 r apart (a rigid body); the first along the input axis about the body's
  // start position, the last about the body's final position, and turned from the input axis (the clump spins).
  RunResult r;
  bounce(0.4, &r, 12);
  ASSERT_EQ(r.snapshots.size(), 13u);
  const Vec3 axis0(std::cos(0.4), 0, std::sin(0.4));
  auto member = [](const Snapshot& s, int k) { return Vec3(s.positions[3 * k], s.positions[3 * k + 1], s.positions[3 * k + 2]); };
  for (const Snapshot& s : r.snapshots) {
    ASSERT_EQ(s.particles, (std::vector<int>{0, 0}));
    EXPECT_EQ(s.radii, (std::vector<double>{kR, kR}));
    EXPECT_NEAR((member(s, 1) - member(s, 0)).norm(), 1.2 * kR, 1e-9 * kR) << "t = " << s.t;
  }
  const Snapshot &first = r.snapshots.front(), &last = r.snapshots.back();
  const Vec3 x0 = Eigen::Map<const Vec3>(r.start_state.data()), x1 = Eigen::Map<const Vec3>(r.final_state.data());
  EXPECT_LT((0.5 * (member(first, 0) + member(first, 1)) - x0).norm(), 1e-9 * kR);
  EXPECT_LT((0.5 * (member(last, 0) + member(last, 1)) - x1).norm(), 1e-9 * kR);
  EXPECT_LT(((member(first, 1) - member(first, 0)).normalized() - axis0).norm(), 1e-12);
  const double turned = std::acos(std::clamp((member(last, 1) - member(last, 0)).normalized().dot(axis0), -1.0, 1.0));
  std::cout << "[clump snapshots] the member axis turned by " << turned << " rad\n";
  EXPECT_GT(turned, 1e-3);
}

TEST(Clump, EveryNormalLawOfTheRegistryPressesTheClump) {
  const double r = kR;
  const Clump k = unionMassProperties({Vec3(-0.6 * r, 0, 0), Vec3(0.6 * r, 0, 0.3 * r)}, {r, 0.8 * r});
  const Agglomerate a = clumpAgglomerate(k);
  // linear_spring_dashpot: README, known limitation
  for (const std::string law : {"hertz", "thornton_ning", "jkr", "dmt"}) {
    SystemConfig c = config(SolverMode::QuasiStatic, law);
    c.pin.top_z_m = -r;
    c.plate_z0_m = 0.3 * r + 0.8 * r;
    System sys(a, c);
    const double d = 0.02 * r, v = 1e-5;
    const RunResult res = runSimulation(sys, {{"load", 0.0, d / v, 0.0, v}, {"unload", d / v, 1.5 * d / v, d, -v}},
                                        tight(1e-7));
    double peak = 0;
    for (const Sample& s : res.samples) peak = std::max(peak, s.m.plate_force_N);
    std::cout << "[clump laws] " << law << ": peak plate force " << peak << " N\n";
    EXPECT_GT(peak, 0) << law;
  }
}

}  // namespace
}  // namespace ibond
