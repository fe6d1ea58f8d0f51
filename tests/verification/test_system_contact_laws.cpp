// The normal laws of normal_contact.hpp run by the System (quasi-static run loop, IDAS): a sphere held at rest
// (prescribed) under the plate, which approaches and retracts, so that delta = d(t) (plate displacement, the sphere
// touching the plate at d = 0) and the sampled plate force is the law's force along a known path. What is checked
// is the System's wiring: geometry and sign, reach beyond delta = 0, the contact-state roots and their events.
// References (independent of the code under test where stated):
//   jkr    the minimum of the force along the retraction is the JKR pull-off force -3/2 pi W R* (Johnson et al. 1971;
//          analytic, tolerance 1 %); attach at d = 0 on approach, detach at d = delta_c = -(3/4)(pi^2 W^2 R*/E*^2)^(1/3)
//          (analytic; 1e-6 relative), zero force after.
//   dmt    in contact F = 4/3 E* sqrt(R*) d^1.5 - 2 pi W R*, on the tail -2 pi W R* (D0 / D)^2 (analytic, 1e-9), the
//          tail cut at D = D_max (event tail_off at d = -D_max, 1e-6) and zero beyond.
//   bridge sphere of R* = 0.5 mm, V = 1e-11 m^3, theta = 0.3: at S = 2e-5 m the force equals the independent Python
//          evaluation of Willett et al. 2000 stored in test_liquid_bridge.cpp (-3.063257025836365e-4 N, 1e-9), and
//          the bridge (present from the start in contact) ruptures at S_c = (1 + theta/2) V^(1/3) (Lian et al. 1993; 1e-6).
//   thornton_ning  loading to delta_max > delta_y, unloading, reloading: the force is zero exactly below the
//          residual overlap delta_p = delta_max - R* delta_max / R_p, R_p = 4 E* (R* delta_max)^1.5 / (3 F_max),
//          F_max = F_y + pi p_y R* (delta_max - delta_y) (computed here from Thornton & Ning's formulas), positive
//          above; one unload (at the reversal, a segment boundary) and one reload event at d = delta_max.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <string>

#include "models/registry.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

const double kPi = std::numbers::pi;
constexpr double kEw = 200e9, kNuw = 0.3, kNup = 0.25;

struct Rig {
  double r, Ep;
  std::string model;
  std::map<std::string, double> params;
};

double estar(const Rig& g) { return 1.0 / ((1 - kNup * kNup) / g.Ep + (1 - kNuw * kNuw) / kEw); }

/// Prescribed sphere at the origin, plate face touching it at t = 0, pin far below; the plate follows the
/// displacements `path` (d > 0 compresses) at speed v, `samples` samples per segment.
/// delta0: initial overlap (plate face at r - delta0; delta = d + delta0).
RunResult run(const Rig& g, const std::vector<double>& path, double v, int samples, double delta0 = 0) {
  SystemConfig c;
  c.mode = SolverMode::QuasiStatic;
  c.material.density_kg_m3 = 3000;
  c.material.youngs_modulus_Pa = g.Ep;
  c.material.poisson_ratio = kNup;
  c.bond = resolveModelParams(*findModel("bond", "elastic"), {}, "test");
  c.contact = resolveModelParams(*findModel("contact", g.model), g.params, "test");
  c.pin.radius_m = 10 * g.r;
  c.pin.youngs_modulus_Pa = c.plate.youngs_modulus_Pa = kEw;
  c.pin.poisson_ratio = c.plate.poisson_ratio = kNuw;
  c.pin.top_z_m = -100 * g.r;
  c.plate_z0_m = g.r - delta0;
  c.prescribed = {1};
  Agglomerate a;
  a.particles = {{1, Vec3(0, 0, 0), g.r}};
  System sys(a, c);
  std::vector<Segment> segs;
  double t = 0, d = 0;
  for (double target : path) {
    const double dt = std::abs(target - d) / v;
    segs.push_back({"seg", t, t + dt, d, target > d ? v : -v});
    t += dt, d = target;
  }
  RunSettings rs;
  rs.solver.rtol = 1e-9;
  rs.solver.atol_position_m = 1e-6 * g.r;
  rs.solver.max_step_s = (t / path.size()) / 50;
  rs.samples_per_segment = samples;
  return runSimulation(sys, segs, rs);
}

