// The frame of the quasi-static drag (solver.drag_frame, system.hpp):
//   affine (default): dx/dt = v_bg + F / c,  v_bg(z) = -v (z - z_pin) / (z_plate - z_pin) e_z
//   rest:             dx/dt = F / c
// with c = m / t_d, t_d = explicitCriticalStep()^2 / relaxation_time_s, v = dd/dt the plate speed.
// 1. The flow itself: a free sphere between pin face and plate, touching neither: dx/dt = v_bg exactly, and the
//    Jacobian's (z, z) entry is dv_bg,z/dz = -v / (z_plate - z_pin) (both closed form; 1e-12 relative). Without the
//    flow (rest) dx/dt = 0; nor without pin and plate (walls = false).
// 2. A free sphere (radius R) pressed between a pin face and a plate of the same material. By symmetry its centre
//    stays at mid-gap and moves at dz/dt = -v / 2, which is the flow's value there (z - z_pin = (z_plate - z_pin)/2):
//      affine: no drag, F_pin = F_plate = k (d / 2)^{3/2}, k = 4/3 E* sqrt(R), for any relaxation time;
//      rest:   the drag c v / 2 is carried by the plate: F_plate - F_pin = c v / 2.
//    The relaxation time is 3e-5 s so that c v / 2 is 2.5 % of the final force. Tolerances: affine imbalance and
//    error 1e-6 of the force (the integration tolerance, rtol 1e-9); rest: the imbalance equals c v / 2 within 2 %
//    (the pin overlap grows at v/2 - e'/2, e = delta_plate - delta_pin = (c v / 2) / k' ~ 1.7 % of delta falls as
//    delta^-1/2, so e' ~ -0.9 % of v). In the affine frame the drag loss (F . dx/dt summed over particles, F = 0
//    here) vanishes (1e-6 of the plate work). Energy balance (plate work = contact energy + drag loss) in both
//    frames within 1e-2 of the plate work: the quadratures' absolute tolerance (quadrature_atol = 1e-18 J,
//    integrator.hpp) is coarse for the 6e-14 J of plate work here (measured 0.57 %; 0.043 % with 1e-24 J).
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

SystemConfig config(DragFrame frame, double t_relax) {
  SystemConfig c = wallConfig();
  c.drag_frame = frame;
  c.relaxation_time_s = t_relax;
  return c;
}

Agglomerate oneSphere() {
  Agglomerate a;
  a.particles = {{1, Vec3(0, 0, 0), kR}};
  return a;
}

double dragCoefficient(const System& sys, double t_relax) {
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(kR, 3), tc = sys.explicitCriticalStep();
  return m * t_relax / (tc * tc);
}

TEST(DragFrame, TheAffineFlowAndItsJacobian) {
  for (const DragFrame frame : {DragFrame::Affine, DragFrame::Rest}) {
    SystemConfig c = config(frame, 1e-7);
    c.pin.top_z_m = -3 * kR;  // gaps of 2 R below and 1 R above the sphere: no contact
    c.plate_z0_m = 2 * kR;
    System sys(oneSphere(), c);
    const double v = 1e-5, t = 0.1;  // the plate has come down by v t = 1e-6 m
    sys.plate() = {0.0, 0.0, v};
    const double gap = (2 * kR - v * t) - (-3 * kR);
    std::vector<double> y(sys.size()), f(sys.size()), vals(sys.pattern().nnz());
    sys.initialState(y.data());
    sys.rhs(t, y.data(), f.data());
    sys.jacobian(t, y.data(), vals.data());
    const double vz = frame == DragFrame::Affine ? -v * (0 + 3 * kR) / gap : 0.0;
    const double dvz = frame == DragFrame::Affine ? -v / gap : 0.0;
    EXPECT_NEAR(f[2], vz, 1e-12 * v);
    EXPECT_EQ(f[0], 0.0);
    EXPECT_EQ(f[1], 0.0);
    EXPECT_NEAR(vals[sys.pattern().slot(2, 2)], dvz, 1e-12 * v / gap);
    EXPECT_NEAR(sys.backgroundVelocity(t, Vec3(0, 0, 0)).z(), vz, 1e-12 * v);
  }
}

