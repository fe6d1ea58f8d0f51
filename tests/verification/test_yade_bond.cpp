// Two-particle test of the yade_cohfrict bond (models/yade_bond.hpp) against the documented formulas of Yade's
// CohFrictPhys (../shared/data/peer-yade/README.md, Yade 2023.02a):
//   kn = 2 E r1 r2 / (r1 + r2), ks = 0.3 kn, kr = ktw = 2 ks r1 r2, F_n,max = F_s,max = 1e7 Pa min(r)^2,
//   normal   Fn = kn (un - un0)         -> particle 2 pulled back by kn Delta after a stretch Delta (exact)
//   shear    u_s = (r1 + r2)/L0 delta   (Yade's contact-point kinematics, alpha = (r1 + r2)/L) for a transverse
//            translation delta, and u_s = r1 theta1 + r2 theta2 for rotations about s (the lever arms r1, r2);
//            ibond's particle force is the virtual-work conjugate ks u_s (r1 + r2)/L (Yade applies ks u_s)
//   bending  M = kr (theta2 - theta1) about the rotation axis, twist M = ktw theta about n (small imposed rotations)
//   breakage g_t = 1 - f_n / F_n,max, g_s = 1 - (|F_s| + f_n tan phi) / F_s,max (f_n tension positive), i.e. Yade's
//            |Fs| > F_s,max + Fn tan phi with Fn compression positive.
// A gapped bond (L0 = 1.05 (r1 + r2)) of unequal spheres, both free, in the inertial mode at rest (no dashpot), so
// the loads are m a and I alpha of the rhs. Tolerances: 1e-10 where the measure is exact (normal stretch), 1e-6
// where the imposed motion is small (theta^2 ~ 1e-10; a transverse offset delta = 1e-7 L0 because it turns the force
// by O(delta / L0)), 1e-12 for the formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "models/registry.hpp"
#include "models/rotation.hpp"
#include "models/yade_bond.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

constexpr double kR1 = 5e-6, kR2 = 6e-6, kE = 1e9, kRho = 3000;
constexpr double kL0 = 1.05 * (kR1 + kR2);
const double kTanPhi = std::tan(std::numbers::pi / 6);

/// Yade's documented per-bond values, computed here (independent of makeYadeBondLaw).
BondValues yadeValues() {
  BondValues v;
  v.kn_N_per_m = 2 * kE * kR1 * kR2 / (kR1 + kR2);
  v.ks_N_per_m = 0.3 * v.kn_N_per_m;
  v.kr_Nm_per_rad = v.ktw_Nm_per_rad = 2 * v.ks_N_per_m * kR1 * kR2;
  v.normal_strength_N = v.shear_strength_N = 1e7 * kR1 * kR1;
  return v;
}

struct YadePair {
  System sys;
  std::vector<double> y, ydot, g;
  Vec3 n = Vec3::UnitX(), t, s;
  double m[2], I[2];
  explicit YadePair(bool csv_values)
      : sys(makeAgg(csv_values), makeConfig(csv_values)), y(sys.size()), ydot(sys.size()), g(sys.numRoots()) {
    sys.initialState(y.data());
    t = anyNormal(n), s = n.cross(t);
    for (int p = 0; p < 2; ++p) {
      const double r = p ? kR2 : kR1;
      m[p] = kRho * 4.0 / 3.0 * std::numbers::pi * r * r * r, I[p] = 0.4 * m[p] * r * r;
    }
  }
  static Agglomerate makeAgg(bool csv_values) {
    Agglomerate a;
    a.particles = {{0, Vec3(0, 0, 0), kR1}, {1, Vec3(kL0, 0, 0), kR2}};
    a.bonds = {{0, 1, kR1}};
    if (csv_values) a.bonds[0].values = yadeValues();
    return a;
  }
  static SystemConfig makeConfig(bool csv_values) {
    SystemConfig c;
    c.mode = SolverMode::Inertial;
    c.material.density_kg_m3 = kRho;
    c.material.youngs_modulus_Pa = kE;
    c.bond = resolveModelParams(*findModel("bond", "yade_cohfrict"),
                                {{"per_bond_values", csv_values ? 1.0 : 0.0}, {"damping_ratio", 0.0}}, "test");
    c.contact = resolveModelParams(*findModel("contact", "hertz"), {{"damping_ratio", 0.0}}, "test");
    c.pin.top_z_m = -1.0;
    c.walls = false;
    return c;
  }
  Eigen::Map<Vec3> x(int p) { return Eigen::Map<Vec3>(y.data() + 12 * p); }
  Eigen::Map<Vec3> gibbs(int p) { return Eigen::Map<Vec3>(y.data() + 12 * p + 3); }
  void rotate(int p, const Vec3& theta) { gibbs(p) = std::tan(theta.norm() / 2) * theta.normalized(); }
  void eval() {
    sys.rhs(0, y.data(), ydot.data());
    sys.roots(0, y.data(), g.data());
  }
  Vec3 force(int p) const { return m[p] * Eigen::Map<const Vec3>(ydot.data() + 12 * p + 6); }
  Vec3 torque(int p) const { return I[p] * Eigen::Map<const Vec3>(ydot.data() + 12 * p + 9); }
};