int count(const RunResult& r, const std::string& kind) {
  int n = 0;
  for (const EventRecord& e : r.events) n += e.kind == kind;
  return n;
}
const EventRecord* first(const RunResult& r, const std::string& kind) {
  for (const EventRecord& e : r.events)
    if (e.kind == kind) return &e;
  return nullptr;
}

TEST(SystemContactLaws, JkrPullOffForceAndDetachment) {
  const Rig g{2.5e-6, 5e7, "jkr", {{"work_of_adhesion_J_per_m2", 0.5}}};
  const double Es = estar(g), W = 0.5, R = g.r;
  const double delta_c = -0.75 * std::cbrt(kPi * kPi * W * W * R / (Es * Es)), pull_off = 1.5 * kPi * W * R;
  const RunResult r = run(g, {-0.5 * delta_c, 0.0 + 2 * delta_c}, 1e-6, 4000);
  double fmin = 0;
  for (const Sample& s : r.samples) {
    fmin = std::min(fmin, s.m.plate_force_N);
    if (s.displacement < delta_c * (1 + 1e-4)) {
      EXPECT_EQ(s.m.plate_force_N, 0.0) << "d = " << s.displacement;
    }
  }
  std::cout << "[jkr system] min plate force " << fmin << " N, -3/2 pi W R* = " << -pull_off << " N (rel. error "
            << std::abs(-fmin - pull_off) / pull_off << ")\n";
  EXPECT_NEAR(-fmin, pull_off, 0.01 * pull_off);
  ASSERT_EQ(count(r, "attach"), 1);
  ASSERT_EQ(count(r, "detach"), 1);
  EXPECT_NEAR(first(r, "attach")->displacement, 0.0, 1e-6 * std::abs(delta_c));
  EXPECT_NEAR(first(r, "detach")->displacement, delta_c, 1e-6 * std::abs(delta_c));
  std::cout << "[jkr system] detach at d = " << first(r, "detach")->displacement << " m, delta_c = " << delta_c << "\n";
}

TEST(SystemContactLaws, DmtContactTailAndCut) {
  const double W = 0.5, D0 = 1e-9, Dmax = 2e-8;
  const Rig g{2.5e-6, 5e9, "dmt", {{"work_of_adhesion_J_per_m2", W}, {"vdw_cutoff_distance_m", D0}, {"vdw_range_m", Dmax}}};
  const double Es = estar(g), R = g.r, P = 2 * kPi * W * R;
  const RunResult r = run(g, {2e-8, -3e-8}, 1e-6, 500);
  int in = 0, tail = 0, beyond = 0;
  for (const Sample& s : r.samples) {
    const double d = s.displacement, F = s.m.plate_force_N;
    if (d > 0) {
      EXPECT_NEAR(F, 4.0 / 3.0 * Es * std::sqrt(R) * std::pow(d, 1.5) - P, 1e-9 * P) << d;
      ++in;
    } else if (-d < Dmax * (1 - 1e-6)) {
      const double D = std::max(-d, D0);
      EXPECT_NEAR(F, -P * (D0 / D) * (D0 / D), 1e-9 * P) << d;
      ++tail;
    } else if (-d > Dmax * (1 + 1e-6)) {
      EXPECT_EQ(F, 0.0) << d;
      ++beyond;
    }
  }
  EXPECT_GT(in, 10);
  EXPECT_GT(tail, 10);
  EXPECT_GT(beyond, 10);
  ASSERT_EQ(count(r, "tail_off"), 1);
  EXPECT_NEAR(first(r, "tail_off")->displacement, -Dmax, 1e-6 * Dmax);
}

