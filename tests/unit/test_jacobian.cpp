// Analytic Jacobians vs central finite differences (acceptance item: "for each bond and contact model and for the
// assembled system, analytic vs central finite differences at random states, relative error < 1e-6, entries above a
// noise floor").
//
// Levels:
//   * bond law: AD Jacobian of the loads Q = bondLoads(bondKinematics<AD<12>>, springForces) w.r.t. (x_i, g_i, x_j, g_j)
//     exactly as System::jacobian forms it, vs FD of the double version; the virtual-work matrix B vs FD of u under
//     world-frame virtual rotations (Gibbs composition, itself verified first); Q = -dE/dq for E = 1/2 sum K (u-w)^2;
//     du/dg (AD, used by the Maxwell rows) vs FD and vs B: du/dg 1/2 W(g) = B_theta.
//   * Hertz law: hertzNormalForce (zeta > 0) in delta and rate; pinContact (face, rim, side) and plateContact
//     geometry and wall-force derivatives vs FD.
//   * assembled System: CSC values of jacobian() vs FD of rhs() for every column, on random small lattice agglomerates
//     with active pin (face + rim), plate and sphere–sphere (broken bond) contacts (hertz_mindlin: also with
//     rolling resistance, its plastic rolling states holding and rolling); both modes, every bond model
//     (maxwell, elastic, zener, elastic_plastic, kelvin_voigt, burgers, yade_cohfrict), freeze_internal, prescribed particles, external loads. FD entries
//     outside the pattern must be below the floor. elastic_plastic: the rhs has kinks at |e_g| = e_y,g (yield), so
//     the random state places every mode group's |e_g| either in [0.3, 0.8] e_y (elastic) or in [1.2, 2.5] e_y
//     (flowing), at least 0.2 e_y from its kink; the FD steps move e by <= 1e-3 r (positions), ~1e-3 rad (Gibbs) and
//     1e-4 r / 1e-4 rad (w: the rates are nonlinear in w there, so the w step is 1e-4 instead of 1e-2; truncation
//     (h / |e|)^4 <= 1e-10), well inside that margin.
//
// Error measure (all levels). Columns are scaled by a physical scale sigma_k of their state component (m: the particle
// radius r or L0; rad: 1; m/s: r / t_c; rad/s: 1 / t_c with t_c = System::explicitCriticalStep(); Maxwell w: r, 1), so
// that J_rk sigma_k is "the change of f_r for a typical change of y_k" and entries of one row are comparable. Rows are
// grouped in blocks of three (one vector quantity: F, T, dx/dt, dg/dt, dv/dt, domega/dt, w_{n,s} or w_{t,b} of one
// particle / bond). With M_b the largest |J sigma| of a row block (analytic or FD), the noise floor is
//   floor_b = kFloor * M_b,   kFloor = 1e-6,
// and an entry in the pattern passes when |J_ad - J_fd| sigma_k <= 1e-6 * max(|J_fd| sigma_k, floor_b), i.e. relative
// error 1e-6 above the floor and absolute error 1e-12 M_b below it; an entry outside the pattern passes when
// |J_fd| sigma_k <= floor_b. Why 1e-6 (not e.g. 1e-8): a double-precision FD cannot resolve less. Every evaluation
// carries roundoff ~eps |terms| — e.g. the normal stretch u_n = L - L0 (and the Maxwell rows w_n' = (u_n - w_n) / tau)
// ~eps L, the unit normal of a contact ~eps — so every FD entry of such a row has noise ~eps L / h, measured up to
// ~4e-13 M_b at the steps below (printed as "noise"; smaller steps raise it, larger ones are limited by the contact
// curvature, h <= 0.033 delta). An entry below ~1e6 x noise cannot be checked to 1e-6 relative: in sweeps over 100x
// more random states than below, floors of 1e-7 / 1e-8 failed on such entries (error measure up to 4e-6 / 4e-5, on
// entries of ~1e-8 M_b; all larger entries agree to < 1e-6), while kFloor = 1e-6 passed with a margin of 2.7 (pin
// geometry) to 4 (assembled). So the floor is 1e-6 and entries below it are checked to 1e-12 M_b absolute.
// FD derivatives are Richardson-extrapolated central differences D = (4 D(h/2) - D(h)) / 3 (truncation O(h^4)), steps
// h = c_k sigma_k chosen per component (see fdStep) so that truncation and roundoff both stay well below 1e-6.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/clump.hpp"
#include "models/bond_kinematics.hpp"
#include "models/hertz_contact.hpp"
#include "models/bond_law.hpp"
#include "models/registry.hpp"
#include "models/rotation.hpp"
#include "models/yade_bond.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kRelTol = 1e-6;
constexpr double kSlipTime = 1e-8;  ///< slip_time_s of the hertz_mindlin default
constexpr double kFloor = 1e-6;  // noise floor / row-block max (see the header comment)

// ------------------------------------------------------------------------------------------------ helpers

