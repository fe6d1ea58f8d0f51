// Cell-list neighbour search (core/neighbour_list.hpp) against a brute-force O(N^2) search: the pair set of
// |x_j - x_i| - r_i - r_j < gap must be identical on random polydisperse clouds (radii 0.2-1.8 r, one cloud with a
// particle 20x larger, which enlarges the cells), on dense generated packings (radius_spread 0.5) and at negative
// gaps (overlaps only), for several seeds each; plus the degenerate inputs (empty, one particle, coincident centres)
// and the input errors.
#include <gtest/gtest.h>

#include <iostream>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/neighbour_list.hpp"
#include "core/packing.hpp"

namespace ibond {
namespace {

using Pairs = std::vector<std::pair<int, int>>;

Pairs bruteForce(const std::vector<Vec3>& x, const std::vector<double>& r, double gap) {
  Pairs out;
  for (int i = 0; i < static_cast<int>(x.size()); ++i)
    for (int j = i + 1; j < static_cast<int>(x.size()); ++j)
      if ((x[j] - x[i]).norm() - r[i] - r[j] < gap) out.emplace_back(i, j);
  return out;
}

struct Cloud {
  std::vector<Vec3> x;
  std::vector<double> r;
};

/// n centres uniform in a cube of edge L, radii uniform in [0.2, 1.8] r0; optionally one particle of 20 r0.
Cloud randomCloud(std::uint64_t seed, int n, double r0, double L, bool giant) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Cloud c;
  for (int k = 0; k < n; ++k) {
    c.x.emplace_back(L * u(rng), L * u(rng), L * u(rng));
    c.r.push_back(r0 * (0.2 + 1.6 * u(rng)));
  }
  if (giant) c.r[n / 2] = 20 * r0;
  return c;
}

TEST(NeighbourList, EqualsBruteForceOnRandomPolydisperseClouds) {
  const double r0 = 7e-6;
  long pairs = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed)
    for (bool giant : {false, true})
      for (double gap_ratio : {-0.3, 0.0, 0.1, 0.5, 2.0}) {
        const Cloud c = randomCloud(seed, 600, r0, 60 * r0, giant);
        const Pairs want = bruteForce(c.x, c.r, gap_ratio * r0);
        const Pairs got = pairsWithGapBelowDistance(c.x, c.r, gap_ratio * r0);
        EXPECT_EQ(got, want) << "seed " << seed << " giant " << giant << " gap " << gap_ratio << " r";
        pairs += static_cast<long>(want.size());
      }
  std::cout << "[neighbour list] random clouds: " << pairs << " pairs, all equal to brute force\n";
  EXPECT_GT(pairs, 1000);  // the comparison is not vacuous
}

TEST(NeighbourList, EqualsBruteForceOnDensePackings) {
  long pairs = 0;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    PackingParams p;
    p.semi_axes = Vec3(50e-6, 50e-6, 50e-6);
    p.count = 300;
    p.radius_spread = 0.5;
    p.solid_fraction = 0.5;
    p.seed = seed;
    const std::vector<Particle> ps = generatePacking(p);
    std::vector<Vec3> x;
    std::vector<double> r;
    double rmean = 0;
    for (const Particle& q : ps) x.push_back(q.x), r.push_back(q.radius), rmean += q.radius / ps.size();
    for (double s : {-0.01, 0.0, 0.25, 0.5, 1.0}) {
      const Pairs want = bruteForce(x, r, s * rmean);
      EXPECT_EQ(pairsWithGapBelowDistance(x, r, s * rmean), want) << "seed " << seed << " skin " << s;
      pairs += static_cast<long>(want.size());
    }
  }
  std::cout << "[neighbour list] dense packings: " << pairs << " pairs, all equal to brute force\n";
  EXPECT_GT(pairs, 1000);
}

TEST(NeighbourList, DegenerateInputsAndErrors) {
  EXPECT_TRUE(pairsWithGapBelowDistance({}, {}, 1.0).empty());
  EXPECT_TRUE(pairsWithGapBelowDistance({Vec3(0, 0, 0)}, {1.0}, 1.0).empty());
  const std::vector<Vec3> same(5, Vec3(1, 2, 3));
  EXPECT_EQ(pairsWithGapBelowDistance(same, std::vector<double>(5, 1.0), 0.0).size(), 10u);  // all coincide
  EXPECT_TRUE(pairsWithGapBelowDistance(same, std::vector<double>(5, 1.0), -2.0).empty());   // cut-off 0
  EXPECT_THROW(pairsWithGapBelowDistance({Vec3(0, 0, 0)}, {-1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(pairsWithGapBelowDistance({Vec3(NAN, 0, 0)}, {1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(pairsWithGapBelowDistance({Vec3(0, 0, 0)}, {1.0, 2.0}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace ibond
