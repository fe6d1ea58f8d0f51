// The event relaxation respects the neighbour list (solver/relaxation.hpp, "Neighbour list").
//
// Set-up (z axis, radius r, no walls, quasi-static): sphere C prescribed at the origin, sphere B bonded to C by an
// elastic bond of rest length L0 = 2 r (B's initial centre at z = 2 r), sphere A prescribed at z_A = 4.6 r (gap
// 0.6 r to B at rest). The state is then set with B pulled up to z = 7 r, above A (gap 0.4 r), and the list is
// built there with skin 0.2 r: A-B is no candidate. Relaxed, B is pulled back towards C and must stop on A.
//   - A relaxation on a list that misses A-B would pull B through A to its rest position z = 2 r (the relaxation
//     sees only listed pairs). Instead, the first relax() stops where B has moved s = 0.2 r (the validity bound
//     of the list: neighbourRoot = 0 to the bisection's precision) with needs_rebuild set.
//   - Rebuilding and relaxing on (as Simulation::topologyChange does, from the pseudo-time step the stopped
//     relaxation had reached) converges with B resting on A. Equilibrium
//     along the axis: K_n (z_B - L0) = k_H delta^(3/2), delta = 2 r - (z_B - z_A), K_n = E_b pi R_b^2 / L0,
//     k_H = 4/3 E* sqrt(r / 2), E* = E / (2 (1 - nu^2)) for two equal spheres. Solved here by bisection; the
//     relaxed z_B must match to 1e-9 of r (the relaxation stops at || h_ref f ||_WRMS < 1e-2 with position
//     weights rtol |x| + atol ~ 1e-12 m: measured 1.4e-15 r). With weights of 1e-14 m the iteration stagnated
//     at 1.3 times its tolerance (the force balance then asks for ~1e-19 N on forces of 2e-5 N).
// The run's wall-time budget reaches into the relaxation (Relaxer::setDeadline): with a deadline already past,
// relax() returns interrupted before its first iteration and leaves the state as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <vector>

#include "models/registry.hpp"
#include "solver/relaxation.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

constexpr double kR = 2.5e-6, kRb = 0.5 * kR, kEb = 2e6, kE = 2e9, kNu = 0.25, kZA = 4.6 * kR;

/// The set-up above: B pulled up above A, the list built there; y its state.
std::unique_ptr<System> pulledPastA(std::vector<double>& y) {
  Agglomerate a;
  a.particles = {{0, Vec3(0, 0, 0), kR}, {1, Vec3(0, 0, 2 * kR), kR}, {2, Vec3(0, 0, kZA), kR}};
  a.bonds = {{0, 1, kRb}};
  SystemConfig c;
  c.mode = SolverMode::QuasiStatic;
  c.material.density_kg_m3 = 3000;
  c.material.youngs_modulus_Pa = kE;
  c.material.poisson_ratio = kNu;
  c.bond = resolveModelParams(*findModel("bond", "elastic"),
                              {{"youngs_modulus_Pa", kEb}, {"tensile_strength_Pa", kInf}, {"shear_strength_Pa", kInf}},
                              "test");
  c.contact = resolveModelParams(*findModel("contact", "hertz"), {}, "test");
  c.walls = false;
  c.neighbour_skin_ratio = 0.2;
  c.prescribed = {1, 0, 1};
  c.prescribed_velocity = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  auto sys = std::make_unique<System>(a, c);
  std::vector<double> y_new;
  y.assign(sys->size(), 0.0);
  sys->initialState(y.data());
  y[sys->dofs() + 2] = 7 * kR;  // B pulled up above A
  if (sys->rebuildNeighbours(y.data(), y_new) != System::NeighbourChange::Same) y = y_new;
  return sys;
}

SolverInput tightTolerances() {
  SolverInput si;
  si.rtol = 1e-8;
  si.atol_position_m = 1e-12;
  si.atol_angle_rad = 1e-12 / kR;
  return si;
}

