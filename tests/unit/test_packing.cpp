// Tests of the random packing generator, the gap rule and the largest-cluster filter (core/packing.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/packing.hpp"

namespace ibond {
namespace {

constexpr double kPi = 3.14159265358979323846;

PackingParams sphereParams(int count, double phi, std::uint64_t seed = 1) {
  PackingParams p;
  p.shape = PackingShape::Sphere;
  p.semi_axes = Vec3(50e-6, 50e-6, 50e-6);
  p.count = count;
  p.radius_spread = 0.2;
  p.solid_fraction = phi;
  p.seed = seed;
  return p;
}

PackingParams ellipsoidParams(int count, double phi, std::uint64_t seed = 1) {
  PackingParams p = sphereParams(count, phi, seed);
  p.shape = PackingShape::Ellipsoid;
  p.semi_axes = Vec3(60e-6, 45e-6, 35e-6);
  return p;
}

double shapeVolume(const PackingParams& p) {
  const Vec3& e = p.semi_axes;
  return p.shape == PackingShape::Sphere ? 4.0 / 3.0 * kPi * std::pow(e.x(), 3) : 4.0 / 3.0 * kPi * e.prod();
}

double solidFraction(const std::vector<Particle>& ps, const PackingParams& p) {
  double v = 0;
  for (const Particle& q : ps) v += 4.0 / 3.0 * kPi * std::pow(q.radius, 3);
  return v / shapeVolume(p);
}

double minRadius(const std::vector<Particle>& ps) {
  double r = ps.at(0).radius;
  for (const Particle& q : ps) r = std::min(r, q.radius);
  return r;
}

/// Largest overlap r_i + r_j - |x_j - x_i| over all pairs (O(N^2)), 0 if none.
double bruteForceMaxOverlap(const std::vector<Particle>& ps) {
  double worst = 0;
  for (size_t i = 0; i < ps.size(); ++i)
    for (size_t j = i + 1; j < ps.size(); ++j)
      worst = std::max(worst, ps[i].radius + ps[j].radius - (ps[j].x - ps[i].x).norm());
  return worst;
}

/// Largest |D^-1 (x + r u)| - 1 over 2000 near-uniform directions u per particle (> 0: pokes out).
double sampledEllipsoidExcess(const std::vector<Particle>& ps, const Vec3& e) {
  constexpr int kDirections = 2000;
  double worst = -1;
  for (const Particle& q : ps)
    for (int k = 0; k < kDirections; ++k) {
      const double z = 1 - 2.0 * (k + 0.5) / kDirections, rho = std::sqrt(1 - z * z), phi = k * 2.399963229728653;
      const Vec3 u(rho * std::cos(phi), rho * std::sin(phi), z);
      worst = std::max(worst, (q.x + q.radius * u).cwiseQuotient(e).norm() - 1);
    }
  return worst;
}

/// Number of connected components of the bond graph (depth-first search).
int componentCount(const Agglomerate& a) {
  const size_t n = a.particles.size();
  std::vector<std::vector<int>> adj(n);
  for (const BondSpec& b : a.bonds) {
    adj.at(b.i).push_back(b.j);
    adj.at(b.j).push_back(b.i);
  }
  std::vector<bool> seen(n, false);
  int components = 0;
  for (size_t start = 0; start < n; ++start) {
    if (seen[start]) continue;
    ++components;
    std::vector<int> stack{static_cast<int>(start)};
    seen[start] = true;
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      for (int m : adj[k])
        if (!seen[m]) {
          seen[m] = true;
          stack.push_back(m);
        }
    }
  }
  return components;
}

// ------------------------------------------------------------------------------------- generatePacking

TEST(Packing, SolidFractionSphere) {
  const PackingParams p = sphereParams(400, 0.55);
  const auto ps = generatePacking(p);
  ASSERT_EQ(ps.size(), 400u);
  EXPECT_NEAR(solidFraction(ps, p), 0.55, 0.02);
  double r_max = 0;
  for (const Particle& q : ps) r_max = std::max(r_max, q.radius);
  EXPECT_LE(r_max / minRadius(ps), (1 + p.radius_spread) / (1 - p.radius_spread) * (1 + 1e-12));
  EXPECT_GT(r_max / minRadius(ps), 1.2);  // radii really are spread
}

TEST(Packing, SolidFractionEllipsoid) {
  const PackingParams p = ellipsoidParams(500, 0.52);
  const auto ps = generatePacking(p);
  ASSERT_EQ(ps.size(), 500u);
  EXPECT_NEAR(solidFraction(ps, p), 0.52, 0.02);
}

TEST(Packing, IdsAreIndices) {
  const auto ps = generatePacking(sphereParams(200, 0.5));
  for (size_t k = 0; k < ps.size(); ++k) EXPECT_EQ(ps[k].id, static_cast<long>(k));
}

TEST(Packing, AllParticlesInsideSphere) {
  const PackingParams p = sphereParams(500, 0.55);
  int outside = 0;
  for (const Particle& q : generatePacking(p))
    if (!(q.x.norm() + q.radius <= p.semi_axes.x())) ++outside;
  EXPECT_EQ(outside, 0);
}

TEST(Packing, AllParticlesInsideEllipsoid) {
  for (const Vec3& e : {Vec3(60e-6, 45e-6, 35e-6), Vec3(100e-6, 15e-6, 15e-6)}) {  // 2nd: r > a_min^2 / a_max
    PackingParams p = ellipsoidParams(300, 0.5);
    p.semi_axes = e;
    const auto ps = generatePacking(p);
    EXPECT_LE(sampledEllipsoidExcess(ps, e), 0.0) << "semi-axes " << e.transpose();
  }
}

TEST(Packing, NoOverlaps) {
  for (const PackingParams& p : {sphereParams(500, 0.57), ellipsoidParams(400, 0.55)}) {
    const auto ps = generatePacking(p);
    EXPECT_LE(bruteForceMaxOverlap(ps), 1e-3 * minRadius(ps));
  }
}

TEST(Packing, DeterministicForSeed) {
  const auto a = generatePacking(sphereParams(300, 0.55, 7));
  const auto b = generatePacking(sphereParams(300, 0.55, 7));
  const auto c = generatePacking(sphereParams(300, 0.55, 8));
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  int differ_b = 0, differ_c = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    differ_b += a[k].x != b[k].x || a[k].radius != b[k].radius;
    differ_c += a[k].x != c[k].x || a[k].radius != c[k].radius;
  }
  EXPECT_EQ(differ_b, 0);
  EXPECT_GT(differ_c, 250);
}

