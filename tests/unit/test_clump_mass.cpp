// Mass properties of multi-sphere clumps (core/clump.hpp) against analytic values and an independent Monte-Carlo
// estimate, the rigid-body kinematic map (models/rigid_body.hpp) against central finite differences, validation
// errors and the deterministic envelope fill.
//   one sphere:      V = 4/3 pi r^3, centroid = c, J = 2/5 r^2 V I
//   two disjoint spheres (parallel axes): J = sum (2/5 r_k^2 V_k I + V_k (|d_k|^2 I - d_k d_k^T)), d_k = c_k - x_c
//   two equal overlapping spheres (distance d < 2r): V = 2 V_s - pi (4r + d)(2r - d)^2 / 12 (the lens)
//   Monte-Carlo: N uniform points in the bounding box, indicator of the union; estimates of V, x_c, J with their
//   standard errors; the quadrature must agree within 1 % (the acceptance) and within 4 standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <numbers>
#include <random>

#include "core/clump.hpp"
#include "core/errors.hpp"
#include "models/rigid_body.hpp"

namespace ibond {
namespace {

constexpr double kPi = std::numbers::pi;

double relErr(const Mat3& a, const Mat3& b) { return (a - b).norm() / b.norm(); }

TEST(ClumpMass, OneSphereIsAnalytic) {
  const double r = 3e-6;
  const Vec3 c(1e-6, -2e-6, 0.5e-6);
  const Clump k = unionMassProperties({c}, {r});
  const double V = 4.0 / 3.0 * kPi * r * r * r;
  const double eV = std::abs(k.volume_m3 / V - 1), eJ = relErr(k.second_moment_m5, 0.4 * r * r * V * Mat3::Identity());
  std::cout << "[clump mass] one sphere: volume error " << eV << ", inertia error " << eJ << ", centroid error "
            << (k.centroid - c).norm() / r << " r\n";
  EXPECT_LT(eV, 1e-4);
  EXPECT_LT(eJ, 1e-4);
  EXPECT_LT((k.centroid - c).norm(), 1e-6 * r);
}

TEST(ClumpMass, DisjointSpheresFollowTheParallelAxisTheorem) {
  const std::vector<Vec3> c = {Vec3(0, 0, 0), Vec3(5e-6, 2e-6, -1e-6)};
  const std::vector<double> r = {1e-6, 1.5e-6};
  const Clump k = unionMassProperties(c, r);
  double V = 0;
  Vec3 xc = Vec3::Zero();
  for (int m = 0; m < 2; ++m) V += 4.0 / 3.0 * kPi * std::pow(r[m], 3), xc += 4.0 / 3.0 * kPi * std::pow(r[m], 3) * c[m];
  xc /= V;
  Mat3 J = Mat3::Zero();
  for (int m = 0; m < 2; ++m) {
    const double Vm = 4.0 / 3.0 * kPi * std::pow(r[m], 3);
    const Vec3 d = c[m] - xc;
    J += 0.4 * r[m] * r[m] * Vm * Mat3::Identity() + Vm * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  std::cout << "[clump mass] disjoint pair: volume error " << std::abs(k.volume_m3 / V - 1) << ", inertia error "
            << relErr(k.second_moment_m5, J) << "\n";
  EXPECT_LT(std::abs(k.volume_m3 / V - 1), 1e-4);
  EXPECT_LT(relErr(k.second_moment_m5, J), 1e-4);
  EXPECT_LT((k.centroid - xc).norm(), 1e-4 * r[0]);
}

TEST(ClumpMass, OverlappingPairHasTheLensVolume) {
  const double r = 2e-6, d = 1.2 * r;
  const Clump k = unionMassProperties({Vec3(0, 0, 0), Vec3(d, 0, 0)}, {r, r});
  const double V = 2 * 4.0 / 3.0 * kPi * r * r * r - kPi * (4 * r + d) * std::pow(2 * r - d, 2) / 12;
  std::cout << "[clump mass] overlapping pair: union volume error " << std::abs(k.volume_m3 / V - 1)
            << " (the sum of the sphere volumes is " << 2 * 4.0 / 3.0 * kPi * r * r * r / V - 1 << " too large)\n";
  EXPECT_LT(std::abs(k.volume_m3 / V - 1), 1e-4);
  EXPECT_NEAR(k.centroid.x(), d / 2, 1e-6 * r);
}

TEST(ClumpMass, MatchesAnIndependentMonteCarloEstimate) {
  const std::vector<Vec3> c = {Vec3(0, 0, 0), Vec3(1.4e-6, 0.3e-6, 0), Vec3(0.4e-6, 1.2e-6, 0.6e-6),
                               Vec3(-0.9e-6, 0.5e-6, -0.8e-6), Vec3(2.2e-6, -0.4e-6, 0.7e-6)};
  const std::vector<double> r = {1e-6, 0.8e-6, 0.7e-6, 0.6e-6, 0.5e-6};
  validateClump(c, r, "test");
  const Clump k = unionMassProperties(c, r);
  Vec3 lo = Vec3::Constant(HUGE_VAL), hi = -lo;
  for (int m = 0; m < 5; ++m) lo = lo.cwiseMin(c[m] - Vec3::Constant(r[m])), hi = hi.cwiseMax(c[m] + Vec3::Constant(r[m]));
  const double box = (hi - lo).prod();
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0, 1);
  const long N = 2000000;
  long hits = 0;
  Vec3 S = Vec3::Zero();
  Mat3 P = Mat3::Zero();
  for (long q = 0; q < N; ++q) {
    const Vec3 x = lo + (hi - lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    bool in = false;
    for (int m = 0; m < 5 && !in; ++m) in = (x - c[m]).squaredNorm() < r[m] * r[m];
    if (!in) continue;
    ++hits, S += x, P += x * x.transpose();
  }
  const double p = double(hits) / N, V = p * box, sigmaV = box * std::sqrt(p * (1 - p) / N);
  const Vec3 xc = S / hits;
  const Mat3 Pc = P / hits * V - V * xc * xc.transpose();
  const Mat3 J = Pc.trace() * Mat3::Identity() - Pc;
  const double eV = std::abs(k.volume_m3 - V) / V, eJ = relErr(k.second_moment_m5, J);
  std::cout << "[clump mass] 5 members vs Monte-Carlo (" << N << " points): volume " << eV << " (MC sigma "
            << sigmaV / V << "), inertia tensor " << eJ << ", centroid " << (k.centroid - xc).norm() / r[0]
            << " r_1; sum of member volumes exceeds the union by "
            << [&] { double s = 0; for (double x : r) s += 4.0 / 3.0 * kPi * x * x * x; return s / k.volume_m3 - 1; }()
            << "\n";
  EXPECT_LT(eV, 0.01);
  EXPECT_LT(std::abs(k.volume_m3 - V), 4 * sigmaV);
  EXPECT_LT(eJ, 0.01);
  EXPECT_LT((k.centroid - xc).norm(), 0.01 * r[0]);
}

TEST(ClumpMass, ValidationNamesTheMember) {
  EXPECT_THROW(validateClump({}, {}, "c"), InputError);
  try {
    validateClump({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(5, 0, 0)}, {0.6, 0.6, 0.6}, "clump.csv");
    FAIL() << "disconnected clump accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("member 3 does not overlap"), std::string::npos) << e.what();
  }
  EXPECT_THROW(validateClump({Vec3(0, 0, 0)}, {0.0}, "c"), InputError);
}

TEST(ClumpMass, EnvelopeFillIsDeterministicAndInside) {
  PackingParams p;
  p.shape = PackingShape::Ellipsoid;
  p.semi_axes = Vec3(60e-6, 45e-6, 35e-6);
  const Clump a = clumpFillingShape(p, 10), b = clumpFillingShape(p, 10);
  ASSERT_EQ(a.radii.size(), 10u);
  EXPECT_EQ(a.centres, b.centres);
  for (std::size_t m = 0; m < a.radii.size(); ++m) EXPECT_LE(shapeClearance(p, a.centres[m]), a.radii[m] * (1 + 1e-12));
  const double Ve = 4.0 / 3.0 * kPi * p.semi_axes.prod();
  std::cout << "[clump fill] 10 spheres in a 60x45x35 um ellipsoid: volume error vs envelope " << a.volume_m3 / Ve - 1
            << "\n";
  EXPECT_LT(a.volume_m3, Ve);
  EXPECT_GT(a.volume_m3, 0.6 * Ve);
}

// Rigid-body map: AD derivatives of memberArm and eulerAngularAcceleration vs central differences.
TEST(RigidBodyMap, ArmAndEulerEquationsMatchFiniteDifferences) {
  using AD6 = AD<6>;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  Mat3 A;
  for (int i = 0; i < 9; ++i) A(i / 3, i % 3) = u(rng);
  const Mat3 I = A * A.transpose() + Mat3::Identity(), Iinv = I.inverse();
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 g(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)), w(u(rng), u(rng), u(rng)), T(u(rng), u(rng), u(rng));
    const Vec3 c(u(rng), u(rng), u(rng));
    const V3<AD6> gs = seed<6>(g, 0), ws = seed<6>(w, 3);
    const V3<AD6> arm = memberArm<AD6>(gs, c);
    const V3<AD6> acc = eulerAngularAcceleration<AD6>(I, Iinv, gs, ws, T.cast<AD6>().eval());
    auto f = [&](const Eigen::Matrix<double, 6, 1>& q) {
      Eigen::Matrix<double, 6, 1> out;
      out << memberArm<double>(q.head<3>(), c), eulerAngularAcceleration<double>(I, Iinv, q.head<3>(), q.tail<3>(), T);
      return out;
    };
    Eigen::Matrix<double, 6, 1> q;
    q << g, w;
    for (int col = 0; col < 6; ++col) {
      const double h = 1e-4;
      Eigen::Matrix<double, 6, 1> qp = q, qm = q, qp2 = q, qm2 = q;
      qp[col] += h, qm[col] -= h, qp2[col] += h / 2, qm2[col] -= h / 2;
      const Eigen::Matrix<double, 6, 1> fd = (4 * (f(qp2) - f(qm2)) / h - (f(qp) - f(qm)) / (2 * h)) / 3;
      for (int r = 0; r < 6; ++r) {
        const double ad = r < 3 ? arm[r].derivatives()[col] : acc[r - 3].derivatives()[col];
        worst = std::max(worst, std::abs(ad - fd[r]) / std::max(1.0, std::abs(fd[r])));
      }
    }
    // the energy identity of Euler's equations without torque: d/dt (1/2 w.I_w w) = w.T = 0 (checked through the
    // rotated tensor: I_w^-1 I_w = identity)
    EXPECT_LT((rotatedTensorTimes<double>(Iinv, g, rotatedTensorTimes<double>(I, g, w)) - w).norm(), 1e-12);
  }
  std::cout << "[rigid body map] max error vs central FD " << worst << "\n";
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace ibond