double rel(const Vec3& a, const Vec3& b) { return (a - b).norm() / b.norm(); }

TEST(YadeBond, StiffnessesAndStrengthsAreYadesFormulas) {
  const BondValues v = yadeValues();
  for (bool csv : {false, true}) {  // from the formulas and from the bonds.csv columns: the same law
    YadePair p(csv);
    const BondLaw& law = p.sys.bondLaw(0);
    const double K[6] = {v.kn_N_per_m, v.ks_N_per_m, v.ks_N_per_m, v.ktw_Nm_per_rad, v.kr_Nm_per_rad, v.kr_Nm_per_rad};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(law.K[k], K[k], 1e-12 * K[k]) << "mode " << k << " csv " << csv;
    EXPECT_NEAR(law.sigma_max * law.A, v.normal_strength_N, 1e-12 * v.normal_strength_N);
    EXPECT_NEAR(law.tau_max * law.A, v.shear_strength_N, 1e-12 * v.shear_strength_N);
    EXPECT_NEAR(law.tan_phi, kTanPhi, 1e-15);
    EXPECT_EQ(law.nw, 0);
  }
}

TEST(YadeBond, NormalForceIsKnTimesTheStretch) {
  const double kn = yadeValues().kn_N_per_m;
  for (double d : {1e-4 * kR1, -2e-4 * kR1}) {  // tension and compression
    YadePair p(true);
    p.x(1) += d * p.n;
    p.eval();
    EXPECT_LT(rel(p.force(1), -kn * d * p.n), 1e-10) << "Delta " << d;
    EXPECT_LT(rel(p.force(0), kn * d * p.n), 1e-10);
    EXPECT_LT(p.torque(0).norm() + p.torque(1).norm(), 1e-12 * kn * std::abs(d) * kR1);
  }
}

TEST(YadeBond, ShearFromTranslationAndRotationHasYadesLeverArms) {
  const double ks = yadeValues().ks_N_per_m, d = 1e-7 * kL0, th = 1e-5;  // d: the force turns by O(d / L0)
  {  // transverse translation of particle 2: u_s = (r1 + r2)/L0 delta (Yade's alpha at L = L0)
    YadePair p(true);
    p.x(1) += d * p.t;
    p.eval();
    const Vec6 f = p.sys.bondSpringForces(0, p.y.data());
    const double us = (kR1 + kR2) / kL0 * d;
    EXPECT_NEAR(std::hypot(f[1], f[2]), ks * us, 1e-6 * ks * us);
    // ibond's particle force: the conjugate ks u_s (r1 + r2)/L along -t (and +t on particle 1)
    const Vec3 F2 = -ks * us * (kR1 + kR2) / kL0 * p.t;
    EXPECT_LT(rel(p.force(1), F2), 1e-6);
    EXPECT_LT(rel(p.force(0), -F2), 1e-6);
    // torques of the shear force f_s = ks u_s at Yade's contact point: r1 n x (f_s t) on 1, (-r2 n) x (-f_s t) on 2
    EXPECT_LT(rel(p.torque(0), kR1 * p.n.cross(Vec3(ks * us * p.t))), 1e-6);
    EXPECT_LT(rel(p.torque(1), kR2 * p.n.cross(Vec3(ks * us * p.t))), 1e-6);
  }
  for (int q = 0; q < 2; ++q) {  // rotation of one particle about s: u_s = r_q theta (its own radius as lever arm)
    YadePair p(true);
    p.rotate(q, th * p.s);
    p.eval();
    const Vec6 f = p.sys.bondSpringForces(0, p.y.data());
    const double us = (q ? kR2 : kR1) * th;
    EXPECT_NEAR(std::hypot(f[1], f[2]), ks * us, 1e-6 * ks * us) << "particle " << q;
  }
}