TEST(DragFrame, NoFlowWithoutTheWalls) {  // no pin face and plate: nothing defines the flow, dx/dt = F / c
  SystemConfig c = config(DragFrame::Affine, 1e-7);
  c.walls = false;
  Agglomerate a;  // a bonded pair (one free sphere without walls or bonds has no stiffness scale for its drag)
  a.particles = {{1, Vec3(0, 0, 0), kR}, {2, Vec3(0, 0, 2 * kR), kR}};
  a.bonds = {{0, 1, 0.5 * kR}};
  System sys(a, c);
  sys.plate() = {0.0, 0.0, 1e-5};
  std::vector<double> y(sys.size()), f(sys.size());
  sys.initialState(y.data());
  sys.rhs(0.1, y.data(), f.data());
  EXPECT_EQ(f[2], 0.0);  // the bond is at its rest length: F = 0
  EXPECT_EQ(f[8], 0.0);
  EXPECT_EQ(sys.backgroundVelocity(0.1, Vec3(0, 0, 1e-6)).norm(), 0.0);
}

struct Pressed {
  double imbalance = 0, error_affine = 0, force = 0, balance = 0, drag_loss = 0, plate_work = 0, c = 0;
};

Pressed press(DragFrame frame) {
  const double t_relax = 3e-5;
  SystemConfig c = config(frame, t_relax);
  c.pin.top_z_m = -kR;  // touching pin and plate at t = 0
  c.plate_z0_m = kR;
  System sys(oneSphere(), c);
  const double d_max = 0.01 * kR, v = 1e-5;
  const RunResult r = runSimulation(sys, {{"load", 0.0, d_max / v, 0.0, v}}, tightRunSettings(100));
  const double k = 4.0 / 3.0 * estarWall() * std::sqrt(kR);
  Pressed p;
  p.c = dragCoefficient(sys, t_relax);
  const Sample& s = r.samples.back();
  p.force = s.m.plate_force_N;
  p.imbalance = s.m.plate_force_N - s.m.pin_force_N;
  p.error_affine = s.m.plate_force_N - k * std::pow(0.5 * s.displacement, 1.5);
  p.balance = energyBalance(s).error;
  p.drag_loss = s.drag_loss;
  p.plate_work = s.plate_work;
  return p;
}

TEST(DragFrame, ASymmetricSpherePressedAtMidGapHasNoDragInTheAffineFrame) {
  const double v = 1e-5;
  const Pressed a = press(DragFrame::Affine), r = press(DragFrame::Rest);
  std::cout << "[drag frame] final force " << a.force << " N; affine: imbalance " << a.imbalance / a.force
            << ", error vs k (d/2)^1.5 " << a.error_affine / a.force << ", drag loss " << a.drag_loss / a.plate_work
            << " of the plate work; rest: imbalance " << r.imbalance << " N vs c v / 2 = " << 0.5 * r.c * v
            << " N; energy balance " << a.balance / a.plate_work << " / " << r.balance / r.plate_work << "\n";
  EXPECT_GT(0.5 * r.c * v, 0.01 * r.force);  // the set-up makes the rest-frame drag visible
  EXPECT_LT(0.5 * r.c * v, 0.05 * r.force);  // and keeps it a small perturbation (the 2 % estimate)
  EXPECT_LT(std::abs(a.imbalance), 1e-6 * a.force);
  EXPECT_LT(std::abs(a.error_affine), 1e-6 * a.force);
  EXPECT_NEAR(r.imbalance, 0.5 * r.c * v, 0.02 * 0.5 * r.c * v);
  EXPECT_LT(std::abs(a.drag_loss), 1e-6 * a.plate_work);
  EXPECT_LT(std::abs(a.balance), 1e-2 * a.plate_work);
  EXPECT_LT(std::abs(r.balance), 1e-2 * r.plate_work);
}

}  // namespace
}  // namespace ibond