double uni(std::mt19937_64& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
Vec3 uni3(std::mt19937_64& rng, double a) { return Vec3(uni(rng, -a, a), uni(rng, -a, a), uni(rng, -a, a)); }
Vec3 randUnit(std::mt19937_64& rng) {
  Vec3 v;
  do v = uni3(rng, 1.0);
  while (v.norm() < 0.1 || v.norm() > 1.0);
  return v.normalized();
}

/// Gibbs vector of the rotation by |theta| about theta / |theta|.
Vec3 gibbsOfRotationVector(const Vec3& theta) {
  const double a = theta.norm();
  return a == 0 ? Vec3::Zero() : Vec3(std::tan(a / 2) * theta / a);
}
/// Gibbs vector g with R(g) = R(g1) R(g2) (quaternion product of (1, g1) and (1, g2)).
Vec3 composeGibbs(const Vec3& g1, const Vec3& g2) { return (g1 + g2 + g1.cross(g2)) / (1 - g1.dot(g2)); }

/// Richardson-extrapolated central difference of a vector function along a scalar parameter: f(s) for s = +-h, +-h/2.
VectorXd richardson(const std::function<VectorXd(double)>& f, double h) {
  const VectorXd d1 = (f(h) - f(-h)) / (2 * h);
  const VectorXd d2 = (f(h / 2) - f(-h / 2)) / h;
  return (4 * d2 - d1) / 3;
}

/// Result of a scaled comparison (see the header comment).
struct Comparison {
  double worst = 0;           ///< max of |J_ad - J_fd| s / max(|J_fd| s, floor): must be <= kRelTol
  double worst_rel = 0;       ///< max plain relative error |J_ad - J_fd| / |J_fd| over entries above the floor
  double worst_outside = 0;   ///< max of |J_fd| s / floor outside the pattern: must be <= 1
  double noise = 0;           ///< max |J_ad - J_fd| s / M_b over entries with |J_fd| s < 1e-5 M_b (FD noise level)
  int checked = 0, above_floor = 0, outside_checked = 0;
  std::string where;          ///< location of `worst`
  std::string where_outside;
};

/// Compares analytic Ja with numerical Jn (same shape). colScale: sigma per column; rowBlock: block id per row;
/// inPattern (optional): which entries the analytic Jacobian may fill (others must be ~0 in Jn).
Comparison compareScaled(const MatrixXd& Ja, const MatrixXd& Jn, const VectorXd& colScale,
                         const std::vector<int>& rowBlock, double floorRatio = kFloor,
                         const std::vector<std::vector<char>>* inPattern = nullptr,
                         const std::vector<std::string>* rowNames = nullptr) {
  const int nb = *std::max_element(rowBlock.begin(), rowBlock.end()) + 1;
  std::vector<double> M(nb, 0.0);
  for (int r = 0; r < Ja.rows(); ++r)
    for (int c = 0; c < Ja.cols(); ++c)
      M[rowBlock[r]] = std::max({M[rowBlock[r]], std::abs(Ja(r, c)) * colScale[c], std::abs(Jn(r, c)) * colScale[c]});
  Comparison out;
  for (int r = 0; r < Ja.rows(); ++r)
    for (int c = 0; c < Ja.cols(); ++c) {
      const double floor = floorRatio * M[rowBlock[r]];
      const double a = Ja(r, c) * colScale[c], n = Jn(r, c) * colScale[c];
      auto name = [&] {
        std::ostringstream s;
        s << "(row " << r << (rowNames ? " " + (*rowNames)[r] : "") << ", col " << c << "): analytic " << Ja(r, c)
          << ", FD " << Jn(r, c) << ", scaled block max " << M[rowBlock[r]];
        return s.str();
      };
      if (inPattern && !(*inPattern)[r][c]) {
        ++out.outside_checked;
        EXPECT_EQ(Ja(r, c), 0.0) << "analytic entry outside the pattern " << name();
        const double m = floor > 0 ? std::abs(n) / floor : (n == 0 ? 0.0 : HUGE_VAL);
        if (m > out.worst_outside) out.worst_outside = m, out.where_outside = name();
        continue;
      }
      ++out.checked;
      const double den = std::max(std::abs(n), floor);
      const double m = den > 0 ? std::abs(a - n) / den : (a == n ? 0.0 : HUGE_VAL);
      if (m > out.worst) out.worst = m, out.where = name();
      if (M[rowBlock[r]] > 0 && std::abs(n) < 1e-5 * M[rowBlock[r]])
        out.noise = std::max(out.noise, std::abs(a - n) / M[rowBlock[r]]);
      if (std::abs(n) > floor && floor > 0) {
        ++out.above_floor;
        out.worst_rel = std::max(out.worst_rel, std::abs(a - n) / std::abs(n));
      }
    }
  return out;
}

void expectPass(const Comparison& c, const std::string& what, double& reportMax, bool verbose = true) {
  EXPECT_LE(c.worst, kRelTol) << what << ": worst entry " << c.where;
  EXPECT_LE(c.worst_outside, 1.0) << what << ": FD derivative outside the pattern " << c.where_outside;
  EXPECT_GT(c.above_floor, 0) << what << ": nothing checked above the floor";
  reportMax = std::max(reportMax, c.worst);
  if (!verbose) return;
  std::cout << "[ jacobian ] " << what << ": " << c.checked << " entries (" << c.above_floor
            << " above floor), max relative error " << c.worst_rel << ", max error measure " << c.worst;
  if (c.outside_checked) std::cout << ", " << c.outside_checked << " outside pattern, max |FD|/floor " << c.worst_outside;
  std::cout << ", noise " << c.noise;
  std::cout << "\n";
}

ModelParams bondParams(const std::string& model, std::map<std::string, double> v) {
  return resolveModelParams(*findModel("bond", model), v, "test_jacobian");
}
ModelParams hertzParams(double zeta) {
  return resolveModelParams(*findModel("contact", "hertz"), {{"damping_ratio", zeta}}, "test_jacobian");
}

TEST(JacobianComparator, DetectsErrorsAboveAndBelowTheFloor) {
  // The measure must fail on a 2e-6 relative error of an entry above the floor, on an absolute error of 2e-12 M_b of a
  // tiny entry, and on an FD derivative outside the pattern; it must pass 1e-12 M_b below the floor.
  MatrixXd Jn(3, 3);
  Jn << 1.0, 1e-3, 1e-9, 0.5, 0.0, 0.0, 0.2, 1e-7, 0.0;
  const VectorXd s = VectorXd::Ones(3);
  const std::vector<int> blocks = {0, 0, 0};
  EXPECT_EQ(compareScaled(Jn, Jn, s, blocks).worst, 0.0);
  MatrixXd Ja = Jn;
  Ja(0, 1) *= 1 + 2e-6;
  EXPECT_GT(compareScaled(Ja, Jn, s, blocks).worst, kRelTol);
  Ja = Jn;
  Ja(0, 2) += 0.5e-12;  // below the floor (1e-6 M_b), within 1e-12 M_b
  EXPECT_LE(compareScaled(Ja, Jn, s, blocks).worst, kRelTol);
  Ja(0, 2) += 1.5e-12;
  EXPECT_GT(compareScaled(Ja, Jn, s, blocks).worst, kRelTol);
  std::vector<std::vector<char>> in(3, std::vector<char>(3, 1));
  in[2][2] = 0;
  MatrixXd Jo = Jn;
  Jo(2, 2) = 2e-6;  // FD derivative outside the pattern, above the floor
  EXPECT_GT(compareScaled(Jn, Jo, s, blocks, kFloor, &in).worst_outside, 1.0);
  Jo(2, 2) = 0.5e-6;  // below the floor
  EXPECT_LE(compareScaled(Jn, Jo, s, blocks, kFloor, &in).worst_outside, 1.0);
}

// ------------------------------------------------------------------------------------------------ rotations

TEST(JacobianRotation, GibbsCompositionMatchesMatrixProduct) {
  std::mt19937_64 rng(11);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 g1 = randUnit(rng) * uni(rng, 0, 1.5), g2 = randUnit(rng) * uni(rng, 0, 1.5);
    if (std::abs(1 - g1.dot(g2)) < 0.1) continue;  // composite near 180 deg
    const Mat3 R = gibbsRotation(g1) * gibbsRotation(g2);
    worst = std::max(worst, (gibbsRotation(composeGibbs(g1, g2)) - R).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-13);
  // The other sign of the cross product, (g1 + g2 - g1 x g2) / (1 - g1.g2), is R(g2) R(g1): it must NOT match.
  const Vec3 g1(0.3, -0.1, 0.2), g2(-0.2, 0.4, 0.1);
  const Vec3 wrong = (g1 + g2 - g1.cross(g2)) / (1 - g1.dot(g2));
  EXPECT_GT((gibbsRotation(wrong) - gibbsRotation(g1) * gibbsRotation(g2)).norm(), 1e-3);
  // Gibbs vector of a rotation vector: rotation by |theta| about theta.
  const Vec3 th(0.4, -0.7, 0.2);
  const Eigen::AngleAxisd aa(th.norm(), th.normalized());
  EXPECT_LT((gibbsRotation(gibbsOfRotationVector(th)) - aa.toRotationMatrix()).norm(), 1e-14);
}

// ------------------------------------------------------------------------------------------------ bond law

struct BondCase {
  BondReference ref;
  BondLaw law;
  Vec3 xi, gi, xj, gj;
  VecW w;  // the first law.nw entries; zero beyond
  Vec12 V;
};

/// Random two-particle bond: L0 ~ 5e-6 m, random axis, positions perturbed by ~1e-3 L0, Gibbs vectors of norm up to
/// gmax (or ~gmax when `large`), optionally "rebased" references (body vectors of i and j rotated apart).
BondCase randomBond(std::mt19937_64& rng, double gmax, bool large, bool rebased, const ModelParams& p) {
  BondCase c;
  const double r = 2.5e-6, L0 = 5e-6 * uni(rng, 0.8, 1.2);
  const Vec3 n0 = randUnit(rng), t0 = anyNormal(n0);
  c.ref.L0 = L0;
  c.ref.cn_i = c.ref.cn_j = n0;
  c.ref.ct_i = c.ref.ct_j = t0;
  if (rebased) {
    const Vec3 a = randUnit(rng) * uni(rng, 0, 0.5), b = randUnit(rng) * uni(rng, 0, 0.5);
    c.ref.cn_i = rotateByGibbs<double>(a, n0), c.ref.ct_i = rotateByGibbs<double>(a, t0);
    c.ref.cn_j = rotateByGibbs<double>(b, n0), c.ref.ct_j = rotateByGibbs<double>(b, t0);
  }
  c.xi = uni3(rng, L0);
  c.xj = c.xi + L0 * n0 + uni3(rng, 1e-3 * L0);
  auto g = [&]() -> Vec3 { return randUnit(rng) * (large ? gmax * uni(rng, 0.9, 1.1) : uni(rng, 0.0, gmax)); };
  c.gi = g(), c.gj = g();
  const double m = 3000 * 4.0 / 3.0 * std::numbers::pi * r * r * r, I = 0.4 * m * r * r;
  c.law = makeBondLaw(p, 0.5 * r, L0, m / 2, I / 2);
  const double tc = std::sqrt(m / c.law.K[0]);
  c.w.setZero();
  for (int k = 0; k < c.law.nw; ++k) c.w[k] = 1e-3 * uni(rng, -1, 1) * (k % 6 < 3 ? L0 : 1.0);
  c.V << uni3(rng, 1e-3 * L0 / tc), uni3(rng, 1e-3 / tc), uni3(rng, 1e-3 * L0 / tc), uni3(rng, 1e-3 / tc);
  return c;
}

Vec12 loadsDouble(const BondCase& c, const Vec3& xi, const Vec3& gi, const Vec3& xj, const Vec3& gj) {
  const auto kin = bondKinematics<double>(c.ref, xi, gi, xj, gj);
  return bondLoads<double>(c.law, kin, elasticForces<double>(c.law, kin.u, c.w), &c.V);
}

/// State vector q = (x_i, g_i, x_j, g_j) perturbed by s in component k.
std::array<Vec3, 4> perturbed(const BondCase& c, int k, double s) {
  std::array<Vec3, 4> q{c.xi, c.gi, c.xj, c.gj};
  q[k / 3][k % 3] += s;
  return q;
}

/// State perturbed by a virtual displacement (k = 0..2, 6..8) or a world-frame virtual rotation (k = 3..5, 9..11) s.
std::array<Vec3, 4> virtualPerturbed(const BondCase& c, int k, double s) {
  std::array<Vec3, 4> q{c.xi, c.gi, c.xj, c.gj};
  if ((k / 3) % 2 == 0) {
    q[k / 3][k % 3] += s;
  } else {
    Vec3 th = Vec3::Zero();
    th[k % 3] = s;
    q[k / 3] = composeGibbs(gibbsOfRotationVector(th), q[k / 3]);  // R(g') = R(dtheta) R(g)
  }
  return q;
}

const std::vector<int> kBlocks12 = {0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3};
const std::vector<int> kBlocks6 = {0, 0, 0, 1, 1, 1};

VectorXd colScale12(double L0) {
  VectorXd s(12);
  s << L0, L0, L0, 1, 1, 1, L0, L0, L0, 1, 1, 1;
  return s;
}

struct BondLevelMax {
  double loads = 0, B = 0, energy = 0, dudg = 0, dudg_vs_B = 0;
};

void checkBondCase(const BondCase& c, const std::string& what, BondLevelMax& mx) {
  const double L0 = c.ref.L0;
  const VectorXd s = colScale12(L0);
  // FD steps relative to sigma: 1e-3 for positions (u is smooth on the scale L0), 5e-4 for g / virtual rotations.
  VectorXd step(12);
  step << 1e-3, 1e-3, 1e-3, 5e-4, 5e-4, 5e-4, 1e-3, 1e-3, 1e-3, 5e-4, 5e-4, 5e-4;
  // Analytic: exactly as System::jacobian.
  const auto kin = bondKinematics<AD<12>>(c.ref, seed<12>(c.xi, 0), seed<12>(c.gi, 3), seed<12>(c.xj, 6),
                                          seed<12>(c.gj, 9));
  const auto fel = elasticForces<AD<12>>(c.law, kin.u, c.w);
  const auto Q = bondLoads<AD<12>>(c.law, kin, fel, &c.V);
  MatrixXd dQ(12, 12), du(6, 12), B(6, 12);
  for (int r = 0; r < 12; ++r) dQ.row(r) = Q[r].derivatives().transpose();
  for (int r = 0; r < 6; ++r) {
    du.row(r) = kin.u[r].derivatives().transpose();
    for (int k = 0; k < 12; ++k) B(r, k) = kin.B(r, k).value();
  }
  // FD of the double loads and of u in the state components (x, g).
  MatrixXd dQn(12, 12), dun(6, 12), Bn(6, 12);
  VectorXd dEn(12);
  for (int k = 0; k < 12; ++k) {
    dQn.col(k) = richardson(
        [&](double h) -> VectorXd {
          const auto q = perturbed(c, k, h);
          return loadsDouble(c, q[0], q[1], q[2], q[3]);
        },
        step[k] * s[k]);
    dun.col(k) = richardson(
        [&](double h) -> VectorXd {
          const auto q = perturbed(c, k, h);
          return bondKinematics<double>(c.ref, q[0], q[1], q[2], q[3]).u;
        },
        step[k] * s[k]);
    // Virtual displacements / rotations: B = du/dq and the energy gradient.
    Bn.col(k) = richardson(
        [&](double h) -> VectorXd {
          const auto q = virtualPerturbed(c, k, h);
          return bondKinematics<double>(c.ref, q[0], q[1], q[2], q[3]).u;
        },
        step[k] * s[k]);
    dEn[k] = richardson(
        [&](double h) -> VectorXd {
          const auto q = virtualPerturbed(c, k, h);
          VectorXd e(1);
          e[0] = bondStoredEnergy(c.law, bondKinematics<double>(c.ref, q[0], q[1], q[2], q[3]).u, c.w);
          return e;
        },
        step[k] * s[k])[0];
  }
  Comparison cq = compareScaled(dQ, dQn, s, kBlocks12);
  expectPass(cq, what + " dQ/d(x,g)", mx.loads, false);
  expectPass(compareScaled(B, Bn, s, kBlocks6), what + " B vs du/d(x,theta)", mx.B, false);
  expectPass(compareScaled(du, dun, s, kBlocks6), what + " du/d(x,g)", mx.dudg, false);
  // Virtual work: the elastic loads are -dE/dq (no velocities).
  const auto kd = bondKinematics<double>(c.ref, c.xi, c.gi, c.xj, c.gj);
  const Vec12 Qel = bondLoads<double>(c.law, kd, elasticForces<double>(c.law, kd.u, c.w), nullptr);
  expectPass(compareScaled(Qel.transpose(), -dEn.transpose(), s, {0}), what + " Q = -dE/dq", mx.energy, false);
  // Gibbs chain rule: dtheta = 2 W(g)^-1 dg, so du/dg 1/2 W(g) = B_theta.
  MatrixXd Bchain = du;
  Bchain.middleCols<3>(3) = du.middleCols<3>(3) * 0.5 * gibbsRateMatrix(c.gi);
  Bchain.middleCols<3>(9) = du.middleCols<3>(9) * 0.5 * gibbsRateMatrix(c.gj);
  expectPass(compareScaled(Bchain, B, s, kBlocks6), what + " du/dg W/2 = B", mx.dudg_vs_B, false);
}

TEST(JacobianBondLaw, LoadsAndVirtualWorkMatrixMatchFiniteDifferences) {
  const ModelParams pm = bondParams("maxwell", {{"youngs_modulus_Pa", 2e9}, {"poisson_ratio", 0.3},
                                                {"viscosity_Pa_s", 1e3}, {"damping_ratio", 0.7}});
  std::mt19937_64 rng(2024);
  BondLevelMax mx;
  for (int trial = 0; trial < 24; ++trial) {
    const bool large = trial % 3 == 2, rebased = trial % 2 == 1;
    const BondCase c = randomBond(rng, large ? 0.8 : 0.3, large, rebased, pm);
    checkBondCase(c, "bond trial " + std::to_string(trial) + (large ? " |g|~0.8" : " |g|<=0.3") +
                         (rebased ? " rebased" : ""), mx);
  }
  std::cout << "[ jacobian ] bond law max error measures: dQ " << mx.loads << ", B " << mx.B << ", -dE/dq "
            << mx.energy << ", du/dg " << mx.dudg << ", chain " << mx.dudg_vs_B << "\n";
}

TEST(JacobianBondLaw, ElasticLawWithoutVelocities) {
  // Elastic law, w = 0, no dashpot (the quasi-static form).
  const ModelParams pe = bondParams("elastic", {{"youngs_modulus_Pa", 5e9}, {"damping_ratio", 0.0}});
  std::mt19937_64 rng(7);
  BondLevelMax mx;
  for (int trial = 0; trial < 8; ++trial) {
    BondCase c = randomBond(rng, 0.3, false, trial % 2 == 1, pe);
    c.w.setZero();
    c.V.setZero();
    EXPECT_EQ(c.law.invTau.norm(), 0.0);
    EXPECT_EQ(c.law.C.norm(), 0.0);
    checkBondCase(c, "elastic bond trial " + std::to_string(trial), mx);
  }
  std::cout << "[ jacobian ] elastic bond law max error measures: dQ " << mx.loads << ", B " << mx.B << ", -dE/dq "
            << mx.energy << ", du/dg " << mx.dudg << ", chain " << mx.dudg_vs_B << "\n";
}

TEST(JacobianBondLaw, YadeLawUnequalArmsDamped) {
  // yade_cohfrict (models/yade_bond.hpp): per-bond K = (kn, ks, ks, ktw, kr, kr) from Yade's formulas for unequal
  // radii, shear arms (r_i, r_j) instead of L0/2 (bond_kinematics.hpp), parallel dashpot; the loads, B and -dE/dq
  // against central differences as for the other laws.
  const ModelParams py = bondParams("yade_cohfrict", {{"youngs_modulus_Pa", 1e9}, {"damping_ratio", 0.3}});
  std::mt19937_64 rng(55);
  BondLevelMax mx;
  for (int trial = 0; trial < 16; ++trial) {
    const bool large = trial % 4 == 3, rebased = trial % 2 == 1;
    BondCase c = randomBond(rng, large ? 0.8 : 0.3, large, rebased, bondParams("elastic", {}));
    const double ri = 2.5e-6 * uni(rng, 0.8, 1.2), rj = 2.5e-6 * uni(rng, 0.8, 1.2);
    const double m = 3000 * 4.0 / 3.0 * std::numbers::pi * ri * ri * ri, I = 0.4 * m * ri * ri;
    c.law = makeYadeBondLaw(py, std::nullopt, ri, rj, 0.5 * std::min(ri, rj), c.ref.L0, m / 2, I / 2);
    setYadeShearArms(c.ref, ri, rj);
    c.w.setZero();
    ASSERT_EQ(c.law.nw, 0);
    ASSERT_GT(c.law.C.norm(), 0.0);
    checkBondCase(c, "yade bond trial " + std::to_string(trial), mx);
  }
  std::cout << "[ jacobian ] yade_cohfrict bond law max error measures: dQ " << mx.loads << ", B " << mx.B
            << ", -dE/dq " << mx.energy << ", du/dg " << mx.dudg << ", chain " << mx.dudg_vs_B << "\n";
}

TEST(JacobianBondLaw, ZenerLawLoadsAndEnergy) {
  // Zener: f = K_inf u + K (u - w); the loads must stay -dE/dq with E = 1/2 K_inf u^2 + 1/2 K (u - w)^2.
  const ModelParams pz = bondParams("zener", {{"youngs_modulus_Pa", 2e9}, {"poisson_ratio", 0.3}, {"viscosity_Pa_s", 1e3},
                                              {"damping_ratio", 0.7}, {"relaxed_modulus_ratio", 0.4}});
  std::mt19937_64 rng(99);
  BondLevelMax mx;
  for (int trial = 0; trial < 8; ++trial) {
    const BondCase c = randomBond(rng, 0.3, false, trial % 2 == 1, pz);
    ASSERT_GT(c.law.Kinf.minCoeff(), 0.0);
    checkBondCase(c, "zener bond trial " + std::to_string(trial), mx);
  }
  std::cout << "[ jacobian ] zener bond law max error measures: dQ " << mx.loads << ", -dE/dq " << mx.energy << "\n";
}

TEST(JacobianBondLaw, KelvinVoigtAndBurgersLoadsAndEnergy) {
  // f = r_g K (u - w) (kelvin_voigt), f = K (u - w1 - w2) (burgers): the loads must stay -dE/dq with the stored
  // energies of their headers.
  const ModelParams pk = bondParams("kelvin_voigt", {{"youngs_modulus_Pa", 2e9}, {"poisson_ratio", 0.3},
                                                     {"viscosity_Pa_s", 1e3}, {"damping_ratio", 0.7},
                                                     {"instantaneous_stiffness_ratio", 30}});
  const ModelParams pb = bondParams("burgers", {{"youngs_modulus_Pa", 2e9}, {"poisson_ratio", 0.3}, {"viscosity_Pa_s", 1e3},
                                                {"damping_ratio", 0.7}, {"kelvin_modulus_ratio", 0.6},
                                                {"kelvin_viscosity_Pa_s", 2e2}});
  std::mt19937_64 rng(31);
  for (const ModelParams* p : {&pk, &pb}) {
    BondLevelMax mx;
    for (int trial = 0; trial < 8; ++trial) {
      const BondCase c = randomBond(rng, 0.3, false, trial % 2 == 1, *p);
      ASSERT_EQ(c.law.nw, p == &pb ? 12 : 6);
      ASSERT_GT(c.law.K2.minCoeff(), 0.0);
      // the inertial dashpot: c_k = 2 zeta sqrt(m_eff K_inst) with K_inst = r_g K (kelvin_voigt), K1 (burgers)
      const double r = 2.5e-6, m = 3000 * 4.0 / 3.0 * std::numbers::pi * r * r * r, I = 0.4 * m * r * r;
      for (int k = 0; k < 6; ++k) {
        const double Kinst = p == &pk ? 30 * c.law.K[k] : c.law.K[k];
        EXPECT_NEAR(c.law.C[k], 2 * 0.7 * std::sqrt((k < 3 ? m / 2 : I / 2) * Kinst), 1e-12 * c.law.C[k]) << k;
      }
      checkBondCase(c, p->model + " bond trial " + std::to_string(trial), mx);
    }
    std::cout << "[ jacobian ] " << p->model << " bond law max error measures: dQ " << mx.loads << ", -dE/dq "
              << mx.energy << "\n";
  }
}

/// Internal rates of every bond model with internal variables: d(dw/dt)/du and d(dw/dt)/dw (internalRateJacobian)
/// vs FD of internalRates, FD entries of d(dw/dt)/dw off its diagonal and internalCouplings must vanish (the System's
/// pattern), and the dissipation is the energy the rates take out of the springs: internalDissipation =
/// -dE/dw . dw/dt (dE/dw by FD), since dE/dt = f du/dt + dE/dw dw/dt. Rates are scaled by 1/tau_n, u and w by their
/// mode scale (L0, 1 rad); same 1e-6 measure and floor as above. elastic_plastic: every group's |e| is 0.5 or 1.8 e_y
/// (away from the kink; the normal group always flows, so that the dissipation is positive).
TEST(JacobianBondLaw, InternalRatesAndDissipationOfEveryModel) {
  const std::map<std::string, double> common{{"youngs_modulus_Pa", 2e9}, {"poisson_ratio", 0.3}, {"viscosity_Pa_s", 1e3},
                                             {"tau_twist_s", 3e-7}};
  std::vector<ModelParams> models;
  for (const std::string m : {"maxwell", "zener", "kelvin_voigt", "burgers"}) {
    auto v = common;
    if (m == "zener") v["relaxed_modulus_ratio"] = 0.4;
    if (m == "kelvin_voigt") v["instantaneous_stiffness_ratio"] = 30;
    if (m == "burgers") v["kelvin_modulus_ratio"] = 0.6, v["kelvin_viscosity_Pa_s"] = 2e2;
    models.push_back(bondParams(m, v));
  }
  models.push_back(bondParams("elastic_plastic", {{"youngs_modulus_Pa", 2e9}, {"poisson_ratio", 0.3},
                                                  {"yield_stress_Pa", 1e8}, {"shear_yield_stress_Pa", 5e7},
                                                  {"plastic_regularisation_time_s", 1e-6}}));
  std::mt19937_64 rng(5);
  for (const ModelParams& p : models) {
    const double r = 2.5e-6, L0 = 5e-6, m = 3000 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const BondLaw law = makeBondLaw(p, 0.5 * r, L0, m / 2, 0.4 * m * r * r / 2);
    const int nw = law.nw;
    VectorXd su(6), sw(nw);
    for (int k = 0; k < 6; ++k) su[k] = k < 3 ? L0 : 1.0;
    for (int k = 0; k < nw; ++k) sw[k] = su[k % 6];
    double worst = 0, worst_diss = 0;
    for (int trial = 0; trial < 6; ++trial) {
      Vec6 u;
      VecW w = VecW::Zero();
      for (int k = 0; k < 6; ++k) u[k] = 1e-3 * uni(rng, -1, 1) * su[k];
      for (int k = 0; k < nw; ++k) w[k] = 1e-3 * uni(rng, -1, 1) * sw[k];
      if (law.model == BondModel::ElasticPlastic)
        for (int g = 0; g < 4; ++g) {
          const int k0 = kGroupStart[g];
          const double a = law.ey[k0] * (g == 0 || uni(rng, 0, 1) < 0.5 ? 1.8 : 0.5), phi = uni(rng, 0, 2 * std::numbers::pi);
          if (kGroupSize[g] == 1) w[k0] = u[k0] - a * (phi < std::numbers::pi ? 1 : -1);
          else w[k0] = u[k0] - a * std::cos(phi), w[k0 + 1] = u[k0 + 1] - a * std::sin(phi);
        }
      InternalRateJacobian J;
      internalRateJacobian(law, u, w, J);
      MatrixXd Ja(nw, 6 + nw), Jn(nw, 6 + nw);
      Ja << J.du.topRows(nw), J.dw.topLeftCorner(nw, nw);
      VectorXd scale(6 + nw);
      scale << su, sw;
      const double h = law.model == BondModel::ElasticPlastic ? 1e-4 : 1e-2;
      for (int c = 0; c < 6 + nw; ++c)
        Jn.col(c) = richardson(
            [&](double d) -> VectorXd {
              Vec6 uu = u;
              VecW ww = w;
              (c < 6 ? uu[c] : ww[c - 6]) += d;
              return internalRates(law, uu, ww).head(nw);
            },
            h * 1e-3 * scale[c]);
      std::vector<std::vector<char>> in(nw, std::vector<char>(6 + nw, 0));
      for (int k = 0; k < nw; ++k) {
        for (int c = 0; c < 6; ++c) in[k][c] = 1;
        in[k][6 + k] = 1;
      }
      for (const InternalEntry& e : internalCouplings(law.model)) in[e.row][6 + e.col] = 1;
      std::vector<int> blocks(nw);
      for (int k = 0; k < nw; ++k) blocks[k] = k / 3;
      const Comparison cmp = compareScaled(Ja, Jn, scale, blocks, kFloor, &in);
      double dummy = 0;
      expectPass(cmp, p.model + " internal rate Jacobian", dummy, false);
      worst = std::max(worst, cmp.worst);
      // dissipation = -dE/dw . dw/dt >= 0
      const VecW rate = internalRates(law, u, w);
      double dEw = 0;
      for (int k = 0; k < nw; ++k)
        dEw += rate[k] * richardson(
                             [&](double d) -> VectorXd {
                               VecW ww = w;
                               ww[k] += d;
                               VectorXd e(1);
                               e[0] = bondStoredEnergy(law, u, ww);
                               return e;
                             },
                             1e-3 * 1e-3 * sw[k])[0];
      const double D = internalDissipation(law, u, w, rate);
      EXPECT_GT(D, 0.0) << p.model;
      const double rel = std::abs(D + dEw) / std::abs(D);
      EXPECT_LT(rel, 1e-6) << p.model << ": dissipation " << D << " vs -dE/dw.dw/dt " << -dEw;
      worst_diss = std::max(worst_diss, rel);
    }
    std::cout << "[ jacobian ] " << p.model << " internal rates: max error measure " << worst
              << ", dissipation vs -dE/dw.dw/dt max rel. error " << worst_diss << "\n";
  }
}

// ------------------------------------------------------------------------------------------------ Hertz law

TEST(JacobianHertz, NormalForceWithDampingMatchesFiniteDifferences) {
  const double r = 2.5e-6, m = 3000 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const HertzLaw law{effectiveModulus(5e9, 0.25, 200e9, 0.3), r, m, 0.3};
  const double kc = 2 * law.Estar * std::sqrt(law.Rstar * 0.01 * r), vs = 0.01 * r / std::sqrt(m / kc);
  double worst = 0;
  for (double rel : {1e-10, 1e-6, 1e-4, 1e-3, 1e-2, 3e-2, 1e-1}) {
    for (double rate : {-vs, -0.1 * vs, 0.0, 0.3 * vs, 2 * vs}) {
      const double delta = rel * r;
      AD<2> d(delta, 2, 0), v(rate, 2, 1);
      const AD<2> F = hertzNormalForce<AD<2>>(law, d, v);
      // value against the closed form
      const double Fe = 4.0 / 3.0 * law.Estar * std::sqrt(law.Rstar) * std::pow(delta, 1.5);
      const double k = 2 * law.Estar * std::sqrt(law.Rstar * std::max(delta, 1e-9 * law.Rstar));
      EXPECT_NEAR(F.value(), Fe + 2 * law.zeta * std::sqrt(law.mstar * k) * rate, 1e-12 * (std::abs(Fe) + 1e-30));
      MatrixXd Ja(1, 2), Jn(1, 2);
      Ja << F.derivatives()[0], F.derivatives()[1];
      const double hd = 1e-4 * delta, hv = 1e-2 * vs;  // F is affine in the rate: any rate step is exact
      Jn(0, 0) = richardson([&](double h) { return VectorXd::Constant(1, hertzNormalForce<double>(law, delta + h, rate)); },
                            hd)[0];
      Jn(0, 1) = richardson([&](double h) { return VectorXd::Constant(1, hertzNormalForce<double>(law, delta, rate + h)); },
                            hv)[0];
      std::ostringstream what;
      what << "hertz delta/r " << rel << " rate " << rate;
      // per-entry relative check (each is an entry of its own, no floor from a neighbour)
      if (delta < 1e-9 * law.Rstar && rate != 0) {
        // Below the floor of k(delta) the dashpot coefficient is constant: dF/d(delta) is the elastic one. (An FD in
        // delta is swamped here by the roundoff of the much larger dashpot force, so compare with the rate-0 value,
        // which is FD-checked below.)
        const AD<2> F0 = hertzNormalForce<AD<2>>(law, d, AD<2>(0.0, 2, 1));
        EXPECT_EQ(Ja(0, 0), F0.derivatives()[0]) << what.str();
        Jn(0, 0) = Ja(0, 0);
      }
      for (int k = 0; k < 2; ++k) {
        if (Jn(0, k) == 0) {
          EXPECT_EQ(Ja(0, k), 0.0) << what.str();
          continue;
        }
        const double e = std::abs(Ja(0, k) - Jn(0, k)) / std::abs(Jn(0, k));
        EXPECT_LE(e, kRelTol) << what.str() << " column " << k << ": AD " << Ja(0, k) << " FD " << Jn(0, k);
        worst = std::max(worst, e);
      }
    }
  }
  // No contact: zero force and derivatives.
  const AD<2> F0 = hertzNormalForce<AD<2>>(law, AD<2>(-1e-9, 2, 0), AD<2>(1.0, 2, 1));
  EXPECT_EQ(F0.value(), 0.0);
  EXPECT_EQ(F0.derivatives().norm(), 0.0);
  std::cout << "[ jacobian ] Hertz normal force max relative error " << worst << "\n";
}

/// Wall force vector F(delta, rate) n with rate = -n.(v - v_wall), as System::jacobian forms it.
template <class S>
V3<S> wallForce(const HertzLaw& law, const ContactGeometry<S>& c, const Vec3& v, double wall_vz) {
  const S rate = -c.normal.dot((v - Vec3(0, 0, wall_vz)).template cast<S>());
  return hertzNormalForce<S>(law, c.delta, rate) * c.normal;
}

TEST(JacobianHertz, PinAndPlateContactGeometryMatchFiniteDifferences) {
  std::mt19937_64 rng(99);
  const double r = 2.5e-6, m = 3000 * 4.0 / 3.0 * std::numbers::pi * r * r * r, R = 10e-6, zt = 1.3e-6;
  const HertzLaw law{effectiveModulus(5e9, 0.25, 200e9, 0.3), r, m, 0.3};
  const double vs = 1e-2;  // m/s
  double worst = 0;
  int regions[3] = {0, 0, 0};
  for (int trial = 0; trial < 60; ++trial) {
    const double cx = uni(rng, -5e-6, 5e-6), cy = uni(rng, -5e-6, 5e-6), phi = uni(rng, 0, 2 * std::numbers::pi);
    const int region = trial % 4;  // 0 face, 1 rim, 2 side, 3 plate
    Vec3 p;
    const Vec3 er(std::cos(phi), std::sin(phi), 0);
    if (region == 0) p = Vec3(cx, cy, zt) + uni(rng, 0, 0.95) * R * er + Vec3(0, 0, r - uni(rng, 0.03, 0.1) * r);
    if (region == 1) {
      const double a = uni(rng, 0.2, 1.3), dist = r * (1 - uni(rng, 0.03, 0.1));  // direction angle above the rim
      p = Vec3(cx, cy, zt) + (R + dist * std::cos(a)) * er + Vec3(0, 0, dist * std::sin(a));
    }
    if (region == 2) p = Vec3(cx, cy, zt) + (R + r * (1 - uni(rng, 0.03, 0.1))) * er - Vec3(0, 0, uni(rng, 0.1, 3) * r);
    const double zp = 4e-6;
    if (region == 3) p = Vec3(uni(rng, -1e-5, 1e-5), uni(rng, -1e-5, 1e-5), zp - r + uni(rng, 0.03, 0.1) * r);
    const Vec3 v = uni3(rng, vs);
    const double wall_vz = region == 3 ? uni(rng, -vs, vs) : 0.0;
    auto geomD = [&](const Vec3& q) {
      return region == 3 ? plateContact<double>(q, r, zp) : pinContact<double>(q, r, cx, cy, R, zt);
    };
    auto geomA = [&](const V3<AD<3>>& q) {
      return region == 3 ? plateContact<AD<3>>(q, r, zp) : pinContact<AD<3>>(q, r, cx, cy, R, zt);
    };
    // Region-specific values.
    const auto g0 = geomD(p);
    ASSERT_GT(g0.delta, 0.0);
    const double rho = std::hypot(p.x() - cx, p.y() - cy);
    if (region == 0) {
      EXPECT_EQ(g0.normal, Vec3(0, 0, 1));
      EXPECT_NEAR(g0.delta, r - (p.z() - zt), 1e-20);
    }
    if (region == 1) {
      const Vec3 e((rho - R) * er.x(), (rho - R) * er.y(), p.z() - zt);
      EXPECT_LT((g0.normal - e.normalized()).norm(), 1e-14);
      EXPECT_NEAR(g0.delta, r - e.norm(), 1e-20);
    }
    if (region == 2) {
      EXPECT_LT((g0.normal - er).norm(), 1e-14);
      EXPECT_NEAR(g0.delta, r - (rho - R), 1e-20);
    }
    if (region == 3) {
      EXPECT_EQ(g0.normal, Vec3(0, 0, -1));
      EXPECT_NEAR(g0.delta, p.z() + r - zp, 1e-20);
    }
    if (region < 3) ++regions[region];
    // AD derivatives of (delta, normal, force) vs FD in p.
    const auto ga = geomA(seed<3>(p, 0));
    const auto Fa = wallForce<AD<3>>(law, ga, v, wall_vz);
    MatrixXd Ja(7, 3), Jn(7, 3);
    for (int k = 0; k < 3; ++k) {
      Ja(0, k) = ga.delta.derivatives()[k];
      for (int i = 0; i < 3; ++i) Ja(1 + i, k) = ga.normal[i].derivatives()[k], Ja(4 + i, k) = Fa[i].derivatives()[k];
      Jn.col(k) = richardson(
          [&](double h) -> VectorXd {
            Vec3 q = p;
            q[k] += h;
            const auto g = geomD(q);
            VectorXd out(7);
            out << g.delta, g.normal, wallForce<double>(law, g, v, wall_vz);
            return out;
          },
          1e-3 * r);  // <= 0.033 of the overlap
    }
    const Comparison cmp = compareScaled(Ja, Jn, VectorXd::Constant(3, r), {0, 1, 1, 1, 2, 2, 2});
    EXPECT_LE(cmp.worst, kRelTol) << "region " << region << " trial " << trial << ": " << cmp.where;
    EXPECT_GT(cmp.above_floor, 0);
    worst = std::max(worst, cmp.worst);
  }
  EXPECT_TRUE(regions[0] > 0 && regions[1] > 0 && regions[2] > 0);
  std::cout << "[ jacobian ] pin (face, rim, side) and plate contact geometry: max error measure " << worst << "\n";
}

// ------------------------------------------------------------------------------------------------ assembled system

constexpr double kR = 2.5e-6;

struct RigOptions {
  SolverMode mode = SolverMode::QuasiStatic;
  std::string bond = "maxwell";
  int nx = 2, ny = 2, nz = 2;
  bool prescribe = false;      ///< prescribe two particles
  bool external = false;       ///< external forces and torques on some particles
  bool external_torque = true;
  bool friction = false;       ///< hertz_mindlin contacts (slip states, stick and slip mixed)
  double rolling = 0;          ///< hertz_mindlin rolling_friction_coefficient (> 0: rolling states, hold and roll mixed)
  double compliance = 0;       ///< machine compliance [m/N] (the rig state z_r)
  /// Another normal law (normal_contact.hpp) with its parameters; material_E_Pa > 0 overrides the particles'
  /// Young's modulus (soft spheres make the adhesive ranges comparable to the overlaps).
  std::string contact;
  std::map<std::string, double> contact_params;
  double material_E_Pa = 0;
  /// Sets contact states (attached, bridged, unloading) at the random state y before the comparison; false rejects
  /// the state (a switching point too close).
  std::function<bool(System&, std::vector<double>&, std::mt19937_64&)> prepare;
  /// Evaluate on a rebuilt neighbour list (system_neighbours.cpp): the list is rebuilt at the random state with the
  /// lattice compressed x0.6 about particle 0 (every diagonal pair a new candidate, inserted among the old ones; with
  /// hertz_mindlin the slip states move in the new layout), then the state goes back to the random positions.
  bool rebuild = false;
  /// Remove a loose particle (System::removeParticle, solver.remove_loose_particles): the middle particle's bonds
  /// are broken and it is taken out, in contact with its neighbours; its rows and columns must be zero.
  bool remove = false;
};

struct Rig {
  Agglomerate agg;
  SystemConfig cfg;
  int broken = -1;  ///< the bond broken after construction (its pair contact overlaps)
};

/// Lattice agglomerate (spacing 2r, jitter 2 % r), bonds between lattice neighbours (R_b = r / 2), pin below with its
/// axis through particle 0 (radius 1.9 r: particle 0 is over the face, its lattice neighbours in x and y over the rim),
/// face overlap ~6 % r, plate above the top layer (overlap ~6 % r), and the last bonded pair (top layer / far end)
/// moved to overlap by 5 % r. (Overlaps of several % keep the contact curvature mild enough for a large FD step.)
Rig makeRig(std::mt19937_64& rng, const RigOptions& o) {
  Rig rig;
  const int np = o.nx * o.ny * o.nz;
  auto index = [&](int ix, int iy, int iz) { return ix + o.nx * (iy + o.ny * iz); };
  for (int iz = 0; iz < o.nz; ++iz)
    for (int iy = 0; iy < o.ny; ++iy)
      for (int ix = 0; ix < o.nx; ++ix)
        rig.agg.particles.push_back({100 + index(ix, iy, iz), Vec3(2 * kR * ix, 2 * kR * iy, 2 * kR * iz) + uni3(rng, 0.02 * kR), kR});
  for (int iz = 0; iz < o.nz; ++iz)
    for (int iy = 0; iy < o.ny; ++iy)
      for (int ix = 0; ix < o.nx; ++ix) {
        const int a = index(ix, iy, iz);
        if (ix + 1 < o.nx) rig.agg.bonds.push_back({a, index(ix + 1, iy, iz), 0.5 * kR});
        if (iy + 1 < o.ny) rig.agg.bonds.push_back({a, index(ix, iy + 1, iz), 0.5 * kR});
        if (iz + 1 < o.nz) rig.agg.bonds.push_back({a, index(ix, iy, iz + 1), 0.5 * kR});
      }
  // Broken pair: the last bond (in the top layer / far end), overlapping by 5 % r.
  rig.broken = static_cast<int>(rig.agg.bonds.size()) - 1;
  {
    const BondSpec& b = rig.agg.bonds[rig.broken];
    Particle &pi = rig.agg.particles[b.i], &pj = rig.agg.particles[b.j];
    pj.x = pi.x + (2 * kR - 0.05 * kR) * (pj.x - pi.x).normalized();
  }
  SystemConfig& c = rig.cfg;
  c.mode = o.mode;
  c.material = MaterialInput{};  // 3000 kg/m^3, 5 GPa, 0.25
  if (o.bond == "maxwell")
    c.bond = bondParams("maxwell", {{"youngs_modulus_Pa", 2e9}, {"poisson_ratio", 0.3}, {"viscosity_Pa_s", 1e2},
                                    {"tau_twist_s", 3e-8}, {"damping_ratio", 0.6}});
  else if (o.bond == "zener")
    c.bond = bondParams("zener", {{"youngs_modulus_Pa", 2e9}, {"poisson_ratio", 0.3}, {"viscosity_Pa_s", 1e2},
                                  {"tau_twist_s", 3e-8}, {"damping_ratio", 0.6}, {"relaxed_modulus_ratio", 0.7}});
  else if (o.bond == "kelvin_voigt")
    c.bond = bondParams("kelvin_voigt", {{"youngs_modulus_Pa", 2e9}, {"poisson_ratio", 0.3}, {"viscosity_Pa_s", 1e2},
                                         {"tau_twist_s", 3e-8}, {"damping_ratio", 0.6}});  // r_g: the default 100
  else if (o.bond == "burgers")
    c.bond = bondParams("burgers", {{"youngs_modulus_Pa", 2e9}, {"poisson_ratio", 0.3}, {"viscosity_Pa_s", 1e2},
                                    {"tau_twist_s", 3e-8}, {"damping_ratio", 0.6}, {"kelvin_modulus_ratio", 0.6},
                                    {"kelvin_viscosity_Pa_s", 50}});
  else if (o.bond == "elastic_plastic")  // e_y = 0.1 r (normal, shear), 0.2 rad (twist, bending) at L0 = 2 r
    c.bond = bondParams("elastic_plastic", {{"youngs_modulus_Pa", 3e9}, {"poisson_ratio", 0.3},
                                            {"yield_stress_Pa", 0.05 * 3e9}, {"shear_yield_stress_Pa", 0.05 * 3e9 / 2.6},
                                            {"plastic_regularisation_time_s", 2e-8}, {"damping_ratio", 0.5}});
  else if (o.bond == "yade_cohfrict")  // Yade's formulas; shear arms r_i, r_j != L0/2 (L0 = 1.95 r)
    c.bond = bondParams("yade_cohfrict", {{"youngs_modulus_Pa", 3e9}, {"damping_ratio", 0.4}});
  else
    c.bond = bondParams("elastic", {{"youngs_modulus_Pa", 3e9}, {"damping_ratio", 0.4}});
  c.contact = o.friction ? resolveModelParams(*findModel("contact", "hertz_mindlin"),
                                               {{"damping_ratio", 0.3}, {"friction_coefficient", 0.4},
                                                {"rolling_friction_coefficient", o.rolling}},
                                               "test_jacobian")
                         : hertzParams(0.3);
  if (!o.contact.empty()) c.contact = resolveModelParams(*findModel("contact", o.contact), o.contact_params, "test");
  if (o.material_E_Pa > 0) c.material.youngs_modulus_Pa = o.material_E_Pa;
  if (o.contact == "dmt") c.neighbour_skin_ratio = 1.0;  // the skin must exceed the tail range (0.5 r)
  c.pin.radius_m = 1.9 * kR;
  c.pin.center_x_m = 0, c.pin.center_y_m = 0;
  c.pin.top_z_m = -0.94 * kR;
  c.plate_z0_m = 2 * kR * (o.nz - 1) + 0.94 * kR;
  c.walls = true;
  c.rig_compliance_m_per_N = o.compliance;
  if (o.prescribe) {
    c.prescribed.assign(np, 0);
    c.prescribed_velocity.assign(np, Vec3::Zero());
    c.prescribed_angular_velocity.assign(np, Vec3::Zero());
    for (int p : {0, np - 1}) {
      c.prescribed[p] = 1;
      c.prescribed_velocity[p] = uni3(rng, 1e-2);
      c.prescribed_angular_velocity[p] = uni3(rng, 1e4);
    }
  }
  if (o.external) {
    c.external_force.assign(np, Vec3::Zero());
    c.external_torque.assign(np, Vec3::Zero());
    for (int p = 0; p < np; p += 2) {
      c.external_force[p] = uni3(rng, 1e-5);
      if (o.external_torque) c.external_torque[p] = uni3(rng, 1e-11);
    }
  }
  return rig;
}

/// Classification of the contacts at state y; `ok` when every switching quantity is at least `margin` away from its
/// switching point (so the FD stencil never crosses one).
struct ContactCensus {
  int face = 0, rim = 0, side = 0, plate = 0, pair = 0;
  int stick = 0, slip = 0;  ///< friction contacts inside / on the cone (flag "slip": g < 0 means inside)
  int hold = 0, roll = 0;   ///< rolling springs inside / on their cone (rolling resistance)
  int engaged = 0;          ///< contacts attached / bridged / unloading (their switch root < 0)
  bool ok = true;
};

/// True when the contact of rolling root id touches at y (overlap > 0; pin: not on its side; pair: no intact bond).
bool rollingContactTouches(const System& sys, const SystemConfig& c, const std::vector<double>& y, const RootId& id,
                           double zp) {
  const int D = sys.dofs();
  auto pos = [&](int p) { return Vec3(y[p * D], y[p * D + 1], y[p * D + 2]); };
  if (id.kind == RootKind::PairRolling) {
    const auto [i, j] = sys.pairEnds(id.index);
    for (int b = 0; b < sys.numBonds(); ++b)
      if (sys.bondAlive(b) && sys.bondEnds(b) == std::make_pair(i, j)) return false;
    return sys.radius(i) + sys.radius(j) - (pos(j) - pos(i)).norm() > 0;
  }
  const int p = id.index;
  if (id.kind == RootKind::PlateRolling) return plateContact<double>(pos(p), sys.radius(p), zp).delta > 0;
  const auto pc = pinContact<double>(pos(p), sys.radius(p), c.pin.center_x_m, c.pin.center_y_m, c.pin.radius_m,
                                     sys.pinTopZ(y.data()));
  return pc.delta > 0 && pc.normal.z() > 0;
}

ContactCensus census(const System& sys, const SystemConfig& c, const std::vector<double>& y, double zp, double margin) {
  ContactCensus k;
  const int D = sys.dofs();
  const double R = c.pin.radius_m, zt = sys.pinTopZ(y.data());  // with a compliant rig: top_z + z_r
  for (int p = 0; p < sys.numParticles(); ++p) {
    if (sys.isRemoved(p)) continue;  // touches nothing (System::removeParticle)
    const Vec3 x(y[p * D], y[p * D + 1], y[p * D + 2]);
    const double r = sys.radius(p);
    const auto pc = pinContact<double>(x, r, c.pin.center_x_m, c.pin.center_y_m, R, zt);
    const double rho = std::hypot(x.x() - c.pin.center_x_m, x.y() - c.pin.center_y_m);
    if (std::abs(pc.delta) < margin || std::abs(rho - R) < margin || (rho > R && std::abs(x.z() - zt) < margin))
      k.ok = false;
    if (pc.delta > 0) (rho <= R ? k.face : x.z() >= zt ? k.rim : k.side)++;
    const auto pl = plateContact<double>(x, r, zp);
    if (std::abs(pl.delta) < margin) k.ok = false;
    if (pl.delta > 0) ++k.plate;
  }
  for (int q = 0; q < sys.numPairCandidates(); ++q) {
    const auto [i, j] = sys.pairEnds(q);
    const Vec3 d(y[j * D] - y[i * D], y[j * D + 1] - y[i * D + 1], y[j * D + 2] - y[i * D + 2]);
    const double delta = sys.radius(i) + sys.radius(j) - d.norm();
    // only unbonded candidates and broken bonds' pairs can be in contact
    bool bonded = false;
    for (int b = 0; b < sys.numBonds(); ++b)
      if (sys.bondAlive(b) && sys.bondEnds(b) == std::make_pair(i, j)) bonded = true;
    if (bonded || sys.isRemoved(i) || sys.isRemoved(j)) continue;
    if (std::abs(delta) < margin) k.ok = false;
    if (delta > 0) ++k.pair;
  }
  // Friction: every stick/slip root function (|e| - c over r_i + r_j or r) away from zero, so that no FD stencil
  // crosses the kink of the slip law; count sticking and slipping contacts.
  if (sys.friction()) {
    std::vector<double> g(sys.numRoots());
    sys.roots(0.0, y.data(), g.data());
    for (int q = 0; q < sys.numRoots(); ++q) {
      const RootKind kind = sys.rootId(q).kind;
      const bool rolling = kind == RootKind::PairRolling || kind == RootKind::PinRolling || kind == RootKind::PlateRolling;
      if (kind != RootKind::PairFriction && kind != RootKind::PinFriction && kind != RootKind::PlateFriction && !rolling)
        continue;
      // A rolling spring out of contact has no cone (c = 0, x = |e| > 0: its rate e / tau_s has no kink), so only
      // touching ones need the margin (the many idle rolling roots made the 5x2x1 lattices inadmissible).
      if (std::abs(g[q]) < 0.2 * margin / kR && (!rolling || rollingContactTouches(sys, c, y, sys.rootId(q), zp)))
        k.ok = false;  // 6e-3 (r_i + r_j) or 6e-3 r
      if (rolling)
        (g[q] < 0 ? k.hold : k.roll)++;
      else
        (g[q] < 0 ? k.stick : k.slip)++;
    }
  }
  // Normal-law switches (jkr detachment, dmt tail cut, bridge rupture, thornton_ning reload) are distances over
  // L = r (wall) or 2 r (pair): every one at least margin away. thornton_ning's loading root is a rate (skipped);
  // its kinks at delta_y and delta_p are checked by the rig's own census (tnKinksClear).
  {
    std::vector<double> g(sys.numRoots());
    sys.roots(0.0, y.data(), g.data());
    for (int q = 0; q < sys.numRoots(); ++q) {
      const RootId& id = sys.rootId(q);
      const bool sw = id.kind == RootKind::PairSwitch || id.kind == RootKind::PinSwitch || id.kind == RootKind::PlateSwitch;
      const bool br = id.kind == RootKind::PairBridge || id.kind == RootKind::PinBridge || id.kind == RootKind::PlateBridge;
      if (!sw && !br) continue;
      if (sw && sys.normalModel().model == NormalModel::ThorntonNing) {
        const ContactState& st = id.kind == RootKind::PairSwitch ? sys.pairState(id.index)
                                 : id.kind == RootKind::PinSwitch ? sys.pinState(id.index) : sys.plateState(id.index);
        if (!st.unloading) continue;
      }
      const double L = id.kind == RootKind::PairSwitch || id.kind == RootKind::PairBridge ? 2 * kR : kR;
      if (std::abs(g[q]) * L < margin) k.ok = false;
      if (g[q] < 0) ++k.engaged;
    }
  }
  return k;
}

/// Physical scale sigma_k of each state component (see the header comment).
std::vector<double> stateScales(const System& sys) {
  const int D = sys.dofs();
  const double tc = sys.explicitCriticalStep();
  std::vector<double> s(sys.size());
  for (int p = 0; p < sys.numParticles(); ++p)
    for (int k = 0; k < 3; ++k) {
      s[p * D + k] = kR;
      s[p * D + 3 + k] = 1.0;
      if (D == 12) s[p * D + 6 + k] = kR / tc, s[p * D + 9 + k] = 1.0 / tc;
    }
  for (int b = 0; b < sys.numBonds(); ++b)
    for (int k = 0; k < sys.internalCount(b); ++k) s[sys.internalOffset(b) + k] = k % 6 < 3 ? kR : 1.0;
  for (Index k = Index(sys.numParticles()) * D; k < sys.fastComponents(); ++k) s[k] = kR;  // slip states [m]
  return s;
}

/// Random state: positions +-1e-3 r, Gibbs vectors +-0.05, w ~1e-3 of the typical u (r, 0.1 rad), velocities ~1e-3 of
/// the explicit-step scale r / t_c (inertial).
std::vector<double> randomState(std::mt19937_64& rng, System& sys) {
  std::vector<double> y(sys.size());
  sys.initialState(y.data());
  const int D = sys.dofs();
  const double tc = sys.explicitCriticalStep();
  for (int p = 0; p < sys.numParticles(); ++p)
    for (int k = 0; k < 3; ++k) {
      y[p * D + k] += uni(rng, -1e-3, 1e-3) * kR;
      y[p * D + 3 + k] = uni(rng, -0.05, 0.05);
      if (D == 12) y[p * D + 6 + k] = uni(rng, -1e-3, 1e-3) * kR / tc, y[p * D + 9 + k] = uni(rng, -1e-3, 1e-3) / tc;
    }
  for (int b = 0; b < sys.numBonds(); ++b)
    for (int k = 0; k < sys.internalCount(b); ++k)
      y[sys.internalOffset(b) + k] = uni(rng, -1e-3, 1e-3) * (k % 6 < 3 ? kR : 0.1);
  // Slip states: with w = 0 the slip rate is max(0, |u| - c) u / (|u| tau_s); w = lambda tau_s wdot then leaves
  // |e| = |u| - lambda (|u| - c): lambda = 0.4 slips, 1.6 sticks (random per contact), so both branches are tested.
  const Index n0 = Index(sys.numParticles()) * D;
  // Machine compliance: the pin face displaced by z_r in +-1e-3 r (the contact margins are 3e-2 r).
  if (sys.rigOffset() >= 0) y[sys.rigOffset()] = uni(rng, -1e-3, 1e-3) * kR;
  if (sys.friction()) {
    std::vector<double> f(sys.size());
    sys.rhs(0.0, y.data(), f.data());
    for (Index k = n0; k < sys.fastComponents() - (sys.rigOffset() >= 0); k += 2) {
      const double lambda = uni(rng, 0, 1) < 0.5 ? 0.4 : 1.6;
      y[k] = lambda * kSlipTime * f[k], y[k + 1] = lambda * kSlipTime * f[k + 1];
    }
  }
  // elastic_plastic: w = u - e with every group's |e| in [0.3, 0.8] e_y or [1.2, 2.5] e_y (random direction).
  for (int b = 0; b < sys.numBonds(); ++b) {
    const BondLaw& law = sys.bondLaw(b);
    if (law.model != BondModel::ElasticPlastic) continue;
    double* w = y.data() + sys.internalOffset(b);
    std::fill(w, w + 6, 0.0);
    const Vec6 u = sys.bondSpringForces(b, y.data()).cwiseQuotient(law.K);
    for (int g = 0; g < 4; ++g) {
      const int k = kGroupStart[g];
      const double a = law.ey[k] * (uni(rng, 0, 1) < 0.5 ? uni(rng, 0.3, 0.8) : uni(rng, 1.2, 2.5));
      if (kGroupSize[g] == 1) {
        w[k] = u[k] - (uni(rng, 0, 1) < 0.5 ? -a : a);
      } else {
        const double phi = uni(rng, 0, 2 * std::numbers::pi);
        w[k] = u[k] - a * std::cos(phi), w[k + 1] = u[k + 1] - a * std::sin(phi);
      }
    }
  }
  return y;
}

/// Number of flowing and of elastic mode groups of the elastic_plastic bonds at y.
std::pair<int, int> plasticCensus(const System& sys, const std::vector<double>& y) {
  int flowing = 0, elastic = 0;
  for (int b = 0; b < sys.numBonds(); ++b) {
    const BondLaw& law = sys.bondLaw(b);
    if (law.model != BondModel::ElasticPlastic || !sys.bondAlive(b)) continue;
    const Vec6 e = sys.bondSpringForces(b, y.data()).cwiseQuotient(law.K);
    for (int g = 0; g < 4; ++g) {
      const double r = groupNorm(e, g) / law.ey[kGroupStart[g]];
      EXPECT_TRUE(r < 0.8 + 1e-9 || r > 1.2 - 1e-9) << "bond " << b << " group " << g << " |e|/e_y " << r;
      ++(r > 1 ? flowing : elastic);
    }
  }
  return {flowing, elastic};
}

/// Every contact overlap / gap and every distance to a pin-region boundary is >= kSwitchMargin r at the test state.
constexpr double kSwitchMargin = 3e-2;

/// FD step of state component c relative to its scale sigma_c:
///   positions 1e-3 (<= 0.033 of the smallest overlap or switching distance: Richardson truncation ~2e-3 (h/delta)^4
///   ~ 1e-9), Gibbs vectors 5e-4 (R(g) is rational with large high derivatives: 3e-3 left O(1e-11 M_b) truncation in
///   small entries), and 1e-2 for v, omega, w, in which the RHS is affine (dashpots are linear in the rates, w enters
///   linearly), so the step only sets the roundoff.
double fdStep(const System& sys, Index c) {
  const Index nPart = Index(sys.numParticles()) * sys.dofs();
  // Friction rigs: every stick/slip switching distance is only >= 6e-3 r (slip excess x, kink of the slip law), so
  // the steps of positions, orientations and slip states are 2.5x smaller there (Richardson truncation
  // ~(h / 6e-3 r)^4; 5x smaller steps raised the round-off noise to 1e-12 M_b, at the absolute limit).
  const double f = !sys.friction() ? 1.0 : sys.dofs() == 12 ? 0.2 : 0.4;
  if (c >= nPart && c < sys.fastComponents()) return 1e-4 * f;  // slip states
  if (c >= nPart) return sys.numBonds() > 0 && sys.bondLaw(0).model == BondModel::ElasticPlastic ? 1e-4 : 1e-2;
  const int k = static_cast<int>(c % sys.dofs());
  return k < 3 ? 1e-3 * f : k < 6 ? 5e-4 * f : 1e-2;
}

struct AssembledResult {
  double worst = 0, worst_rel = 0, worst_outside = 0, noise = 0;
  long checked = 0, above_floor = 0, outside = 0;
  int rigs = 0, face = 0, rim = 0, plate = 0, pair = 0, stick = 0, slip = 0, flowing = 0, elastic = 0, engaged = 0;
  int hold = 0, roll = 0;
  int rebuilt_candidates = 0;  ///< candidates added by the rebuild (o.rebuild)
  int removed_overlaps = 0;  ///< pairs of the removed particle in overlap (o.remove): contacts the removal ends
  void add(const Comparison& c, const ContactCensus& k) {
    stick += k.stick, slip += k.slip, hold += k.hold, roll += k.roll;
    worst = std::max(worst, c.worst), worst_rel = std::max(worst_rel, c.worst_rel);
    worst_outside = std::max(worst_outside, c.worst_outside), noise = std::max(noise, c.noise);
    checked += c.checked, above_floor += c.above_floor, outside += c.outside_checked;
    ++rigs, face += k.face, rim += k.rim, plate += k.plate, pair += k.pair, engaged += k.engaged;
  }
};

/// Builds the rig, draws a state with well-separated contacts, and compares jacobian() with FD of rhs().
void checkAssembled(std::uint64_t seed, const RigOptions& o, bool freeze, const std::string& what,
                    AssembledResult& res) {
  std::mt19937_64 rng(seed);
  // Rolling resistance doubles the switching distances that must clear the margin: more draws.
  const int attempts = o.rolling > 0 ? 20000 : 2000;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    Rig rig = makeRig(rng, o);
    System sys(rig.agg, rig.cfg);
    sys.breakBond(rig.broken);
    const double tc = sys.explicitCriticalStep(), t = 0.0;
    sys.plate().v = 1e-3 * kR / tc;  // moving plate (its velocity enters the contact rate)
    std::vector<double> y = randomState(rng, sys);
    if (!o.contact.empty()) {  // the rig runs the law asked for
      EXPECT_EQ(sys.normalModel().model == NormalModel::Hertz, o.contact == "hertz") << what;
    }
    if (o.prepare && !o.prepare(sys, y, rng)) continue;
    if (o.rebuild) {
      const int nc = sys.numPairCandidates(), D0 = sys.dofs();
      std::vector<double> yc = y;
      for (int p = 0; p < sys.numParticles(); ++p)
        for (int c = 0; c < 3; ++c) yc[p * D0 + c] = y[c] + 0.6 * (y[p * D0 + c] - y[c]) + uni(rng, -0.05, 0.05) * kR;
      std::vector<double> yn;
      EXPECT_NE(sys.rebuildNeighbours(yc.data(), yn), System::NeighbourChange::Same) << what;
      std::copy(y.begin(), y.begin() + Index(sys.numParticles()) * D0, yn.begin());
      y = yn;
      EXPECT_GT(sys.numPairCandidates(), nc) << what << ": the rebuild added no candidate";
      res.rebuilt_candidates += sys.numPairCandidates() - nc;
    }
    int removed = -1;
    if (o.remove) {
      removed = sys.numParticles() / 2;
      for (int b = 0; b < sys.numBonds(); ++b)
        if (sys.bondAlive(b) && (sys.bondEnds(b).first == removed || sys.bondEnds(b).second == removed)) sys.breakBond(b);
      sys.removeParticle(removed);
    }
    const ContactCensus k = census(sys, rig.cfg, y, sys.plateZ(t), kSwitchMargin * kR);
    if (!k.ok || k.face == 0 || k.rim == 0 || k.plate == 0 || k.pair == 0) continue;
    if (o.prepare && k.engaged == 0) continue;
    if (o.friction && (k.stick == 0 || k.slip == 0)) continue;
    if (o.rolling > 0 && k.hold + k.roll == 0) continue;  // both branches over all rigs: checked in runAssembled

    if (o.bond == "elastic_plastic") {
      const auto [flowing, elastic] = plasticCensus(sys, y);
      EXPECT_GT(flowing, 0) << what;
      EXPECT_GT(elastic, 0) << what;
      res.flowing += flowing, res.elastic += elastic;
    }
    const Index n = sys.size();
    const int D = sys.dofs();
    const SparsePattern& pat = sys.pattern();
    std::vector<double> vals(pat.nnz());
    sys.jacobian(t, y.data(), vals.data(), freeze);
    MatrixXd Ja = MatrixXd::Zero(n, n);
    std::vector<std::vector<char>> in(n, std::vector<char>(n, 0));
    for (Index c = 0; c < n; ++c)
      for (Index q = pat.colPtr()[c]; q < pat.colPtr()[c + 1]; ++q) Ja(pat.rowIdx()[q], c) = vals[q], in[pat.rowIdx()[q]][c] = 1;

    const std::vector<double> sigma = stateScales(sys);
    MatrixXd Jn(n, n);
    std::vector<double> yp(y), f(n);
    for (Index c = 0; c < n; ++c) {
      Jn.col(c) = richardson(
          [&](double h) -> VectorXd {
            yp = y;
            yp[c] += h;
            sys.rhs(t, yp.data(), f.data());
            return Eigen::Map<VectorXd>(f.data(), n);
          },
          fdStep(sys, c) * sigma[c]);
    }
    // Row blocks of three; frozen internal rows are checked separately (analytic must be exactly zero).
    std::vector<int> blocks(n);
    std::vector<std::string> names(n);
    for (Index r = 0; r < n; ++r) blocks[r] = static_cast<int>(r / 3), names[r] = "";
    for (int p = 0; p < sys.numParticles(); ++p)
      for (int q = 0; q < D; ++q) names[p * D + q] = "p" + std::to_string(p) + "." + std::to_string(q);
    for (int b = 0; b < sys.numBonds(); ++b)
      for (int q = 0; q < sys.internalCount(b); ++q)
        names[sys.internalOffset(b) + q] = "w" + std::to_string(b) + "." + std::to_string(q);
    for (Index q = Index(sys.numParticles()) * D; q < sys.fastComponents(); ++q) {
      names[q] = q == sys.rigOffset() ? std::string("rig") : "slip" + std::to_string(q);
      blocks[q] = static_cast<int>(n + q / 2);  // one block per contact (its two slip rows)
    }
    const Index nPart = sys.fastComponents();  // frozen: particle and slip rows are compared
    if (freeze) {
      ASSERT_GT(n, nPart) << "freeze_internal needs Maxwell bonds";
      EXPECT_EQ(Ja.bottomRows(n - nPart).cwiseAbs().maxCoeff(), 0.0) << what << ": frozen w rows not zero";
      EXPECT_GT(Jn.bottomRows(n - nPart).cwiseAbs().maxCoeff(), 0.0) << what << ": w rows independent of the state?";
      // compare only the particle rows
      const MatrixXd Jas = Ja.topRows(nPart), Jns = Jn.topRows(nPart);
      std::vector<int> bl(blocks.begin(), blocks.begin() + nPart);
      std::vector<std::vector<char>> inS(in.begin(), in.begin() + nPart);
      std::vector<std::string> nm(names.begin(), names.begin() + nPart);
      const Comparison cmp = compareScaled(Jas, Jns, Eigen::Map<const VectorXd>(sigma.data(), n), bl, kFloor, &inS, &nm);
      double dummy = 0;
      expectPass(cmp, what, dummy, false);
      res.add(cmp, k);
    } else {
      const Comparison cmp = compareScaled(Ja, Jn, Eigen::Map<const VectorXd>(sigma.data(), n), blocks, kFloor, &in, &names);
      double dummy = 0;
      expectPass(cmp, what, dummy, false);
      res.add(cmp, k);
    }
    // The roots a load pass computes along (System::PassRoots, the explicit integrator's breakage and stick/slip
    // checks) are the root functions, bit for bit, on every rig: bonds intact, broken and retired, friction and
    // rolling flags, removed particles.
    {
      // every third friction flag toggled, so that stick and slip (hold and roll) flags mix on every kind of contact
      std::vector<RootId> toggled;
      for (int q = 0; q < sys.numRoots(); q += 3) {
        const RootKind kind = sys.rootId(q).kind;
        if (kind == RootKind::PairFriction || kind == RootKind::PinFriction || kind == RootKind::PlateFriction ||
            kind == RootKind::PairRolling || kind == RootKind::PinRolling || kind == RootKind::PlateRolling)
          sys.toggleFriction(sys.rootId(q)), toggled.push_back(sys.rootId(q));
      }
      System::PassRoots pass;
      std::vector<double> fp(n), qp(kNumQuadratures), g(sys.numRoots()), gp(sys.numRoots());
      sys.rhsWithQuadratures(t, y.data(), fp.data(), qp.data(), &pass);
      sys.roots(t, y.data(), g.data());
      sys.roots(t, y.data(), gp.data(), &pass);
      EXPECT_EQ(pass.bonds.size(), 2 * std::size_t(sys.numBonds())) << what;
      for (int q = 0; q < sys.numRoots(); ++q) EXPECT_EQ(gp[q], g[q]) << what << ": root " << q;
      std::vector<double> f0(n);
      sys.rhs(t, y.data(), f0.data());
      EXPECT_EQ(fp, f0) << what << ": the pass's rates";
      for (const RootId& r : toggled) sys.toggleFriction(r);
      EXPECT_EQ(o.friction, !toggled.empty()) << what;
    }
    // A removed particle is at rest and touches nothing: its rows and its columns of the particle rows are zero (FD
    // agrees above). With friction the slip rows of its contacts keep their columns: out of contact w follows u.
    if (removed >= 0) {
      const Index particle_rows = Index(sys.numParticles()) * D;
      for (int q = 0; q < sys.numPairCandidates(); ++q) {
        const auto [i, j] = sys.pairEnds(q);
        if (i != removed && j != removed) continue;
        const Vec3 dij = Eigen::Map<const Vec3>(y.data() + Index(j) * D) - Eigen::Map<const Vec3>(y.data() + Index(i) * D);
        res.removed_overlaps += sys.radius(i) + sys.radius(j) - dij.norm() > 0;
      }
      EXPECT_EQ(Ja.middleRows(Index(removed) * D, D).cwiseAbs().maxCoeff(), 0.0) << what << ": removed particle's rows";
      EXPECT_EQ(Ja.block(0, Index(removed) * D, particle_rows, D).cwiseAbs().maxCoeff(), 0.0)
          << what << ": removed particle's columns";
      EXPECT_GT(Jn.cwiseAbs().maxCoeff(), 0.0) << what;
    }
    // Prescribed particles: dx/dt (and dv/dt, domega/dt) rows are constants (zero rows), dg/dt = 1/2 W(g) omega_p
    // depends on g only.
    if (o.prescribe) {
      for (int p = 0; p < sys.numParticles(); ++p) {
        if (!rig.cfg.prescribed[p]) continue;
        for (int q = 0; q < D; ++q) {
          if (q >= 3 && q < 6) continue;
          EXPECT_EQ(Ja.row(p * D + q).cwiseAbs().maxCoeff(), 0.0) << what << " row " << q;
        }
        EXPECT_GT(Ja.block(p * D + 3, p * D + 3, 3, 3).cwiseAbs().maxCoeff(), 0.0) << what;
        MatrixXd others = Ja.middleRows(p * D + 3, 3);
        others.middleCols(p * D + 3, 3).setZero();
        EXPECT_EQ(others.cwiseAbs().maxCoeff(), 0.0) << what << ": dg/dt of a prescribed particle couples to others";
      }
    }
    return;
  }
  FAIL() << what << ": no admissible random configuration found";
}

