// The rolling-resistance law of models/rolling_resistance.hpp (Ai et al. 2011 type C on the Hertz–Mindlin
// contact), pure functions, analytic against central finite differences (relative error < 1e-6 of the largest
// entry of each checked block; 4th-order Richardson extrapolation of the central difference):
//  1. B_r = du_r/dq of the pair and wall rolling measures: columns x (plain FD) and theta (virtual world rotation
//     R(g) -> R(h e_k) R(g));
//  2. the loads Q = -(B_r^T f_r + 1/2 |e_r|^2 psi k_t' ddelta/dq) of the rolling spring equal -dU_r/dq of its
//     energy U_r = 1/2 psi k_t(delta(q)) |u_r(q) - w_r|^2 (a conservative moment), and dU_r/dw_r = -f_r;
//  3. the plastic rolling rate dw_r/dt (the internal state's rate): its AD derivatives with respect to q and w_r
//     against FD, on the flowing branch (x_r > a, the linear part of the ramp) and on the onset ramp (0 < x_r < a);
//  4. the kinematic content: rotating both spheres of a pair together (rigid rotation) leaves u_r unchanged
//     (objective), a common rotation about n (twist) gives du_r = 0 to first order, and counter-rotation by dtheta
//     about s gives du_r = R* (2 dtheta, 0) (the relative rotation theta_i - theta_j);
//  5. the stiffness and limit: M_r = R* |f_r| = k_t R*^2 theta_e, and the cone of the rolling law is
//     mu_r F_el / k_t (the moment limit mu_r R* F_n over k_r).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <tuple>
#include <vector>

#include "models/bond_kinematics.hpp"
#include "models/rolling_resistance.hpp"

namespace ibond {
namespace {

using Vec3d = Eigen::Vector3d;

/// Gibbs vector of R(h e_k) R(g).
Vec3d rotateWorld(const Vec3d& g, int k, double h) {
  const Eigen::Matrix3d R = gibbsRotation(std::tan(0.5 * h) * Vec3d::Unit(k)) * gibbsRotation(g);
  const Eigen::Quaterniond q(R);
  return q.vec() / q.w();
}

/// 4th-order central difference (Richardson) of a vector function of one step h.
Eigen::VectorXd richardson(const std::function<Eigen::VectorXd(double)>& f, double h) {
  const Eigen::VectorXd d1 = (f(h) - f(-h)) / (2 * h), d2 = (f(0.5 * h) - f(-0.5 * h)) / h;
  return (4 * d2 - d1) / 3;
}

double relErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300);
}

/// Worst relErr over blocks of `w` columns (columns of one unit: positions, rotations, states).
double blockErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const std::vector<int>& widths) {
  double worst = 0;
  int c = 0;
  for (int w : widths) {
    if (b.middleCols(c, w).cwiseAbs().maxCoeff() > 0) worst = std::max(worst, relErr(a.middleCols(c, w), b.middleCols(c, w)));
    else worst = std::max(worst, a.middleCols(c, w).cwiseAbs().maxCoeff());
    c += w;
  }
  return worst;
}

struct PairState {
  TangentialReference ref;
  double ri = 10e-6, rj = 7e-6;
  Vec3d xi, gi, xj, gj;
};

/// Two spheres overlapping by ~2 % of R*, rotated randomly (|g| ~ 0.1), references anchored at other rotations
/// (so that t_i != t_j and the n-dependence of u_r is exercised).
PairState randomPair(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  auto r3 = [&](double s) -> Vec3d { return Vec3d(u(rng), u(rng), u(rng)) * s; };
  PairState p;
  p.xi = r3(1e-6);
  p.xj = p.xi + (p.ri + p.rj - 0.02 * p.ri * p.rj / (p.ri + p.rj)) * Vec3d(0.3, -0.5, 0.8).normalized() + r3(1e-8);
  p.gi = r3(0.1), p.gj = r3(0.1);
  const Vec3d n = (p.xj - p.xi).normalized(), t0 = anyNormal(n), s0 = n.cross(t0);
  const Vec3d ai = r3(0.05), aj = r3(0.05);  // anchored at other orientations
  p.ref.ct_i = rotateByGibbs<double>(ai, t0), p.ref.cs_i = rotateByGibbs<double>(ai, s0);
  p.ref.ct_j = rotateByGibbs<double>(aj, t0), p.ref.cs_j = rotateByGibbs<double>(aj, s0);
  p.ref.ar = Eigen::Vector2d(u(rng), u(rng)) * 1e-8;
  return p;
}

constexpr double kTol = 1e-6;

