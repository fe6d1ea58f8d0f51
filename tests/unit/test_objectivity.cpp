// Objectivity of the bond deformation measures (acceptance item: "a bonded cluster rigidly rotated by 90 deg about a
// skew axis and translated has zero bond forces (< 1e-10 of the bond stiffness scale), and spinning it at constant
// omega for a full turn keeps them zero").
//
// Clusters: a jittered 2x2x2 cube (12 edge bonds, 2 face diagonals, 1 body diagonal: bonds of several directions and
// lengths) and a tetrahedron, Maxwell bonds with a parallel dashpot, no walls. A rigid motion x -> R x + T (every
// particle's Gibbs vector set to the same rotation) must leave every bond's spring forces f = System::bondSpringForces
// below the stiffness scale:
//   |f_k| < 1e-10 K_k L0   for k = n, s1, s2   (forces, N; K_k L0 = force of a stretch / shear of one bond length)
//   |f_k| < 1e-10 K_k      for k = t, b1, b2   (moments, N m; K_k * 1 rad)
// and the RHS loads (inertial mode: F_p = m_p dv_p/dt, T_p = I_p domega_p/dt) below 1e-10 of the particle's scales
// F* = sum over its bonds of max_k(K_k L0) (k = n, s) and T* = sum of max(K_t, K_b, K_s L0^2); in the quasi-static mode
// the RHS must be below 1e-7 of its response to a 1e-3 L0 displacement. Positions are rotated with Eigen's axis-angle
// matrix (independent of rotation.hpp), orientations by Gibbs vectors.
// The spin (a prescribed velocity is constant in time, so a rigid spin cannot be prescribed) is evaluated directly at
// 72 angles over a full turn: positions rotated about the skew axis, Gibbs vectors g = tan((theta - theta_base)/2) a
// relative to the last rebase, System::rebase on the state when |g| would exceed 1 (as the solver does), and the rigid
// velocity field v = omega x (x - c), omega_p = omega, so the dashpots (C du/dt = C B V) must vanish too. Control tests
// displace one particle by 1e-3 L0 along a bond / twist it by 1e-3 rad and require the expected forces K_n 1e-3 L0 and
// K_t 1e-3 (to 1 %), so the checks can fail.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "models/registry.hpp"
#include "models/rotation.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

constexpr double kR = 2.5e-6;
constexpr double kTol = 1e-10;

/// Gibbs vector g with R(g) = R(g1) R(g2).
Vec3 composeGibbs(const Vec3& g1, const Vec3& g2) { return (g1 + g2 + g1.cross(g2)) / (1 - g1.dot(g2)); }

Agglomerate cube(std::mt19937_64& rng) {
  Agglomerate a;
  std::uniform_real_distribution<double> jit(-0.02 * kR, 0.02 * kR);
  for (int k = 0; k < 8; ++k)
    a.particles.push_back({10 + k, Vec3(2 * kR * (k & 1), 2 * kR * ((k >> 1) & 1), 2 * kR * ((k >> 2) & 1)) +
                                       Vec3(jit(rng), jit(rng), jit(rng)), kR * (1 + jit(rng) / kR)});
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) a.bonds.push_back({i, i | bit, 0.5 * kR});
  a.bonds.push_back({0, 3, 0.4 * kR});  // face diagonals
  a.bonds.push_back({4, 6, 0.4 * kR});
  a.bonds.push_back({1, 6, 0.3 * kR});  // body diagonal
  return a;
}

Agglomerate tetrahedron() {
  Agglomerate a;
  const double s = 2 * kR;
  a.particles = {{1, Vec3(0, 0, 0), kR},
                 {2, Vec3(s, 0, 0), kR},
                 {3, Vec3(s / 2, s * std::sqrt(3.0) / 2, 0), kR},
                 {4, Vec3(s / 2, s * std::sqrt(3.0) / 6, s * std::sqrt(2.0 / 3.0)), kR}};
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) a.bonds.push_back({i, j, 0.5 * kR});
  return a;
}

SystemConfig config(SolverMode mode) {
  SystemConfig c;
  c.mode = mode;
  c.bond = resolveModelParams(*findModel("bond", "maxwell"),
                              {{"youngs_modulus_Pa", 2e9}, {"viscosity_Pa_s", 1e3}, {"damping_ratio", 0.5}},
                              "test_objectivity");
  c.contact = resolveModelParams(*findModel("contact", "hertz"), {}, "test_objectivity");
  c.pin.top_z_m = -1e-3;  // required by SystemConfig; no walls anyway
  c.plate_z0_m = 1e-3;
  c.walls = false;
  return c;
}