TEST(RelaxationNeighbours, AFragmentPulledPastAnUnlistedSphereStopsOnIt) {
  std::vector<double> y, y_new;
  std::unique_ptr<System> owner = pulledPastA(y);
  System& sys = *owner;
  const int D = sys.dofs();
  ASSERT_EQ(sys.numPairCandidates(), 1);  // the bonded pair C-B only
  const SolverInput si = tightTolerances();
  const auto relaxOnce = [&](RelaxationStats& st, double dtau0) {
    std::vector<double> atol(sys.size());
    sys.absoluteTolerances(si, atol.data());
    Relaxer relaxer(sys, si.rtol, atol, SparseLu{});
    st = relaxer.relax(0.0, y.data(), /*h_ref=*/1e-2, /*tol=*/1e-2, /*max_iter=*/200, dtau0);
    // The relaxer's timed sparse LU books every factorisation of this relaxation, and solves with it.
    EXPECT_EQ(relaxer.timers().klu_factorizations, st.factorizations);
    EXPECT_EQ(relaxer.timers().klu_setup > 0, st.factorizations > 0);
    EXPECT_EQ(relaxer.timers().klu_solve > 0, st.iterations > 0);
  };
  RelaxationStats st;
  relaxOnce(st, 0.0);
  ASSERT_TRUE(st.needs_rebuild);
  EXPECT_FALSE(st.converged);
  const double root = sys.neighbourRoot(y.data());
  EXPECT_GE(root, 0.0);
  EXPECT_LT(root, 1e-6);
  EXPECT_NEAR(7 * kR - y[D + 2], 0.2 * kR, 1e-6 * kR);  // moved exactly s: m1 + m2 = s, A and C at rest

  int rebuilds = 0;
  while (st.needs_rebuild && rebuilds < 50) {
    ++rebuilds;
    if (sys.rebuildNeighbours(y.data(), y_new) != System::NeighbourChange::Same) y = y_new;
    relaxOnce(st, st.dtau);  // on from the pseudo-time step it stopped at, as Simulation::topologyChange does
  }
  ASSERT_TRUE(st.converged);
  EXPECT_EQ(sys.numPairCandidates(), 2);  // A-B entered the list

  const double Kn = kEb * std::numbers::pi * kRb * kRb / (2 * kR);
  const double kH = 4.0 / 3.0 * kE / (2 * (1 - kNu * kNu)) * std::sqrt(0.5 * kR);
  const auto imbalance = [&](double z) { return Kn * (z - 2 * kR) - kH * std::pow(2 * kR - (z - kZA), 1.5); };
  double lo = kZA + kR, hi = kZA + 2 * kR;  // imbalance < 0 at lo (deep overlap), > 0 at hi (touching)
  for (int it = 0; it < 200; ++it) (imbalance(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  const double zB = y[D + 2];
  std::cout << "[relaxation neighbours] " << rebuilds << " rebuilds; z_B = " << zB / kR << " r, analytic "
            << lo / kR << " r, error " << std::abs(zB - lo) / kR << " r; lateral drift " << std::hypot(y[D], y[D + 1])
            << " m\n";
  EXPECT_GE(rebuilds, 2);
  EXPECT_NEAR(zB, lo, 1e-9 * kR);
  EXPECT_LT(std::hypot(y[D], y[D + 1]), 1e-12 * kR);
}

// A relaxation stopped for a rebuild goes on at the pseudo-time step it had reached (relax()'s dtau0 =
// RelaxationStats::dtau, relaxation.hpp). From the pulled state, relaxed at h_ref = 1e-2 s, the first step
// already reaches the validity bound. Started at dtau0 = 1e-12 s (1e-5 of the drag time t_relax = 1e-7 s) instead,
// B moves by ~1e-5 of its 5 r stretch per step at first, the residual stays nearly the same, so the energy
// merit grows dtau by exactly x2 per accepted step (kEnergyGrowth): the bound (0.2 r) comes after
// ~1 + log2(0.2 / 5e-5) = 13 steps, and the stop reports the pseudo-time step of its last step, dtau0 2^(n-1)
// (measured: 13 iterations, 4.096e-9 s).
TEST(RelaxationNeighbours, ARelaxationStartsAtTheGivenPseudoTimeStep) {
  std::vector<double> y0;
  std::unique_ptr<System> sys = pulledPastA(y0);
  std::vector<double> atol(sys->size());
  sys->absoluteTolerances(tightTolerances(), atol.data());
  const auto relaxFrom = [&](double dtau0, std::vector<double>& y) {
    y = y0;
    Relaxer relaxer(*sys, 1e-8, atol, SparseLu{});
    return relaxer.relax(0.0, y.data(), /*h_ref=*/1e-2, /*tol=*/1e-2, /*max_iter=*/200, dtau0);
  };
  std::vector<double> ya, yb;
  const RelaxationStats a = relaxFrom(0.0, ya), b = relaxFrom(1e-12, yb);
  std::cout << "[relaxation neighbours] to the validity bound: " << a.iterations << " iterations from h_ref, "
            << b.iterations << " from 1e-12 s (reaching dtau " << b.dtau << " s)\n";
  ASSERT_TRUE(a.needs_rebuild);
  ASSERT_TRUE(b.needs_rebuild);
  EXPECT_EQ(a.iterations, 1);
  EXPECT_GE(b.iterations, 10);
  EXPECT_DOUBLE_EQ(b.dtau, 1e-12 * std::ldexp(1.0, b.iterations - 1));
  const int D = sys->dofs();
  EXPECT_NEAR(ya[D + 2], yb[D + 2], 1e-6 * kR);  // both end on the bound: B moved by the skin
}

TEST(RelaxationNeighbours, APassedDeadlineInterruptsBeforeTheFirstIteration) {
  std::vector<double> y;
  std::unique_ptr<System> sys = pulledPastA(y);
  const std::vector<double> y0 = y;
  std::vector<double> atol(sys->size());
  sys->absoluteTolerances(tightTolerances(), atol.data());
  Relaxer relaxer(*sys, 1e-8, atol, SparseLu{});
  relaxer.setDeadline(wallClock() - 1.0);
  const RelaxationStats st = relaxer.relax(0.0, y.data(), 1e-2, 1e-2, 200);
  EXPECT_TRUE(st.interrupted);
  EXPECT_FALSE(st.converged);
  EXPECT_EQ(st.iterations, 0);
  EXPECT_EQ(y, y0);
  EXPECT_EQ(relaxer.timers().klu_factorizations, 0);
  EXPECT_EQ(relaxer.timers().klu_setup + relaxer.timers().klu_solve, 0.0);
  relaxer.setDeadline(HUGE_VAL);  // and without it, the same relaxer moves B (to the list's validity radius)
  const RelaxationStats free = relaxer.relax(0.0, y.data(), 1e-2, 1e-2, 200);
  EXPECT_FALSE(free.interrupted);
  EXPECT_GT(free.iterations, 0);
  EXPECT_NE(y, y0);
}

}  // namespace
}  // namespace ibond
