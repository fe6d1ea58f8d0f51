// Verification of bond breakage (Potyondy & Cundall criterion, maxwell_bond.hpp) located by CVODE's root finding
// in the run loop (simulation.hpp).
//
// Analytic solution. A Maxwell bond stretched at the constant rate v (one end at rest, the other prescribed with
// velocity v along the axis) carries f_n = K_n v tau (1 - e^{-t/tau}), K_n = E A / L0, no moment, so its tensile
// stress is sigma(t) = f_n / A = E v tau (1 - e^{-t/tau}) / L0 and it breaks when sigma = sigma_max:
//   t_b = -tau ln(1 - sigma_max L0 / (E v tau))        (tau = eta / E).
// 1. One bond: |t_num - t_b| / t_b < 1e-8 (rtol 1e-11; the quasi-static default integrator, IDAS), stress at the event = sigma_max (1e-6).
// 2. A chain of 10 bonds, 11 particles on a line with unequal spacings L0_k (a shuffled grading), particle k
//    prescribed with velocity k v: every bond stretches at the rate v, its stress is E v tau (1 - e^{-t/tau}) / L0_k,
//    so bond k breaks at t_k = -tau ln(1 - sigma_max L0_k / (E v tau)) (the shortest first). The bond strength is
//    one value per model, so the grading is by L0 (the bond radius would not change the stress). Checked: one
//    tensile event per bond, in the order of increasing L0, each at t_k within 1e-8 relative.
// Both with relax_at_events = false and true (all particles are prescribed, so the relaxation has nothing to
// move; the prescribed motion must survive the event).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>
#include <vector>

#include "models/registry.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

constexpr double kR = 2.5e-6, kRb = 0.5 * kR;
constexpr double kE = 2e9, kEta = 1e7, kTau = kEta / kE;  // 5e-3 s
constexpr double kSigmaMax = 1e7;                        // [Pa]
constexpr double kV = 1e-5;                              // stretch rate [m/s]

double breakTime(double L0) { return -kTau * std::log(1 - kSigmaMax * L0 / (kE * kV * kTau)); }

/// Particles at x_k (on the x axis), consecutive bonds, particle k prescribed with velocity k v e_x.
struct Line {
  Agglomerate agg;
  SystemConfig cfg;
};

Line makeLine(const std::vector<double>& x) {
  Line l;
  const int np = static_cast<int>(x.size());
  for (int k = 0; k < np; ++k) l.agg.particles.push_back({100 + k, Vec3(x[k], 0, 0), kR});
  for (int k = 0; k + 1 < np; ++k) l.agg.bonds.push_back({k, k + 1, kRb});
  SystemConfig& c = l.cfg;
  c.mode = SolverMode::QuasiStatic;
  c.material.density_kg_m3 = 3000;
  c.material.youngs_modulus_Pa = kE;
  c.bond = resolveModelParams(*findModel("bond", "maxwell"),
                              {{"youngs_modulus_Pa", kE},
                               {"viscosity_Pa_s", kEta},
                               {"tensile_strength_Pa", kSigmaMax},
                               {"shear_strength_Pa", 1e12}},
                              "test");
  c.contact = resolveModelParams(*findModel("contact", "hertz"), {}, "test");
  c.pin.top_z_m = -1.0;
  c.walls = false;
  c.prescribed.assign(np, 1);
  c.prescribed_velocity.resize(np);
  c.prescribed_angular_velocity.assign(np, Vec3::Zero());
  for (int k = 0; k < np; ++k) c.prescribed_velocity[k] = Vec3(k * kV, 0, 0);
  return l;
}

RunSettings settings(bool relax) {
  RunSettings rs;
  rs.solver.rtol = 1e-11;
  rs.solver.atol_position_m = 1e-22;
  rs.solver.atol_angle_rad = 1e-16;
  rs.solver.relax_at_events = relax;
  rs.samples_per_segment = 20;
  return rs;
}

std::vector<const EventRecord*> bondEvents(const RunResult& r) {
  std::vector<const EventRecord*> ev;
  for (const EventRecord& e : r.events)
    if (e.kind == "bond_tensile" || e.kind == "bond_shear") ev.push_back(&e);
  return ev;
}

/// Prescribed particles end at x0 + v t_end, whatever happened in between.
void expectPrescribedMotion(const System& sys, const Line& l, const RunResult& r, double t_end) {
  for (int p = 0; p < sys.numParticles(); ++p) {
    const Vec3 x = Eigen::Map<const Vec3>(r.final_state.data() + p * sys.dofs());
    const Vec3 expected = l.agg.particles[p].x + t_end * l.cfg.prescribed_velocity[p];
    EXPECT_LT((x - expected).norm(), 1e-6 * kV * t_end) << "particle " << p << ": " << x.transpose() << " vs "
                                                          << expected.transpose();
  }
}