/// Largest ratio |f_k| / scale_k over all bonds (scale_k = K_k L0 for forces, K_k for moments).
double maxBondForceRatio(const System& sys, const Agglomerate& a, const double* y) {
  double worst = 0;
  for (int b = 0; b < sys.numBonds(); ++b) {
    const double L0 = (a.particles[a.bonds[b].j].x - a.particles[a.bonds[b].i].x).norm();
    const Vec6 f = sys.bondSpringForces(b, y);
    const Vec6& K = sys.bondLaw(b).K;
    for (int k = 0; k < 6; ++k) worst = std::max(worst, std::abs(f[k]) / (k < 3 ? K[k] * L0 : K[k]));
  }
  return worst;
}

/// Largest ratio of the RHS loads (inertial mode) to the particle scales F*, T* (see the header comment).
double maxLoadRatio(System& sys, const Agglomerate& a, const double* y) {
  const int D = sys.dofs();
  EXPECT_EQ(D, 12);
  std::vector<double> ydot(sys.size());
  sys.rhs(0.0, y, ydot.data());
  std::vector<double> Fs(sys.numParticles(), 0.0), Ts(sys.numParticles(), 0.0);
  for (int b = 0; b < sys.numBonds(); ++b) {
    const double L0 = (a.particles[a.bonds[b].j].x - a.particles[a.bonds[b].i].x).norm();
    const Vec6& K = sys.bondLaw(b).K;
    const double F = std::max(K[0], K[1]) * L0, T = std::max({K[3], K[4], K[1] * L0 * L0});
    for (int p : {a.bonds[b].i, a.bonds[b].j}) Fs[p] += F, Ts[p] += T;
  }
  double worst = 0;
  for (int p = 0; p < sys.numParticles(); ++p) {
    const double r = sys.radius(p), m = 3000 * 4.0 / 3.0 * std::numbers::pi * r * r * r, I = 0.4 * m * r * r;
    const Vec3 F = m * Eigen::Map<const Vec3>(&ydot[p * D + 6]), T = I * Eigen::Map<const Vec3>(&ydot[p * D + 9]);
    worst = std::max({worst, F.norm() / Fs[p], T.norm() / Ts[p]});
  }
  return worst;
}

/// Sets the state of a rigid motion of the reference cluster: x = R (x0 - c) + c + T with the absolute rotation R,
/// Gibbs vectors g_rel (relative to the current bond references) and the rigid velocity field of omega (inertial).
void setRigidState(const System& sys, const Agglomerate& a, const Mat3& R, const Vec3& gRel, const Vec3& c,
                   const Vec3& T, const Vec3& omega, double* y) {
  const int D = sys.dofs();
  sys.initialState(y);  // w = 0 (no viscous history), velocities 0
  for (int p = 0; p < sys.numParticles(); ++p) {
    const Vec3 x = R * (a.particles[p].x - c) + c + T;
    for (int k = 0; k < 3; ++k) y[p * D + k] = x[k], y[p * D + 3 + k] = gRel[k];
    if (D == 12) {
      const Vec3 v = omega.cross(x - (c + T));
      for (int k = 0; k < 3; ++k) y[p * D + 6 + k] = v[k], y[p * D + 9 + k] = omega[k];
    }
  }
}

Vec3 centroid(const Agglomerate& a) {
  Vec3 c = Vec3::Zero();
  for (const Particle& p : a.particles) c += p.x;
  return c / static_cast<double>(a.particles.size());
}

const Vec3 kAxis = Vec3(1, 2, 3).normalized();
const Vec3 kShift(3.1e-5, -2.2e-5, 1.7e-5);  // translation [m], several bond lengths
// Positions are rotated with Eigen's axis-angle matrix (independent of rotation.hpp), orientations by Gibbs vectors.
const Mat3 kR90 = Eigen::AngleAxisd(std::numbers::pi / 2, kAxis).toRotationMatrix();