TEST(RollingLaw, PairAndWallMeasuresMatchFiniteDifferences) {
  std::mt19937_64 rng(7);
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const PairState p = randomPair(rng);
    const double Rs = p.ri * p.rj / (p.ri + p.rj);
    const auto kin = pairRolling<double>(p.ref, Rs, p.xi, p.gi, p.xj, p.gj);
    Eigen::Matrix<double, 2, 12> fd;
    for (int b = 0; b < 4; ++b)
      for (int k = 0; k < 3; ++k) {
        const bool rot = b % 2 == 1;
        const double h = rot ? 1e-4 : 1e-9;
        fd.col(3 * b + k) = richardson(
            [&](double e) -> Eigen::VectorXd {
              Vec3d xi = p.xi, gi = p.gi, xj = p.xj, gj = p.gj;
              if (b == 0) xi[k] += e;
              if (b == 1) gi = rotateWorld(gi, k, e);
              if (b == 2) xj[k] += e;
              if (b == 3) gj = rotateWorld(gj, k, e);
              return pairRolling<double>(p.ref, Rs, xi, gi, xj, gj).u;
            },
            h);
      }
    const double ep = blockErr(kin.B, fd, {3, 3, 3, 3});
    worst = std::max(worst, ep);
    EXPECT_LT(ep, kTol) << "pair trial " << trial;
    EXPECT_GT(fd.leftCols<3>().cwiseAbs().maxCoeff(), 0.0) << "u_r depends on the centre line";
    // wall (pin face nz = +1 and plate nz = -1)
    for (double nz : {1.0, -1.0}) {
      const auto wk = wallRolling<double>(p.ref, p.ri, nz, p.gi);
      Eigen::Matrix<double, 2, 6> wfd = Eigen::Matrix<double, 2, 6>::Zero();
      for (int k = 0; k < 3; ++k)
        wfd.col(3 + k) = richardson(
            [&](double e) -> Eigen::VectorXd { return wallRolling<double>(p.ref, p.ri, nz, rotateWorld(p.gi, k, e)).u; },
            1e-4);
      EXPECT_EQ(wk.B.leftCols<3>().cwiseAbs().maxCoeff(), 0.0);
      EXPECT_LT(relErr(wk.B, wfd), kTol) << "wall trial " << trial;
      worst = std::max(worst, relErr(wk.B, wfd));
    }
  }
  std::cout << "[ rolling law ] B_r vs FD: worst relative error " << worst << "\n";
}

/// A wall-contact law (5 GPa spheres on steel), overlap delta.
MindlinLaw wallLaw(double r, double mu_r) {
  const double Es = effectiveModulus(5e9, 0.25, 200e9, 0.3), Gs = effectiveShearModulus(5e9, 0.25, 200e9, 0.3);
  const double m = 3000 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const MindlinLaw t{Gs, 0.3, 1e8, Es, r, m, 0.4};
  return rollingLaw(t, mu_r, rollingInertia(0.4 * m * r * r, m, r, 0, 0, 0));
}

