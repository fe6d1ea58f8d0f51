// Verification of the machine compliance (models/machine_compliance.hpp, the pin state z_r of system.hpp).
//
// A rig of compliance C_m in series with the specimen: the commanded crosshead (plate) displacement d is shared
// as d = s + C_m F, so the measured curve is F_rig(d) = F_free(d - C_m F) (the acceptance relation).
// 1. One sphere (elastic, no bonds) free between pin and plate, both touching at d = 0: two Hertz contacts in
//    series, s = 2 (F / k)^{2/3}, k = 4/3 E* sqrt(R) (Johnson eq. 4.22), so the rig run must satisfy
//    d = 2 (F / k)^{2/3} + C_m F (analytic, independent of the solver). With t_relax = 1e-10 s the drag lag of the
//    sphere, c v / F ~ k_ref t_relax v / F, is below 1e-8 of F for F >= 5 % of its maximum; the tolerance 1e-5
//    of F leaves the integrator (rtol 1e-9) and the root-free sampling 100x margin.
// 2. A bonded tetrahedron (4 spheres, elastic bonds, jittered, settled under a preload so the relaxation moves the
//    rig state too): every sample (d, F) of the rig run against a rig-free run of the same protocol at d - C_m F
//    (4000 samples, linearly interpolated). Elastic bonds and frictionless contacts: the quasi-static path is a
//    sequence of equilibria, so both must agree to the drag lag (~1e-8) and the integration; tolerance 1e-5 of
//    the peak force. (A reference by static relaxations of the rig-free system was tried first: relaxation.hpp
//    stalled at residual ~4 on this cluster, a pre-existing limit of that code, not used here.)
// Both runs also check rig_deflection = C_m F_pin (equilibrium of the rig spring), the stored spring energy
// C_m F^2 / 2 and the energy balance W_plate = E_stored + losses (the rig spring is stored, the rig drag is a loss).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "models/registry.hpp"
#include "solver/relaxation.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"
#include "tests/verification/sphere_between_walls.hpp"
#include "tests/verification/tight_run_settings.hpp"