TEST(Objectivity, RigidRotationBy90DegreesAboutSkewAxisAndTranslation) {
  std::mt19937_64 rng(5);
  for (const Agglomerate& a : {cube(rng), tetrahedron()}) {
    for (SolverMode mode : {SolverMode::QuasiStatic, SolverMode::Inertial}) {
      System sys(a, config(mode));
      std::vector<double> y(sys.size());
      const Vec3 g = std::tan(std::numbers::pi / 4) * kAxis;  // 90 deg about (1, 2, 3)
      ASSERT_LT((gibbsRotation(g) - kR90).norm(), 1e-15);     // same rotation, two representations
      // Reference state: zero forces (stress-free by construction).
      sys.initialState(y.data());
      EXPECT_LT(maxBondForceRatio(sys, a, y.data()), kTol);
      setRigidState(sys, a, kR90, g, Vec3::Zero(), kShift, Vec3::Zero(), y.data());
      // sanity: the motion is a 90-degree rotation (a bond direction turns by 90 deg about the axis)
      const Vec3 d0 = a.particles[1].x - a.particles[0].x;
      const Vec3 d1 = Vec3(y[sys.dofs()], y[sys.dofs() + 1], y[sys.dofs() + 2]) - Vec3(y[0], y[1], y[2]);
      EXPECT_NEAR((d1 - d1.dot(kAxis) * kAxis).dot(d0 - d0.dot(kAxis) * kAxis), 0.0, 1e-12 * d0.squaredNorm());
      const double ratio = maxBondForceRatio(sys, a, y.data());
      EXPECT_LT(ratio, kTol) << "bond forces of a rigidly rotated cluster";
      const double loads = mode == SolverMode::Inertial ? maxLoadRatio(sys, a, y.data()) : 0.0;
      EXPECT_LT(loads, kTol) << "RHS loads";
      if (mode == SolverMode::QuasiStatic) {
        // QS RHS (drag-scaled loads) vanishes relative to the response to a 1e-3 L0 displacement.
        std::vector<double> f0(sys.size()), f1(sys.size()), yp(y);
        sys.rhs(0.0, y.data(), f0.data());
        yp[0] += 1e-3 * 2 * kR;
        sys.rhs(0.0, yp.data(), f1.data());
        double n0 = 0, n1 = 0;
        for (int p = 0; p < sys.numParticles(); ++p)
          for (int k = 0; k < 3; ++k) n0 = std::max(n0, std::abs(f0[p * 6 + k])), n1 = std::max(n1, std::abs(f1[p * 6 + k]));
        EXPECT_GT(n1, 0.0);
        EXPECT_LT(n0, 1e-7 * n1) << "quasi-static RHS of a rigidly rotated cluster";
      }
      std::cout << "[ objectivity ] " << a.particles.size() << " particles, "
                << (mode == SolverMode::Inertial ? "inertial" : "quasi-static")
                << ": max |f_k| / (K_k L0 or K_k) after 90 deg + translation = " << ratio << ", max load ratio "
                << loads << (mode == SolverMode::Inertial ? "" : " (not evaluated)") << "\n";
    }
  }
}

TEST(Objectivity, SpinAtConstantOmegaForAFullTurnWithRebases) {
  std::mt19937_64 rng(6);
  for (const Agglomerate& a : {cube(rng), tetrahedron()}) {
    System sys(a, config(SolverMode::Inertial));
    const int D = sys.dofs();
    const double omega = 1.0 / sys.explicitCriticalStep();  // dashpot forces C B V would be ~K L0 if not objective
    const Vec3 w = omega * kAxis, c = centroid(a);
    std::vector<double> y(sys.size()), ydot(sys.size());
    const int steps = 72;
    const double dth = 2 * std::numbers::pi / steps;
    double base = 0, worstBond = 0, worstLoad = 0, worstKin = 0;
    int rebases = 0;
    for (int k = 0; k <= steps; ++k) {
      const double th = k * dth;
      Vec3 gRel = std::tan((th - base) / 2) * kAxis;
      if (gRel.norm() > 1.0 + 1e-12) {
        // The solver rebases when |g| reaches 1 (90 deg): rebase at the previous angle, then continue from there.
        const double prev = th - dth;
        setRigidState(sys, a, Eigen::AngleAxisd(prev, kAxis).toRotationMatrix(), std::tan((prev - base) / 2) * kAxis,
                      c, kShift, w, y.data());
        sys.rebase(y.data());
        for (int p = 0; p < sys.numParticles(); ++p)
          for (int q = 3; q < 6; ++q) ASSERT_EQ(y[p * D + q], 0.0);
        worstBond = std::max(worstBond, maxBondForceRatio(sys, a, y.data()));
        worstLoad = std::max(worstLoad, maxLoadRatio(sys, a, y.data()));
        base = prev, ++rebases;
        gRel = std::tan((th - base) / 2) * kAxis;
      }
      ASSERT_LE(gRel.norm(), 1.0 + 1e-12);
      // positions rotated by th about the axis through the centroid, Gibbs vectors relative to the last rebase
      setRigidState(sys, a, Eigen::AngleAxisd(th, kAxis).toRotationMatrix(), gRel, c, kShift, w, y.data());
      worstBond = std::max(worstBond, maxBondForceRatio(sys, a, y.data()));
      worstLoad = std::max(worstLoad, maxLoadRatio(sys, a, y.data()));
      // Kinematic rows: dx/dt = v, dg/dt = 1/2 W(g) omega = d/dt [tan((th - base)/2) a] = omega/2 (1 + |g|^2) a.
      sys.rhs(0.0, y.data(), ydot.data());
      for (int p = 0; p < sys.numParticles(); ++p) {
        const Vec3 gdot = Eigen::Map<const Vec3>(&ydot[p * D + 3]);
        const Vec3 expected = 0.5 * omega * (1 + gRel.squaredNorm()) * kAxis;
        worstKin = std::max(worstKin, (gdot - expected).norm() / (omega));
        const Vec3 xdot = Eigen::Map<const Vec3>(&ydot[p * D]), v = Eigen::Map<const Vec3>(&y[p * D + 6]);
        EXPECT_EQ(xdot, v);
      }
    }
    EXPECT_EQ(rebases, 3) << "rebases at 90, 180 and 270 deg expected";
    EXPECT_LT(worstBond, kTol) << "bond forces during the spin";
    EXPECT_LT(worstLoad, kTol) << "RHS loads (springs + dashpots) during the spin";
    EXPECT_LT(worstKin, 1e-14) << "dg/dt of the spin";
    // After the full turn the positions are back at the start (+ shift), with the orientation stored as 90 deg
    // relative to the references of the third rebase (270 deg).
    for (int p = 0; p < sys.numParticles(); ++p)
      EXPECT_LT((Vec3(y[p * D], y[p * D + 1], y[p * D + 2]) - (a.particles[p].x + kShift)).norm(), 1e-12 * kR);
    EXPECT_NEAR(base, 1.5 * std::numbers::pi, 1e-12);
    std::cout << "[ objectivity ] spin, " << a.particles.size() << " particles, " << rebases
              << " rebases: max bond force ratio " << worstBond << ", max load ratio " << worstLoad << "\n";
  }
}