struct AssembledCase {
  const char* name;
  SolverMode mode;
  const char* bond;
  bool freeze, prescribe, external, external_torque;
  bool friction = false;
  double compliance = 0;
  RigOptions contact = {};  ///< contact, contact_params, material_E_Pa, prepare (other fields ignored)
  bool rebuild = false;     ///< on a rebuilt neighbour list (RigOptions::rebuild)
  double rolling = 0;       ///< rolling resistance mu_r (RigOptions::rolling; with friction)
  bool remove = false;      ///< a loose particle removed (RigOptions::remove)
};

void runAssembled(const AssembledCase& ac) {
  AssembledResult res;
  const int lattices[3][3] = {{2, 2, 2}, {3, 2, 1}, {5, 2, 1}};
  for (int s = 0; s < 12; ++s) {  // 4 random rigs per lattice shape
    RigOptions o;
    o.mode = ac.mode, o.bond = ac.bond, o.prescribe = ac.prescribe, o.external = ac.external;
    o.external_torque = ac.external_torque;
    o.friction = ac.friction;
    o.compliance = ac.compliance;
    o.contact = ac.contact.contact, o.contact_params = ac.contact.contact_params;
    o.material_E_Pa = ac.contact.material_E_Pa, o.prepare = ac.contact.prepare;
    o.rebuild = ac.rebuild;
    o.rolling = ac.rolling;
    o.remove = ac.remove;
    o.nx = lattices[s % 3][0], o.ny = lattices[s % 3][1], o.nz = lattices[s % 3][2];
    checkAssembled(1000 + 17 * s, o, ac.freeze,
                   std::string(ac.name) + " lattice " + std::to_string(o.nx) + "x" + std::to_string(o.ny) + "x" +
                       std::to_string(o.nz),
                   res);
  }
  std::cout << "[ jacobian ] " << ac.name << ": " << res.rigs << " rigs (contacts: face " << res.face << ", rim " << res.rim
            << ", plate " << res.plate << ", pair " << res.pair << "; friction roots stick " << res.stick << ", slip "
            << res.slip << "), " << res.checked << " pattern entries ("
            << res.above_floor << " above floor), " << res.outside << " outside; max relative error (above floor) "
            << res.worst_rel << ", max error measure " << res.worst << ", max outside-pattern |FD|/floor "
            << res.worst_outside << ", noise " << res.noise;
  if (res.engaged) std::cout << "; engaged contact states " << res.engaged;
  if (res.hold + res.roll) std::cout << "; rolling roots hold " << res.hold << ", roll " << res.roll;
  if (ac.rolling > 0) {
    EXPECT_GT(res.hold, 0) << ac.name << ": no holding rolling spring tested";
    EXPECT_GT(res.roll, 0) << ac.name << ": no rolling (plastic) rolling spring tested";
  }
  if (ac.remove) {
    std::cout << "; overlaps of the removed particles " << res.removed_overlaps;
    EXPECT_GT(res.removed_overlaps, 0) << ac.name << ": the removed particles touched nothing";
  }
  if (res.rebuilt_candidates) std::cout << "; candidates added by rebuilds " << res.rebuilt_candidates;
  if (res.flowing + res.elastic) std::cout << "; plastic groups flowing " << res.flowing << ", elastic " << res.elastic;
  std::cout << "\n";
}