TEST(Packing, TargetCase1000InSphere) {
  const PackingParams p = sphereParams(1000, 0.55);  // R = 50 um, spread 0.2
  const auto ps = generatePacking(p);
  ASSERT_EQ(ps.size(), 1000u);
  EXPECT_NEAR(solidFraction(ps, p), 0.55, 1e-9);
  EXPECT_LE(bruteForceMaxOverlap(ps), 1e-4 * minRadius(ps));
}

void expectInputError(const PackingParams& p, const std::string& key) {
  try {
    generatePacking(p);
    ADD_FAILURE() << "no InputError for " << key;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(key), std::string::npos) << what;
    EXPECT_NE(what.find("allowed"), std::string::npos) << what;
  }
}

TEST(Packing, RejectsBadParameters) {
  PackingParams p = sphereParams(100, 0.5);
  p.count = 0;
  expectInputError(p, "count");
  p = sphereParams(100, 0.5);
  p.radius_spread = 1.0;
  expectInputError(p, "radius_spread");
  p.radius_spread = -0.1;
  expectInputError(p, "radius_spread");
  p = sphereParams(100, 0.0);
  expectInputError(p, "solid_fraction");
  p = sphereParams(100, 0.65);
  expectInputError(p, "solid_fraction");
  p = sphereParams(100, 0.5);
  p.semi_axes.x() = 0;
  expectInputError(p, "semi_axes");
  p = ellipsoidParams(100, 0.5);
  p.semi_axes.z() = -1e-6;
  expectInputError(p, "semi_axes");
}

TEST(Packing, JamNamesSolidFractionAndReachedValue) {
  try {
    generatePacking(sphereParams(50, 0.64));  // far above what 50 spheres in a sphere can reach
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("solid_fraction"), std::string::npos) << what;
    EXPECT_NE(what.find("jammed at solid fraction 0."), std::string::npos) << what;
  }
}

// ----------------------------------------------------------------------------------- pairsWithGapBelow