TEST(YadeBond, BendingAndTwistMomentsUnderSmallRotations) {
  const BondValues v = yadeValues();
  const double th = 1e-5;
  {  // pure bending about s: theta2 = th, theta1 = -th r2 / r1, so the shear measure r1 theta1 + r2 theta2 = 0
    YadePair p(true);
    p.rotate(0, -th * kR2 / kR1 * p.s);
    p.rotate(1, th * p.s);
    p.eval();
    const Vec6 f = p.sys.bondSpringForces(0, p.y.data());
    const double rel_rot = th * (1 + kR2 / kR1);
    EXPECT_LT(std::hypot(f[1], f[2]), 1e-6 * v.ks_N_per_m * kR1 * th);
    EXPECT_NEAR(std::hypot(f[4], f[5]), v.kr_Nm_per_rad * rel_rot, 1e-6 * v.kr_Nm_per_rad * rel_rot);
    EXPECT_LT(rel(p.torque(1), -v.kr_Nm_per_rad * rel_rot * p.s), 1e-6);  // restoring
    EXPECT_LT(rel(p.torque(0), v.kr_Nm_per_rad * rel_rot * p.s), 1e-6);
    EXPECT_LT(p.force(0).norm() + p.force(1).norm(), 1e-6 * v.kr_Nm_per_rad * rel_rot / kR1);
  }
  {  // twist of particle 2 about n
    YadePair p(true);
    p.rotate(1, th * p.n);
    p.eval();
    EXPECT_LT(rel(p.torque(1), -v.ktw_Nm_per_rad * th * p.n), 1e-6);
    EXPECT_LT(rel(p.torque(0), v.ktw_Nm_per_rad * th * p.n), 1e-6);
  }
}

TEST(YadeBond, BreakageThresholdsIncludeTheFrictionTerm) {
  const BondValues v = yadeValues();
  const double kn = v.kn_N_per_m, ks = v.ks_N_per_m, Fn = v.normal_strength_N, Fs = v.shear_strength_N;
  for (double ratio : {0.99, 1.01}) {  // tension: g_t = 1 - f_n / F_n,max, sign change at f_n = F_n,max
    YadePair p(true);
    p.x(1) += ratio * Fn / kn * p.n;
    p.eval();
    EXPECT_NEAR(p.g[0], 1 - ratio, 1e-9);
    EXPECT_GT(p.g[1], 0.0);  // no shear: g_s = 1 - f_n tan(phi) / F_s,max = 1 - 0.57 ratio > 0
  }
  // shear at a compressive normal force Fc: the limit is F_s,max + Fc tan phi (larger than F_s,max), and in tension
  // F_s,max - f_n tan phi (smaller).
  for (double fn_over : {-0.5, 0.3}) {  // f_n / F_n,max: compression, tension
    for (double ratio : {0.99, 1.01}) {
      const double fn = fn_over * Fn, limit = Fs - fn * kTanPhi, us = ratio * limit / ks;
      YadePair p(true);
      // axis turned by phi with (r1 + r2) sin(phi) = us (the shear measure), length L0 + fn / kn (the stretch)
      const double sphi = us / (kR1 + kR2);
      p.x(1) = (kL0 + fn / kn) * (std::sqrt(1 - sphi * sphi) * p.n + sphi * p.t);
      p.eval();
      const Vec6 f = p.sys.bondSpringForces(0, p.y.data());
      const double expect_g = 1 - (std::hypot(f[1], f[2]) + f[0] * kTanPhi) / Fs;
      EXPECT_NEAR(f[0], fn, 1e-9 * Fn);
      EXPECT_NEAR(p.g[1], expect_g, 1e-12);
      EXPECT_NEAR(p.g[1], (1 - ratio) * limit / Fs, 1e-9) << "f_n/F_n,max " << fn_over << " ratio " << ratio;
      EXPECT_EQ(p.g[1] < 0, ratio > 1);
    }
  }
}

}  // namespace
}  // namespace ibond