TEST(JacobianAssembled, QuasiStaticMaxwell) { runAssembled({"QS maxwell", SolverMode::QuasiStatic, "maxwell", false, false, false, false}); }
TEST(JacobianAssembled, QuasiStaticRemovedLooseParticle) {
  AssembledCase ac{"QS removed particle", SolverMode::QuasiStatic, "maxwell", false, false, false, false};
  ac.remove = true;
  runAssembled(ac);
}
TEST(JacobianAssembled, InertialRemovedLooseParticle) {
  AssembledCase ac{"inertial removed particle", SolverMode::Inertial, "maxwell", false, false, false, false};
  ac.remove = true;
  runAssembled(ac);
}
TEST(JacobianAssembled, QuasiStaticFrictionRemovedLooseParticle) {
  AssembledCase ac{"QS friction removed particle", SolverMode::QuasiStatic, "maxwell", false, false, false, false, true};
  ac.remove = true;
  runAssembled(ac);
}
TEST(JacobianAssembled, InertialFrictionRemovedLooseParticle) {
  AssembledCase ac{"inertial friction removed particle", SolverMode::Inertial, "maxwell", false, false, false, false,
                   true};
  ac.remove = true;
  runAssembled(ac);
}
TEST(JacobianAssembled, QuasiStaticElastic) { runAssembled({"QS elastic", SolverMode::QuasiStatic, "elastic", false, false, false, false}); }
TEST(JacobianAssembled, InertialMaxwellDamped) { runAssembled({"inertial maxwell", SolverMode::Inertial, "maxwell", false, false, false, false}); }
TEST(JacobianAssembled, InertialElasticDamped) { runAssembled({"inertial elastic", SolverMode::Inertial, "elastic", false, false, false, false}); }
TEST(JacobianAssembled, QuasiStaticMaxwellFrozenInternal) { runAssembled({"QS maxwell frozen", SolverMode::QuasiStatic, "maxwell", true, false, false, false}); }
TEST(JacobianAssembled, InertialMaxwellFrozenInternal) { runAssembled({"inertial maxwell frozen", SolverMode::Inertial, "maxwell", true, false, false, false}); }
TEST(JacobianAssembled, QuasiStaticPrescribedParticles) { runAssembled({"QS prescribed", SolverMode::QuasiStatic, "maxwell", false, true, false, false}); }
TEST(JacobianAssembled, InertialPrescribedParticles) { runAssembled({"inertial prescribed", SolverMode::Inertial, "maxwell", false, true, false, false}); }
TEST(JacobianAssembled, QuasiStaticExternalForce) { runAssembled({"QS external force", SolverMode::QuasiStatic, "elastic", false, false, true, false}); }
TEST(JacobianAssembled, InertialExternalLoads) { runAssembled({"inertial external loads", SolverMode::Inertial, "maxwell", false, false, true, true}); }
TEST(JacobianAssembled, QuasiStaticZener) { runAssembled({"QS zener", SolverMode::QuasiStatic, "zener", false, false, false, false}); }
TEST(JacobianAssembled, InertialZenerDamped) { runAssembled({"inertial zener", SolverMode::Inertial, "zener", false, false, false, false}); }
TEST(JacobianAssembled, QuasiStaticZenerFrozenInternal) { runAssembled({"QS zener frozen", SolverMode::QuasiStatic, "zener", true, false, false, false}); }
TEST(JacobianAssembled, QuasiStaticKelvinVoigt) { runAssembled({"QS kelvin_voigt", SolverMode::QuasiStatic, "kelvin_voigt", false, false, false, false}); }
TEST(JacobianAssembled, InertialKelvinVoigtDamped) { runAssembled({"inertial kelvin_voigt", SolverMode::Inertial, "kelvin_voigt", false, false, false, false}); }
TEST(JacobianAssembled, QuasiStaticBurgers) { runAssembled({"QS burgers", SolverMode::QuasiStatic, "burgers", false, false, false, false}); }
TEST(JacobianAssembled, InertialBurgersDamped) { runAssembled({"inertial burgers", SolverMode::Inertial, "burgers", false, false, false, false}); }
TEST(JacobianAssembled, QuasiStaticBurgersFrozenInternal) { runAssembled({"QS burgers frozen", SolverMode::QuasiStatic, "burgers", true, false, false, false}); }
TEST(JacobianAssembled, QuasiStaticElasticPlastic) { runAssembled({"QS elastic_plastic", SolverMode::QuasiStatic, "elastic_plastic", false, false, false, false}); }
TEST(JacobianAssembled, InertialElasticPlasticDamped) { runAssembled({"inertial elastic_plastic", SolverMode::Inertial, "elastic_plastic", false, false, false, false}); }
TEST(JacobianAssembled, QuasiStaticElasticPlasticPrescribed) { runAssembled({"QS elastic_plastic prescribed", SolverMode::QuasiStatic, "elastic_plastic", false, true, false, false}); }
TEST(JacobianAssembled, QuasiStaticExternalTorque) { runAssembled({"QS external torque", SolverMode::QuasiStatic, "maxwell", false, false, true, true}); }
TEST(JacobianAssembled, QuasiStaticFriction) {
  runAssembled({"QS maxwell friction", SolverMode::QuasiStatic, "maxwell", false, false, false, false, true});
}
TEST(JacobianAssembled, InertialFrictionDamped) {
  runAssembled({"inertial maxwell friction", SolverMode::Inertial, "maxwell", false, false, false, false, true});
}
// Machine compliance: C_m = 1e-4 m/N against contact stiffnesses ~5e3 N/m, so that the rig row's own term
// -1/t_relax and its coupling -C_m/t_relax dF_pin/dq are of one order.
TEST(JacobianAssembled, QuasiStaticCompliantRig) {
  runAssembled({"QS maxwell compliant rig", SolverMode::QuasiStatic, "maxwell", false, false, false, false, false, 1e-4});
}
TEST(JacobianAssembled, QuasiStaticCompliantRigFrozenPrescribed) {
  runAssembled({"QS compliant rig frozen prescribed", SolverMode::QuasiStatic, "maxwell", true, true, false, false, false,
                1e-4});
}
TEST(JacobianAssembled, QuasiStaticFrictionFrozenInternal) {
  runAssembled({"QS friction frozen", SolverMode::QuasiStatic, "maxwell", true, false, false, false, true});
}
// On a rebuilt neighbour list (new candidates inserted, state mapped into the new layout).
TEST(JacobianAssembled, QuasiStaticMaxwellRebuiltNeighbourList) {
  runAssembled({"QS maxwell rebuilt", SolverMode::QuasiStatic, "maxwell", false, false, false, false, false, 0, {}, true});
}
TEST(JacobianAssembled, QuasiStaticFrictionRebuiltNeighbourList) {
  runAssembled({"QS friction rebuilt", SolverMode::QuasiStatic, "maxwell", false, false, false, false, true, 0, {}, true});
}
TEST(JacobianAssembled, InertialFrictionRebuiltNeighbourList) {
  runAssembled({"inertial friction rebuilt", SolverMode::Inertial, "maxwell", false, false, false, false, true, 0, {}, true});
}
// Rolling resistance (mu_r = 1, the largest allowed, for wide rolling cones: 4 states per friction contact; the
// random state draws the plastic rolling states like the slip states, so that springs hold and roll; both branches
// are required over the 12 rigs).
TEST(JacobianAssembled, QuasiStaticFrictionRollingResistance) {
  runAssembled({"QS friction rolling", SolverMode::QuasiStatic, "maxwell", false, false, false, false, true, 0, {}, false,
                0.3});
}
TEST(JacobianAssembled, InertialFrictionRollingResistanceDamped) {
  runAssembled({"inertial friction rolling", SolverMode::Inertial, "maxwell", false, false, false, false, true, 0, {},
                false, 0.3});
}
TEST(JacobianAssembled, QuasiStaticFrictionRollingResistanceRebuiltNeighbourList) {
  runAssembled({"QS friction rolling rebuilt", SolverMode::QuasiStatic, "maxwell", false, false, false, false, true, 0,
                {}, true, 0.3});
}