TEST(RollingLaw, LoadsAreMinusTheEnergyGradientAndTheRateJacobianMatchesFiniteDifferences) {
  const double r = 10e-6;
  const MindlinLaw law = wallLaw(r, 0.2);
  EXPECT_NEAR(law.mstar, 1.4 * 3000 * 4.0 / 3.0 * std::numbers::pi * r * r * r, 1e-12 * law.mstar) << "m_r = (I + m r^2) / r^2";
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_Q = 0, worst_rate = 0;
  int flowing = 0, ramp = 0;
  for (int trial = 0; trial < 40; ++trial) {
    TangentialReference ref;
    const Vec3d g(u(rng) * 0.1, u(rng) * 0.1, u(rng) * 0.1);
    const double delta = 0.02 * r * (1 + 0.5 * u(rng));
    // q = (x, theta); the plate contact (nz = -1, the plate above) at z_p: delta = (z + r) - z_p, centre z = 0
    const double zp = r - delta;
    const auto kin0 = wallRolling<double>(ref, law.Rstar, -1.0, g);
    // w_r so that e_r = u_r - w_r has a chosen excess over the cone: flowing (x > a), on the ramp (0 < x < a), or
    // inside (stick)
    const auto [x0, cone] = mindlinSlipExcess<double>(law, delta, 1.0, Eigen::Vector2d(1e-30, 0));
    (void)x0;
    const double a = kSlipOnsetWidth * cone;
    const int branch = trial % 3;
    const double target = branch == 0 ? 5 * a : branch == 1 ? 0.5 * a : -0.5 * cone;  // the excess x_r
    double emag = cone + target;
    for (int it = 0; it < 20; ++it)  // x(|e|) = |e| - mu_r (F_el + 1/2 k_t' |e|^2) / k_t, slope ~1
      emag += target - mindlinSlipExcess<double>(law, delta, 1.0, Eigen::Vector2d(emag, 0)).first;
    const double phi = std::numbers::pi * u(rng);
    const Eigen::Vector2d w = kin0.u - emag * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    using A = AD<8>;
    auto evalAD = [&](const Vec3d& x, const Vec3d& gg, const Eigen::Vector2d& ww) {
      const V3<A> xa = seed<8>(x, 0), ga = seed<8>(gg, 3);
      const V2<A> wa(A(ww[0], 8, 6), A(ww[1], 8, 7));
      const A d = (xa.z() + r) - A(zp);
      const auto k = wallRolling<A>(ref, law.Rstar, -1.0, ga);
      const V2<A> e = k.u - wa;
      const auto [xs, cs] = mindlinSlipExcess<A>(law, d, A(1.0), e);
      const V2<A> rate = mindlinSlipRate<A>(law, e, xs, cs);
      const V2<A> f = mindlinForce<A>(law, d, A(1.0), e, nullptr);
      Eigen::Matrix<A, 6, 1> dd, dp;
      dd.setZero(), dp.setZero();
      dd[2] = A(1.0);
      const Eigen::Matrix<A, 6, 1> Q = mindlinLoads<A, 6>(law, k, f, e, d, A(1.0), dd, dp);
      return std::make_tuple(Q, rate, f, xs);
    };
    auto energy = [&](const Vec3d& x, const Vec3d& gg, const Eigen::Vector2d& ww) {
      const double d = (x.z() + r) - zp;
      const auto k = wallRolling<double>(ref, law.Rstar, -1.0, gg);
      return mindlinEnergy(law, d, 1.0, k.u - ww);
    };
    const Vec3d x0v(0, 0, 0);
    const auto [Q, rate, f, xs] = evalAD(x0v, g, w);
    if (branch == 0) {
      EXPECT_GT(xs.value(), a);
      ++flowing;
    } else if (branch == 1) {
      EXPECT_TRUE(xs.value() > 0 && xs.value() < a);
      ++ramp;
    } else {
      EXPECT_LT(xs.value(), 0.0);
    }
    // loads vs -grad U (q: 3 positions, 3 virtual rotations) and dU/dw_r = -f_r
    Eigen::VectorXd Qv(8), gradU(8);
    for (int c = 0; c < 6; ++c) Qv[c] = Q[c].value();
    Qv[6] = f[0].value(), Qv[7] = f[1].value();
    for (int c = 0; c < 8; ++c) {
      const double h = c < 3 ? 1e-3 * delta : c < 6 ? 1e-4 : 1e-3 * cone;
      gradU[c] = -richardson(
          [&](double e) -> Eigen::VectorXd {
            Vec3d x = x0v, gg = g;
            Eigen::Vector2d ww = w;
            if (c < 3) x[c] += e;
            else if (c < 6) gg = rotateWorld(g, c - 3, e);
            else ww[c - 6] += e;
            return Eigen::VectorXd::Constant(1, energy(x, gg, ww));
          },
          h)[0];
    }
    // (w entries: -dU/dw_r = +f_r)
    const double eq = blockErr(Qv.transpose(), gradU.transpose(), {3, 3, 2});
    worst_Q = std::max(worst_Q, eq);
    EXPECT_LT(eq, kTol) << "trial " << trial << " branch " << branch;
    // rate derivatives: AD (with the Gibbs seeds) vs FD in (x, g, w)
    if (branch == 2) {
      EXPECT_EQ(rate[0].value(), 0.0);
      EXPECT_EQ(rate[1].value(), 0.0);
      continue;
    }
    Eigen::Matrix<double, 2, 8> Jad, Jfd;
    for (int l = 0; l < 2; ++l) Jad.row(l) = rate[l].derivatives().transpose();
    for (int c = 0; c < 8; ++c) {
      const double h = c < 3 ? 1e-4 * delta : c < 6 ? 1e-6 : 1e-4 * a;
      Jfd.col(c) = richardson(
          [&](double e) -> Eigen::VectorXd {
            Vec3d x = x0v, gg = g;
            Eigen::Vector2d ww = w;
            if (c < 3) x[c] += e;
            else if (c < 6) gg[c - 3] += e;  // AD seeds g itself
            else ww[c - 6] += e;
            const auto rr = std::get<1>(evalAD(x, gg, ww));
            return Eigen::Vector2d(rr[0].value(), rr[1].value());
          },
          h);
    }
    const double er = blockErr(Jad, Jfd, {3, 3, 2});
    worst_rate = std::max(worst_rate, er);
    EXPECT_LT(er, kTol) << "trial " << trial << " branch " << branch;
  }
  EXPECT_GT(flowing, 0);
  EXPECT_GT(ramp, 0);
  std::cout << "[ rolling law ] loads vs -grad U worst " << worst_Q << "; plastic rolling rate Jacobian worst "
            << worst_rate << "\n";
}