TEST(Objectivity, NonRigidPerturbationsGiveTheExpectedForces) {
  std::mt19937_64 rng(7);
  const Agglomerate a = cube(rng);
  System sys(a, config(SolverMode::Inertial));
  const int D = sys.dofs();
  std::vector<double> y(sys.size());
  const Vec3 g = kAxis;  // 90 deg
  const int b = 0;
  const auto [i, j] = sys.bondEnds(b);
  const double L0 = (a.particles[j].x - a.particles[i].x).norm();
  const Vec6& K = sys.bondLaw(b).K;

  // (1) particle j displaced by 1e-3 L0 along the (rotated) bond axis: u_n = 1e-3 L0, f_n = K_n 1e-3 L0.
  setRigidState(sys, a, kR90, g, Vec3::Zero(), kShift, Vec3::Zero(), y.data());
  ASSERT_LT(maxBondForceRatio(sys, a, y.data()), kTol);
  const Vec3 n = (Vec3(y[j * D], y[j * D + 1], y[j * D + 2]) - Vec3(y[i * D], y[i * D + 1], y[i * D + 2])).normalized();
  for (int k = 0; k < 3; ++k) y[j * D + k] += 1e-3 * L0 * n[k];
  const Vec6 f1 = sys.bondSpringForces(b, y.data());
  EXPECT_NEAR(f1[0], K[0] * 1e-3 * L0, 1e-2 * K[0] * 1e-3 * L0);
  EXPECT_GT(maxBondForceRatio(sys, a, y.data()), 1e-4);
  EXPECT_GT(maxLoadRatio(sys, a, y.data()), 1e-5);

  // (2) particle j twisted by 1e-3 rad about the bond axis: u_t = sin(1e-3), f_t = K_t 1e-3 (sign: j ahead of i).
  setRigidState(sys, a, kR90, g, Vec3::Zero(), kShift, Vec3::Zero(), y.data());
  const Vec3 gj = composeGibbs(std::tan(0.5e-3) * n, g);  // R(gj) = R(1e-3 about n) R(g)
  for (int k = 0; k < 3; ++k) y[j * D + 3 + k] = gj[k];
  const Vec6 f2 = sys.bondSpringForces(b, y.data());
  EXPECT_NEAR(std::abs(f2[3]), K[3] * 1e-3, 1e-2 * K[3] * 1e-3);
  EXPECT_GT(maxBondForceRatio(sys, a, y.data()), 1e-4);

  // (3) a non-rigid velocity field (one particle moving) gives dashpot loads although the springs are relaxed.
  setRigidState(sys, a, kR90, g, Vec3::Zero(), kShift, Vec3::Zero(), y.data());
  const double vs = 1e-3 * L0 / sys.explicitCriticalStep();
  for (int k = 0; k < 3; ++k) y[j * D + 6 + k] = vs * n[k];
  EXPECT_LT(maxBondForceRatio(sys, a, y.data()), kTol);
  EXPECT_GT(maxLoadRatio(sys, a, y.data()), 1e-5);
  std::cout << "[ objectivity ] controls: f_n / (K_n 1e-3 L0) = " << f1[0] / (K[0] * 1e-3 * L0)
            << ", |f_t| / (K_t 1e-3) = " << std::abs(f2[3]) / (K[3] * 1e-3) << "\n";
}

}  // namespace
}  // namespace ibond