// ------------------------------------------------------------------------------------------------ normal laws
// The assembled system with each normal law of normal_contact.hpp (and the liquid bridge), both modes. States with
// contacts separated but within the law's reach are made by moving the last particle (top layer, off the pin)
// down, away from the plate: jkr (attached since t = 0, W = 2 J/m^2 on soft spheres, delta_c ~ -0.095 r), dmt (tail
// 1 / D^2 out to 0.5 r), the bridge (V = 0.05 r^3, S_c = 0.37 r). thornton_ning: some contacts are switched to
// unloading at a state with deeper overlaps (delta_max = delta + 0.035 r); states with delta within the margin of
// delta_y or delta_p are rejected.

constexpr int kDown = 2;  // z component

/// Moves the last particle down by `by` (its plate contact opens to ~0.06 r - by).
bool moveLastDown(System& sys, std::vector<double>& y, double by) {
  y[Index(sys.numParticles() - 1) * sys.dofs() + kDown] -= by;
  return true;
}

AssembledCase lawCase(const char* name, SolverMode mode, const std::string& model, std::map<std::string, double> p,
                      double E = 0, std::function<bool(System&, std::vector<double>&, std::mt19937_64&)> prep = {}) {
  AssembledCase ac{name, mode, "maxwell", false, false, false, false};
  ac.contact.contact = model, ac.contact.contact_params = std::move(p), ac.contact.material_E_Pa = E;
  ac.contact.prepare = std::move(prep);
  return ac;
}