TEST(SystemContactLaws, LiquidBridgeForceAndRupture) {
  const double theta = 0.3, V = 1e-11;
  const Rig g{0.5e-3, 5e9, "hertz", {{"liquid_bridge_volume_m3", V}, {"liquid_contact_angle_rad", theta}}};
  const double Sc = (1 + theta / 2) * std::cbrt(V);
  // Starts in contact (delta0 = 1e-6 m: the bridge exists from t = 0; forming it at a contact root inside a run is
  // a force jump that the error-controlled energy quadratures resolve badly, see README) and retracts to
  // delta = -3e-4 in 301 samples: one sample every 1e-6 m, delta = -2e-5 is sample 21.
  const double delta0 = 1e-6;
  const RunResult r = run(g, {-3.01e-4}, 1e-3, 301, delta0);
  bool seen = false;
  const LiquidBridgeLaw law{g.r, 0.072, theta, V};
  int bridged = 0, after = 0;
  for (const Sample& s : r.samples) {
    const double delta = s.displacement + delta0;
    if (std::abs(delta + 2e-5) < 1e-12) {
      EXPECT_NEAR(s.m.plate_force_N, -3.063257025836365e-4, 1e-9 * 3.06e-4);
      seen = true;
    }
    if (delta < 0 && -delta < Sc * (1 - 1e-6)) {
      EXPECT_NEAR(s.m.plate_force_N, liquidBridgeForce(law, delta), 1e-12 * 3e-4);
      ++bridged;
    }
    if (-delta > Sc * (1 + 1e-6)) {
      EXPECT_EQ(s.m.plate_force_N, 0.0);
      ++after;
    }
  }
  EXPECT_TRUE(seen);
  EXPECT_GT(bridged, 100);
  EXPECT_GT(after, 10);
  ASSERT_EQ(count(r, "bridge_off"), 1);
  const double S_rupture = -(first(r, "bridge_off")->displacement + delta0);
  EXPECT_NEAR(S_rupture, Sc, 1e-6 * Sc);
  std::cout << "[bridge system] rupture at S = " << S_rupture << " m, S_c = " << Sc << "\n";
}

TEST(SystemContactLaws, ThorntonNingResidualOverlapAndReload) {
  const double py = 5e8;
  const Rig g{2.5e-6, 5e9, "thornton_ning", {{"yield_pressure_Pa", py}}};
  const double Es = estar(g), R = g.r;
  const double dy = std::pow(kPi * py / (2 * Es), 2) * R, Fy = 4.0 / 3.0 * Es * std::sqrt(R) * std::pow(dy, 1.5);
  const double dmax = 4 * dy, Fmax = Fy + kPi * py * R * (dmax - dy);
  const double Rp = 4 * Es * std::pow(R * dmax, 1.5) / (3 * Fmax), dp = dmax - R * dmax / Rp;
  const RunResult r = run(g, {dmax, 0.0, 1.5 * dmax}, 1e-6, 400);
  int zero = 0, positive = 0;
  const double t_unload_end = 2 * dmax / 1e-6;
  for (const Sample& s : r.samples) {
    if (s.t <= dmax / 1e-6 || s.t >= t_unload_end) continue;  // unloading segment
    if (s.displacement < dp * (1 - 1e-6)) {
      EXPECT_EQ(s.m.plate_force_N, 0.0) << s.displacement;
      ++zero;
    }
    if (s.displacement > dp * (1 + 1e-6)) {
      EXPECT_GT(s.m.plate_force_N, 0.0) << s.displacement;
      ++positive;
    }
  }
  EXPECT_GT(zero, 10);
  EXPECT_GT(positive, 10);
  ASSERT_EQ(count(r, "unload"), 1);
  ASSERT_EQ(count(r, "reload"), 1);
  EXPECT_NEAR(first(r, "unload")->displacement, dmax, 1e-9 * dmax);
  EXPECT_NEAR(first(r, "reload")->displacement, dmax, 1e-6 * dmax);
  // reloaded beyond delta_max: back on the loading curve
  const Sample& last = r.samples.back();
  EXPECT_NEAR(last.m.plate_force_N, Fy + kPi * py * R * (last.displacement - dy), 1e-9 * Fmax);
  std::cout << "[thornton_ning system] delta_p / delta_max = " << dp / dmax << "\n";
}

}  // namespace
}  // namespace ibond