TEST(Packing, PairsWithGapBelowMatchesBruteForce) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pos(0, 40e-6), rad(0.5e-6, 2.5e-6);
  std::vector<Particle> ps(700);
  for (size_t k = 0; k < ps.size(); ++k) ps[k] = Particle{static_cast<long>(k), Vec3(pos(rng), pos(rng), pos(rng)), rad(rng)};
  for (double gap_ratio : {-0.5, 0.0, 0.05, 0.5}) {
    std::vector<std::pair<int, int>> expected;
    for (int i = 0; i < static_cast<int>(ps.size()); ++i)
      for (int j = i + 1; j < static_cast<int>(ps.size()); ++j) {
        const double sum = ps[i].radius + ps[j].radius;
        if ((ps[j].x - ps[i].x).norm() - sum < gap_ratio * sum) expected.emplace_back(i, j);
      }
    const auto got = pairsWithGapBelow(ps, gap_ratio);
    EXPECT_FALSE(expected.empty()) << gap_ratio;
    EXPECT_EQ(got, expected) << "gap_ratio " << gap_ratio;  // same pairs, same (i, j) order
  }
  EXPECT_TRUE(pairsWithGapBelow(ps, -1.0).empty());
  EXPECT_TRUE(pairsWithGapBelow({}, 0.05).empty());
}

// ---------------------------------------------------------------------------------- keepLargestCluster

TEST(Packing, KeepLargestClusterTwoComponents) {
  Agglomerate a;
  for (int k = 0; k < 7; ++k) a.particles.push_back(Particle{10 + k, Vec3(k * 1e-6, 0, 0), 0.5e-6});
  // components {1, 3, 4, 6} (largest), {0, 2}, {5}
  a.bonds = {{1, 3, 0.11e-6}, {0, 2, 0.22e-6}, {3, 4, 0.33e-6}, {6, 4, 0.44e-6}};
  EXPECT_EQ(keepLargestCluster(a), 3);
  ASSERT_EQ(a.particles.size(), 4u);
  const std::vector<long> ids{11, 13, 14, 16};
  for (size_t k = 0; k < ids.size(); ++k) EXPECT_EQ(a.particles[k].id, ids[k]);
  ASSERT_EQ(a.bonds.size(), 3u);
  EXPECT_EQ(a.bonds[0].i, 0);  // old 1 - 3
  EXPECT_EQ(a.bonds[0].j, 1);
  EXPECT_EQ(a.bonds[1].i, 1);  // old 3 - 4
  EXPECT_EQ(a.bonds[1].j, 2);
  EXPECT_EQ(a.bonds[2].i, 3);  // old 6 - 4, order inside the bond kept
  EXPECT_EQ(a.bonds[2].j, 2);
  EXPECT_DOUBLE_EQ(a.bonds[1].radius, 0.33e-6);
  EXPECT_EQ(componentCount(a), 1);
  EXPECT_EQ(keepLargestCluster(a), 0);  // idempotent
}

TEST(Packing, KeepLargestClusterEdgeCases) {
  Agglomerate empty;
  EXPECT_EQ(keepLargestCluster(empty), 0);
  Agglomerate bad;
  bad.particles.resize(2);
  bad.bonds = {{0, 2, 1e-7}};
  EXPECT_THROW(keepLargestCluster(bad), InputError);
}

// -------------------------------------------------------------------------------------- bondsByGapRule

TEST(Packing, GapRuleBondsConnectPacking) {
  const PackingParams p = sphereParams(500, 0.55);
  Agglomerate a;
  a.particles = generatePacking(p);
  a.bonds = bondsByGapRule(a.particles, 0.05, 0.5);
  ASSERT_FALSE(a.bonds.empty());
  for (const BondSpec& b : a.bonds) {
    ASSERT_LT(b.i, b.j);
    EXPECT_DOUBLE_EQ(b.radius, 0.5 * std::min(a.particles[b.i].radius, a.particles[b.j].radius));
  }
  const int removed = keepLargestCluster(a);
  EXPECT_EQ(componentCount(a), 1);
  EXPECT_LT(removed, 25);  // at most a few rattlers are lost
  const double coordination = 2.0 * static_cast<double>(a.bonds.size()) / static_cast<double>(a.particles.size());
  std::cout << "[ packing ] N = " << a.particles.size() << " (removed " << removed << "), phi = 0.55, gap_ratio 0.05: "
            << "mean coordination number " << coordination << "\n";
  RecordProperty("coordination_number", std::to_string(coordination));
  EXPECT_GT(coordination, 3.0);
}

}  // namespace
}  // namespace ibond