TEST(JacobianAssembled, QuasiStaticYadeBondLinearContacts) {  // the peer cases' laws: yade_cohfrict + per-contact k_n
  AssembledCase ac = lawCase("QS yade_cohfrict + linear_spring_dashpot(stiffness_modulus)", SolverMode::QuasiStatic,
                             "linear_spring_dashpot", {{"stiffness_modulus_Pa", 1e9}});
  ac.bond = "yade_cohfrict";
  runAssembled(ac);
}
TEST(JacobianAssembled, InertialYadeBondLinearContacts) {
  AssembledCase ac = lawCase("inertial yade_cohfrict + linear_spring_dashpot(stiffness_modulus)", SolverMode::Inertial,
                             "linear_spring_dashpot", {{"stiffness_modulus_Pa", 1e9}, {"restitution_coefficient", 0.8}});
  ac.bond = "yade_cohfrict";
  runAssembled(ac);
}
// + the linear variant of the friction (stick and slip). mu = 0.15: the linear cone c = mu k_n delta / k_t (3.3 delta
// at mu = 1) is wider than Hertz-Mindlin's, and with mu = 0.4 the C^1 point of the slip ramp (x = a = 0.01 c), which
// the census does not keep clear of the FD stencil, fell inside it (one entry 0.9 % off, QS lattice 2x2x2).
TEST(JacobianAssembled, QuasiStaticYadeBondLinearFriction) {
  AssembledCase ac = lawCase("QS yade_cohfrict + linear friction", SolverMode::QuasiStatic, "linear_spring_dashpot",
                             {{"stiffness_modulus_Pa", 1e9}, {"friction_coefficient", 0.15}});
  ac.bond = "yade_cohfrict", ac.friction = true;
  runAssembled(ac);
}
TEST(JacobianAssembled, InertialYadeBondLinearFriction) {
  AssembledCase ac = lawCase("inertial yade_cohfrict + linear friction", SolverMode::Inertial, "linear_spring_dashpot",
                             {{"stiffness_modulus_Pa", 1e9}, {"friction_coefficient", 0.15},
                              {"restitution_coefficient", 0.8}});
  ac.bond = "yade_cohfrict", ac.friction = true;
  runAssembled(ac);
}
TEST(JacobianAssembled, QuasiStaticLinearSpringDashpot) {
  runAssembled(lawCase("QS linear_spring_dashpot", SolverMode::QuasiStatic, "linear_spring_dashpot",
                       {{"normal_stiffness_N_per_m", 5e3}}));
}
TEST(JacobianAssembled, InertialLinearSpringDashpot) {
  runAssembled(lawCase("inertial linear_spring_dashpot", SolverMode::Inertial, "linear_spring_dashpot",
                       {{"normal_stiffness_N_per_m", 5e3}, {"restitution_coefficient", 0.5}}));
}
const std::map<std::string, double> kDmt{{"work_of_adhesion_J_per_m2", 1.0}, {"vdw_cutoff_distance_m", 1e-3 * kR},
                                         {"vdw_range_m", 0.5 * kR}, {"damping_ratio", 0.3}};