namespace ibond {
namespace {

using namespace sphere_walls_test;

SystemConfig baseConfig(double compliance) {
  SystemConfig c = wallConfig();
  c.relaxation_time_s = 1e-10;
  c.bond = resolveModelParams(*findModel("bond", "elastic"), {{"youngs_modulus_Pa", 2e9}}, "test");
  c.rig_compliance_m_per_N = compliance;
  return c;
}

RunSettings tightSettings(int samples, double atol_position = 1e-18, double atol_angle = 1e-12) {
  RunSettings rs = tightRunSettings(samples);
  rs.solver.atol_position_m = atol_position;
  rs.solver.atol_angle_rad = atol_angle;
  rs.solver.max_step_s = 1e-4;
  return rs;
}

/// Rig bookkeeping of every sample: deflection = C F_pin and spring energy = C F_pin^2 / 2 to 1e-5 (the samples
/// are IDAS interpolations between steps, and z_r is out of the error test like the particle coordinates: measured
/// 1e-6 with max_step 1e-4 s, 6e-5 with 1e-2 s), and the energy balance of the last sample to 5e-3 of the plate
/// work: the plate work is a quadrature under rtol 1e-4 per step (integrator.hpp), and the balance error of the
/// rig-free runs is of the same size (printed; measured 0.6 % on the sphere with max_step 1e-2 s, with or without
/// the rig). The rig stores 1/4 to 1/3 of the work here, so a rig energy left out of the balance fails by 50x.
void checkRigSamples(const RunResult& r, double C, const char* what, const RunResult* free_run = nullptr) {
  double worst_defl = 0, worst_energy = 0, wmax = 0;
  for (const Sample& s : r.samples) wmax = std::max(wmax, std::abs(s.plate_work));
  double fmax = 0;
  for (const Sample& s : r.samples) fmax = std::max(fmax, s.m.pin_force_N);
  for (const Sample& s : r.samples) {
    const double F = s.m.pin_force_N;
    worst_defl = std::max(worst_defl, std::abs(s.m.rig_deflection_m - C * F) / (C * fmax));
    worst_energy = std::max(worst_energy, std::abs(s.m.rig_energy_J - 0.5 * C * F * F) / (0.5 * C * fmax * fmax));
  }
  const double balance = std::abs(energyBalance(r.samples.back()).error) / wmax;
  std::cout << "[ rig ] " << what << ": deflection - C F_pin " << worst_defl << " of C F_max, spring energy error "
            << worst_energy << ", energy balance error " << balance << " of the plate work (rig energy "
            << r.samples.back().m.rig_energy_J << " J of " << r.samples.back().plate_work << " J)";
  if (free_run)
    std::cout << "; the rig-free run: energy balance error "
              << std::abs(energyBalance(free_run->samples.back()).error) / free_run->samples.back().plate_work;
  std::cout << "\n";
  EXPECT_LT(worst_defl, 1e-5) << what;
  EXPECT_LT(worst_energy, 1e-5) << what;
  EXPECT_LT(balance, 5e-3) << what;
  EXPECT_GT(r.samples.back().m.rig_energy_J, 0.1 * r.samples.back().plate_work) << what << ": rig barely loaded";
}

TEST(MachineCompliance, SphereInSeriesWithRigMatchesShiftedHertz) {
  const double d_max = 0.01 * kR, v = 1e-7;
  const double k = 4.0 / 3.0 * estarWall() * std::sqrt(kR);
  const double F_free_max = k * std::pow(d_max / 2, 1.5);
  const double C = 0.3 * d_max / F_free_max;  // the rig takes ~1/4 of the crosshead displacement at the end
  Agglomerate a;
  a.particles = {{7, Vec3(0, 0, 0), kR}};
  SystemConfig c = baseConfig(C);
  c.pin.top_z_m = -kR;
  c.plate_z0_m = kR;
  System sys(a, c);
  ASSERT_GE(sys.rigOffset(), 0);
  EXPECT_EQ(sys.rigOffset(), sys.fastComponents() - 1);  // a fast component: out of the error test, relaxed
  const RunResult r = runSimulation(sys, {{"load", 0.0, d_max / v, 0.0, v}}, tightSettings(100));
  double fmax = 0;
  for (const Sample& s : r.samples) fmax = std::max(fmax, s.m.plate_force_N);
  double err = 0, imbalance = 0, share = 0;
  for (const Sample& s : r.samples) {
    const double F = s.m.plate_force_N;
    if (F < 0.05 * fmax) continue;
    // The analytic force at this crosshead displacement: solve d = 2 (F/k)^{2/3} + C F for F (Newton).
    double Fa = F;
    for (int it = 0; it < 50; ++it) {
      const double g = 2 * std::pow(Fa / k, 2.0 / 3.0) + C * Fa - s.displacement;
      const double dg = 4.0 / 3.0 * std::pow(Fa / k, -1.0 / 3.0) / k + C;
      Fa -= g / dg;
    }
    err = std::max(err, std::abs(F - Fa) / fmax);
    imbalance = std::max(imbalance, std::abs(s.m.pin_force_N - F) / fmax);
    share = s.m.rig_deflection_m / s.displacement;
  }
  std::cout << "[ rig ] sphere: max |F - F_analytic(d)| " << err << " of F_max, pin/plate imbalance " << imbalance
            << ", rig share of the crosshead displacement at the end " << share << " (rig-free F_max "
            << F_free_max << " N, with rig " << fmax << " N)\n";
  EXPECT_LT(err, 1e-5);
  EXPECT_LT(imbalance, 1e-5);
  EXPECT_GT(share, 0.2);
  EXPECT_LT(fmax, 0.9 * F_free_max);  // the compliance is visible
  checkRigSamples(r, C, "sphere");
}

/// Tetrahedron of 4 spheres (edge 2r, jitter 1-3 % r), base on the pin, apex under the plate, 6 elastic bonds.
Agglomerate tetrahedron() {
  Agglomerate a;
  const double e = 2 * kR, h = e * std::sqrt(2.0 / 3.0);
  const double rb = e / std::sqrt(3.0);
  // Jitter in x, y (the base stays level: all three base spheres touch the pin face at d = 0, so the cluster is
  // seated and not a mechanism on the frictionless walls) and of the apex in x, y, z.
  const Vec3 jitter[4] = {{0.01, -0.004, 0}, {-0.006, 0.008, 0}, {0.003, 0.005, 0}, {-0.02, -0.03, 0.004}};
  for (int q = 0; q < 3; ++q) {
    const double phi = 2 * std::numbers::pi * q / 3;
    a.particles.push_back({q + 1, Vec3(rb * std::cos(phi), rb * std::sin(phi), 0) + kR * jitter[q], kR});
  }
  a.particles.push_back({4, Vec3(0, 0, h) + kR * jitter[3], kR});
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) a.bonds.push_back({i, j, 0.4 * kR});
  return a;
}

/// Absolute tolerances of the cluster runs: 1e-15 m = 4e-10 r and 1e-10 rad (the settling and the reference
/// equilibria converge to ||h_ref f||_WRMS < 1e-3 with these weights; with 1e-18 m and 1e-12 rad they stalled at
/// the round-off of the bond torques).
constexpr double kAtolCluster = 1e-15, kAtolAngleCluster = 1e-10;

TEST(MachineCompliance, BondedClusterMatchesShiftedRigFreeRun) {
  const Agglomerate a = tetrahedron();
  double zmin = HUGE_VAL, zmax = -HUGE_VAL;
  for (const Particle& p : a.particles) zmin = std::min(zmin, p.x.z() - p.radius), zmax = std::max(zmax, p.x.z() + p.radius);
  const double d0 = 1e-3 * kR, d_max = 0.02 * kR, v = 1e-6;
  // Rig-free reference: the same protocol without the rig, sampled densely (linear interpolation in d: error
  // ~ (d_max / 4000)^2 F'' / 8 ~ 1e-8 F).
  SystemConfig cf = baseConfig(0.0);
  cf.pin.top_z_m = zmin;
  cf.plate_z0_m = zmax;
  System free_sys(a, cf);
  const RunSettings rs = tightSettings(40, kAtolCluster, kAtolAngleCluster);
  RunSettings rs_free = rs;
  rs_free.samples_per_segment = 4000;
  const RunResult rf = runSimulation(free_sys, {{"load", 0.0, (d_max - d0) / v, d0, v}}, rs_free);
  auto freeForce = [&](double d) {
    Measures m;
    const auto& S = rf.samples;
    auto it = std::lower_bound(S.begin(), S.end(), d, [](const Sample& s, double x) { return s.displacement < x; });
    EXPECT_TRUE(it != S.begin() && it != S.end()) << "d = " << d << " outside the reference curve";
    if (it == S.begin() || it == S.end()) return m;
    const Sample &b = *it, &a0 = *(it - 1);
    const double w = (d - a0.displacement) / (b.displacement - a0.displacement);
    m.plate_force_N = a0.m.plate_force_N + w * (b.m.plate_force_N - a0.m.plate_force_N);
    m.pin_force_N = a0.m.pin_force_N + w * (b.m.pin_force_N - a0.m.pin_force_N);
    return m;
  };
  const double F_free_max = rf.samples.back().m.plate_force_N;
  const double C = 0.5 * d_max / F_free_max;

  SystemConfig c = cf;
  c.rig_compliance_m_per_N = C;
  System sys(a, c);
  const RunResult r = runSimulation(sys, {{"load", 0.0, (d_max - d0) / v, d0, v}}, rs);
  double fmax = 0;
  for (const Sample& s : r.samples) fmax = std::max(fmax, s.m.plate_force_N);
  double err = 0, share = 0;
  for (const Sample& s : r.samples) {
    if (s.displacement - C * s.m.pin_force_N < rf.samples.front().displacement) continue;  // before the reference
    const Measures ref = freeForce(s.displacement - C * s.m.pin_force_N);
    err = std::max({err, std::abs(s.m.plate_force_N - ref.plate_force_N) / fmax,
                    std::abs(s.m.pin_force_N - ref.pin_force_N) / fmax});
    share = s.m.rig_deflection_m / s.displacement;
  }
  std::cout << "[ rig ] tetrahedron: max |F_rig(d) - F_free(d - C F)| " << err << " of F_max (" << r.samples.size()
            << " samples; F_max " << fmax << " N with the rig, " << F_free_max
            << " N without), rig share of the displacement at the end " << share << "\n";
  EXPECT_LT(err, 1e-5);
  EXPECT_GT(share, 0.2);
  EXPECT_EQ(r.samples.back().m.intact_bonds, 6);
  checkRigSamples(r, C, "tetrahedron", &rf);
}

TEST(MachineCompliance, RejectedWhereNotModelled) {
  Agglomerate a;
  a.particles = {{1, Vec3(0, 0, 0), kR}};
  SystemConfig c = baseConfig(1e-3);
  c.pin.top_z_m = -kR;
  c.plate_z0_m = kR;
  c.mode = SolverMode::Inertial;
  c.contact = resolveModelParams(*findModel("contact", "hertz"), {}, "test");
  EXPECT_THROW(System(a, c), std::invalid_argument);
  c.mode = SolverMode::QuasiStatic;
  c.contact = resolveModelParams(*findModel("contact", "hertz_mindlin"), {}, "test");
  EXPECT_THROW(System(a, c), std::invalid_argument);
  c.contact = resolveModelParams(*findModel("contact", "hertz"), {}, "test");
  EXPECT_NO_THROW(System(a, c));
}

}  // namespace
}  // namespace ibond