class BreakageRelax : public ::testing::TestWithParam<bool> {};

TEST_P(BreakageRelax, SingleBondConstantRate) {
  const double L0 = 2 * kR, tb = breakTime(L0), t_end = 2 * tb;
  Line l = makeLine({0.0, L0});
  System sys(l.agg, l.cfg);
  const RunResult r = runSimulation(sys, {{"stretch", 0.0, t_end, 0.0, 0.0}}, settings(GetParam()));
  ASSERT_EQ(r.bond_break_time.size(), 1u);
  ASSERT_FALSE(std::isnan(r.bond_break_time[0])) << "bond did not break";
  const double err = std::abs(r.bond_break_time[0] - tb) / tb;
  std::cout << "[breakage single relax=" << GetParam() << "] t_b = " << tb << " s, rel. error " << err << "\n";
  EXPECT_LT(err, 1e-8);
  EXPECT_EQ(r.bond_break_mode[0], "tensile");
  const auto ev = bondEvents(r);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0]->kind, "bond_tensile");
  EXPECT_EQ(ev[0]->id_a, 0);
  EXPECT_EQ(ev[0]->generation, 0);
  EXPECT_DOUBLE_EQ(ev[0]->t, r.bond_break_time[0]);
  EXPECT_NEAR(ev[0]->sigma, kSigmaMax, 1e-6 * kSigmaMax);
  EXPECT_NEAR(ev[0]->tau, 0.0, 1e-6 * kSigmaMax);
  EXPECT_FALSE(sys.bondAlive(0));
  EXPECT_EQ(r.samples.back().m.intact_bonds, 0);
  // Just before the break the bond was intact, just after it is gone.
  for (const Sample& s : r.samples) {
    if (std::abs(s.t - tb) > 1e-6 * tb) {
      EXPECT_EQ(s.m.intact_bonds, s.t < tb ? 1 : 0) << "t = " << s.t;
    }
  }
  expectPrescribedMotion(sys, l, r, t_end);
}

TEST_P(BreakageRelax, GradedChainBreaksInOrder) {
  const int nb = 10;
  const int perm[nb] = {3, 7, 0, 9, 5, 1, 8, 2, 6, 4};  // grading rank of bond k
  std::vector<double> L0(nb), x{0.0};
  for (int k = 0; k < nb; ++k) L0[k] = 2 * kR * (1 + 0.04 * perm[k]), x.push_back(x.back() + L0[k]);
  std::vector<double> tb(nb);
  for (int k = 0; k < nb; ++k) tb[k] = breakTime(L0[k]);
  const double t_end = 1.2 * *std::max_element(tb.begin(), tb.end());
  Line l = makeLine(x);
  System sys(l.agg, l.cfg);
  const RunResult r = runSimulation(sys, {{"stretch", 0.0, t_end, 0.0, 0.0}}, settings(GetParam()));

  std::vector<int> order(nb);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return tb[a] < tb[b]; });
  const auto ev = bondEvents(r);
  ASSERT_EQ(ev.size(), std::size_t(nb));
  double worst = 0;
  for (int i = 0; i < nb; ++i) {
    const int b = order[i];
    EXPECT_EQ(ev[i]->id_a, b) << "event " << i;
    EXPECT_EQ(ev[i]->kind, "bond_tensile");
    EXPECT_EQ(ev[i]->generation, 0) << "bond " << b << " broke in a cascade";
    ASSERT_FALSE(std::isnan(r.bond_break_time[b]));
    const double err = std::abs(r.bond_break_time[b] - tb[b]) / tb[b];
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-8) << "bond " << b << ": " << r.bond_break_time[b] << " vs " << tb[b];
    EXPECT_NEAR(ev[i]->sigma, kSigmaMax, 1e-6 * kSigmaMax) << "bond " << b;
  }
  std::cout << "[breakage chain relax=" << GetParam() << "] worst rel. error of the break times " << worst
            << " (first " << tb[order[0]] << " s, last " << tb[order[nb - 1]] << " s)\n";
  EXPECT_EQ(r.samples.back().m.intact_bonds, 0);
  expectPrescribedMotion(sys, l, r, t_end);
}

INSTANTIATE_TEST_SUITE_P(Breakage, BreakageRelax, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "RelaxAtEvents" : "NoRelax"; });

}  // namespace
}  // namespace ibond