TEST(JacobianAssembled, QuasiStaticDmtWithTail) {
  runAssembled(lawCase("QS dmt", SolverMode::QuasiStatic, "dmt", kDmt, 0,
                       [](System& s, std::vector<double>& y, std::mt19937_64&) { return moveLastDown(s, y, 0.16 * kR); }));
}
TEST(JacobianAssembled, InertialDmtWithTail) {
  runAssembled(lawCase("inertial dmt", SolverMode::Inertial, "dmt", kDmt, 0,
                       [](System& s, std::vector<double>& y, std::mt19937_64&) { return moveLastDown(s, y, 0.16 * kR); }));
}
const std::map<std::string, double> kJkr{{"work_of_adhesion_J_per_m2", 2.0}, {"damping_ratio", 0.3}};
TEST(JacobianAssembled, QuasiStaticJkrAttachedAndSeparated) {
  runAssembled(lawCase("QS jkr", SolverMode::QuasiStatic, "jkr", kJkr, 5e7,
                       [](System& s, std::vector<double>& y, std::mt19937_64&) { return moveLastDown(s, y, 0.105 * kR); }));
}
TEST(JacobianAssembled, InertialJkrAttachedAndSeparated) {
  runAssembled(lawCase("inertial jkr", SolverMode::Inertial, "jkr", kJkr, 5e7,
                       [](System& s, std::vector<double>& y, std::mt19937_64&) { return moveLastDown(s, y, 0.105 * kR); }));
}
const std::map<std::string, double> kBridge{{"liquid_bridge_volume_m3", 0.05 * kR * kR * kR},
                                            {"liquid_contact_angle_rad", 0.3}, {"damping_ratio", 0.3}};