TEST(RollingLaw, MeasureIsObjectiveAndMeasuresTheRelativeRollingRotation) {
  std::mt19937_64 rng(3);
  const PairState p = randomPair(rng);
  const double Rs = p.ri * p.rj / (p.ri + p.rj);
  const auto base = pairRolling<double>(p.ref, Rs, p.xi, p.gi, p.xj, p.gj);
  // rigid rotation of the pair about the origin by 0.7 rad about an oblique axis
  const Vec3d G = std::tan(0.35) * Vec3d(1, 2, -0.5).normalized();
  auto compose = [&](const Vec3d& g) {
    const Eigen::Quaterniond q(gibbsRotation(G) * gibbsRotation(g));
    return Vec3d(q.vec() / q.w());
  };
  const auto rigid = pairRolling<double>(p.ref, Rs, rotateByGibbs<double>(G, p.xi), compose(p.gi),
                                         rotateByGibbs<double>(G, p.xj), compose(p.gj));
  EXPECT_NEAR((rigid.u - base.u).norm(), 0.0, 1e-12 * Rs) << "objective";
  // first-order content at a fresh anchoring (t_i = t_j normal to n, g = 0)
  TangentialReference ref;
  const Vec3d n = (p.xj - p.xi).normalized();
  ref.ct_i = ref.ct_j = anyNormal(n);
  ref.cs_i = ref.cs_j = n.cross(ref.ct_i);
  const Vec3d z = Vec3d::Zero();
  const double h = 1e-6;
  const auto twist = pairRolling<double>(ref, Rs, p.xi, Vec3d(std::tan(h / 2) * n), p.xj, Vec3d(std::tan(h / 2) * n));
  EXPECT_LT(twist.u.norm(), 1e-9 * Rs * h) << "a common twist about n is not rolling";
  const Vec3d s = ref.cs_i;
  const auto counter = pairRolling<double>(ref, Rs, p.xi, Vec3d(std::tan(h / 2) * s), p.xj, Vec3d(-std::tan(h / 2) * s));
  EXPECT_NEAR(counter.u[0], 2 * Rs * h, 1e-6 * Rs * h);
  EXPECT_NEAR(counter.u[1], 0.0, 1e-6 * Rs * h);
  const auto same = pairRolling<double>(ref, Rs, p.xi, Vec3d(std::tan(h / 2) * s), p.xj, Vec3d(std::tan(h / 2) * s));
  EXPECT_LT(same.u.norm(), 1e-6 * Rs * h) << "equal rotations of both spheres are no relative rolling";
  (void)z;
}

TEST(RollingLaw, StiffnessAndMomentLimitAreThoseOfTypeC) {
  const double r = 10e-6, mu_r = 0.15;
  const MindlinLaw law = wallLaw(r, mu_r);
  const double delta = 0.01 * r, kt = mindlinStiffness(law, delta);
  // moment of an elastic rolling angle theta_e: M = R* psi k_t e_r with e_r = R* theta_e -> k_r = k_t R*^2
  const double theta = 1e-5;
  const Eigen::Vector2d e(r * theta, 0);
  const Eigen::Vector2d f = mindlinForce<double>(law, delta, 1.0, e, nullptr);
  EXPECT_NEAR(r * f.norm() / theta, kt * r * r, 1e-12 * kt * r * r);
  // cone: psi k_t c = mu_r F_el, i.e. the limit moment mu_r R* F_el at the rolling angle c / R*
  const auto [x, c] = mindlinSlipExcess<double>(law, delta, 1.0, e);
  const double Fel = 4.0 / 3.0 * law.Estar * std::sqrt(r) * std::pow(delta, 1.5);
  EXPECT_NEAR(kt * r * r * (c / r), mu_r * r * Fel, 1e-12 * mu_r * r * Fel);
  EXPECT_NEAR(x, e.norm() - mu_r * (Fel + 0.5 * mindlinStiffnessSlope(law, delta) * e.squaredNorm()) / kt,
              1e-12 * c);
}

}  // namespace
}  // namespace ibond