TEST(JacobianAssembled, QuasiStaticLiquidBridge) {
  runAssembled(lawCase("QS hertz + liquid bridge", SolverMode::QuasiStatic, "hertz", kBridge, 0,
                       [](System& s, std::vector<double>& y, std::mt19937_64&) { return moveLastDown(s, y, 0.16 * kR); }));
}
TEST(JacobianAssembled, InertialLiquidBridge) {
  runAssembled(lawCase("inertial hertz + liquid bridge", SolverMode::Inertial, "hertz", kBridge, 0,
                       [](System& s, std::vector<double>& y, std::mt19937_64&) { return moveLastDown(s, y, 0.16 * kR); }));
}

/// thornton_ning: switch a random half of the wall contacts and the pair to unloading at deeper overlaps, then
/// reject the state if a contact lies within the margin of delta_y (loading) or delta_p (unloading).
bool thorntonNingStates(System& sys, std::vector<double>& y, std::mt19937_64& rng) {
  const int D = sys.dofs(), np = sys.numParticles();
  const double deeper = 0.035 * kR, margin = kSwitchMargin * kR;
  for (int p = 0; p < np; ++p)
    for (RootKind kind : {RootKind::PinSwitch, RootKind::PlateSwitch}) {
      if (uni(rng, 0, 1) < 0.5) continue;
      std::vector<double> yd = y;
      yd[Index(p) * D + kDown] += kind == RootKind::PlateSwitch ? deeper : -deeper;
      sys.toggleContactState({kind, p}, 0.0, yd.data());
    }
  for (int k = 0; k < sys.numPairCandidates(); ++k) {
    if (sys.pairEnds(k) != sys.bondEnds(sys.numBonds() - 1)) continue;  // the broken pair
    const auto [i, j] = sys.pairEnds(k);
    std::vector<double> yd = y;
    for (int c = 0; c < 3; ++c) yd[Index(j) * D + c] -= deeper * (y[Index(j) * D + c] - y[Index(i) * D + c]) / (2 * kR);
    sys.toggleContactState({RootKind::PairSwitch, k}, 0.0, yd.data());
  }
  // kinks: delta_y on the loading branch, delta_p on the unloading branch
  const NormalContactModel& m = sys.normalModel();
  const MaterialInput mat;
  const double Ew = PinInput{}.youngs_modulus_Pa, nuw = PinInput{}.poisson_ratio;
  auto clear = [&](const ContactState& st, double Estar, double Rstar, double delta) {
    const ThorntonNingLaw law{Estar, Rstar, m.py};
    if (delta <= 0) return true;
    if (!st.unloading) return std::abs(delta - law.yieldOverlap()) >= margin;
    return std::abs(delta - thorntonNingUnloading<double>(law, st.delta_max).delta_p) >= margin;
  };
  const double Ewall = effectiveModulus(mat.youngs_modulus_Pa, mat.poisson_ratio, Ew, nuw);
  const double Epp = effectiveModulus(mat.youngs_modulus_Pa, mat.poisson_ratio, mat.youngs_modulus_Pa, mat.poisson_ratio);
  std::vector<double> g(sys.numRoots());
  sys.roots(0.0, y.data(), g.data());
  for (int q = 0; q < sys.numRoots(); ++q) {
    const RootId& id = sys.rootId(q);
    // contact roots: g = 1e-9 - delta / L (walls L = r, pairs L = r_i + r_j)
    if (id.kind == RootKind::PinContact && !clear(sys.pinState(id.index), Ewall, kR, (1e-9 - g[q]) * kR)) return false;
    if (id.kind == RootKind::PlateContact && !clear(sys.plateState(id.index), Ewall, kR, (1e-9 - g[q]) * kR)) return false;
    if (id.kind == RootKind::PairContact && g[q] < 1.0 &&
        !clear(sys.pairState(id.index), Epp, 0.5 * kR, (1e-9 - g[q]) * 2 * kR))
      return false;
  }
  return true;
}

const std::map<std::string, double> kTn{{"yield_pressure_Pa", 5.5e8}, {"damping_ratio", 0.3}};
TEST(JacobianAssembled, QuasiStaticThorntonNingLoadingAndUnloading) {
  runAssembled(lawCase("QS thornton_ning", SolverMode::QuasiStatic, "thornton_ning", kTn, 0, thorntonNingStates));
}
TEST(JacobianAssembled, InertialThorntonNingLoadingAndUnloading) {
  runAssembled(lawCase("inertial thornton_ning", SolverMode::Inertial, "thornton_ning", kTn, 0, thorntonNingStates));
}


// ---------------------------------------------------------------------------------------------------- clumps
// Assembled Jacobian of a three-sphere clump (core/clump.hpp, solver/system_clump.cpp) at random orientations after
// a rebase (so that the arms and the inertia are not in the body frame), one member on the pin face, one on the
// plate; both modes; the columns of x, g (and v, omega) are compared with the same scaled measure as above.
namespace clump_jacobian {

struct Out {
  double worst = 0;
  int checked = 0;
};

void check(SolverMode mode, const std::string& contact, std::uint64_t seed, double& worst) {
  std::mt19937_64 rng(seed);
  const std::vector<Vec3> c = {Vec3(-0.8 * kR, 0, 0), Vec3(0.7 * kR, 0.2 * kR, 0.1 * kR), Vec3(0, 0.8 * kR, 0.5 * kR)};
  const std::vector<double> r = {kR, 0.8 * kR, 0.7 * kR};
  const Clump k = unionMassProperties(c, r, 120);
  const Agglomerate a = clumpAgglomerate(k);
  for (int attempt = 0; attempt < 200; ++attempt) {
    const Vec3 g0 = 0.4 * uni3(rng, 1.0), g1 = 0.4 * uni3(rng, 1.0), x = k.centroid + uni3(rng, 0.1 * kR);
    // member centres at state (x, g1) after a rebase at g0: x + R(g1) R(g0) (c_m - centroid)
    std::vector<Vec3> xm;
    for (const Vec3& cm : c) xm.push_back(x + rotateByGibbs<double>(g1, rotateByGibbs<double>(g0, Vec3(cm - k.centroid))));
    int lo = 0, hi = 0;
    for (int m = 1; m < 3; ++m) {
      if (xm[m].z() - r[m] < xm[lo].z() - r[lo]) lo = m;
      if (xm[m].z() + r[m] > xm[hi].z() + r[hi]) hi = m;
    }
    if (lo == hi) continue;
    SystemConfig cfg;
    cfg.mode = mode;
    cfg.material = {3000, 2e9, 0.25};
    cfg.bond = resolveModelParams(*findModel("bond", "elastic"), {}, "test");
    std::map<std::string, double> v;
    if (contact == "hertz") v["damping_ratio"] = mode == SolverMode::Inertial ? 0.3 : 0.0;
    if (contact == "thornton_ning") v["yield_pressure_Pa"] = 1e8;
    cfg.contact = resolveModelParams(*findModel("contact", contact), v, "test");
    cfg.pin = {0.3 * kR, xm[lo].x(), xm[lo].y(), xm[lo].z() - r[lo] + 0.01 * r[lo], 200e9, 0.3};
    cfg.plate.youngs_modulus_Pa = 200e9;
    cfg.plate_z0_m = xm[hi].z() + r[hi] - 0.012 * r[hi];
    System sys(a, cfg);
    // contacts away from their kinks: every other member clear of the pin (face, rim, side) and of the plate
    bool ok = true;
    for (int m = 0; m < 3; ++m) {
      if (m == lo || m == hi) continue;
      const auto pc = pinContact<double>(xm[m], r[m], cfg.pin.center_x_m, cfg.pin.center_y_m, cfg.pin.radius_m,
                                         *cfg.pin.top_z_m);
      ok = ok && pc.delta < -0.01 * r[m] && xm[m].z() + r[m] < cfg.plate_z0_m - 0.01 * r[m];
    }
    if (!ok || std::hypot(xm[hi].x() - xm[lo].x(), xm[hi].y() - xm[lo].y()) < 0.4 * kR) continue;
    std::vector<double> y(sys.size());
    sys.initialState(y.data());
    for (int q = 0; q < 3; ++q) y[3 + q] = g0[q];
    sys.rebase(y.data());
    for (int q = 0; q < 3; ++q) y[q] = x[q], y[3 + q] = g1[q];
    const double tc = sys.explicitCriticalStep();
    if (mode == SolverMode::Inertial) {
      const Vec3 vv = uni3(rng, 1e-3 * kR / tc), ww = uni3(rng, 1e-3 / tc);
      for (int q = 0; q < 3; ++q) y[6 + q] = vv[q], y[9 + q] = ww[q];
      sys.plate().v = 1e-3 * kR / tc;
    }
    if (contact == "thornton_ning") sys.syncContactStates(0.0, y.data(), false);
    const Measures m0 = sys.measure(0.0, y.data());
    EXPECT_EQ(m0.contacts, 2);
    const Index n = sys.size();
    std::vector<double> vals(sys.pattern().nnz()), f(n), yp;
    sys.jacobian(0.0, y.data(), vals.data());
    MatrixXd Ja = MatrixXd::Zero(n, n), Jn(n, n);
    for (Index col = 0; col < n; ++col)
      for (Index q = sys.pattern().colPtr()[col]; q < sys.pattern().colPtr()[col + 1]; ++q)
        Ja(sys.pattern().rowIdx()[q], col) = vals[q];
    VectorXd scale(n);
    for (Index col = 0; col < n; ++col) {
      const int kk = int(col % sys.dofs());
      scale[col] = kk < 3 ? kR : kk < 6 ? 1.0 : kk < 9 ? kR / tc : 1.0 / tc;
      const double h = (kk < 3 ? 1e-4 : kk < 6 ? 1e-4 : 1e-2) * scale[col];
      Jn.col(col) = richardson(
          [&](double hh) -> VectorXd {
            yp = y;
            yp[col] += hh;
            sys.rhs(0.0, yp.data(), f.data());
            return Eigen::Map<VectorXd>(f.data(), n);
          },
          h);
    }
    std::vector<int> blocks(n);
    for (Index row = 0; row < n; ++row) blocks[row] = int(row / 3);
    const Comparison cmp = compareScaled(Ja, Jn, scale, blocks);
    expectPass(cmp, std::string("clump ") + (mode == SolverMode::Inertial ? "inertial " : "quasi-static ") + contact,
               worst);
    return;
  }
  ADD_FAILURE() << "no clump state with the wanted contacts";
}

}  // namespace clump_jacobian

TEST(JacobianAssembled, ClumpBothModes) {
  double worst = 0;
  clump_jacobian::check(SolverMode::QuasiStatic, "hertz", 11, worst);
  clump_jacobian::check(SolverMode::Inertial, "hertz", 12, worst);
  clump_jacobian::check(SolverMode::QuasiStatic, "thornton_ning", 13, worst);
  clump_jacobian::check(SolverMode::Inertial, "linear_spring_dashpot", 14, worst);
  std::cout << "[ jacobian ] clumps: max error measure " << worst << "\n";
}

}  // namespace
}  // namespace ibond
