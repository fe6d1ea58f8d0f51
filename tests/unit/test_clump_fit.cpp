// Acceptance 4 of issue 4: the clump of the shipped example STL (cases/shapes/lumpy_agglomerate.stl) with the
// volume fit (geometry/clump_fit.hpp): the volume error, i.e. the symmetric difference of union and shape over
// the shape volume, is below 5 % for 40 spheres and does not grow over 10, 20, 40, 80 spheres (measured: 3.61,
// 3.60, 3.59, 2.39 %: between 10 and 40 the refit barely improves on the inserted gap balls), 80 clearly below 10. The grid
// measure is checked by an independent Monte Carlo estimate (the mesh's own inside test against the spheres,
// 40 000 points uniform in the box) for 40 spheres. The greedy inscribed start is reported for comparison.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "core/packing.hpp"
#include "geometry/analytic_shapes.hpp"
#include "geometry/clump_builder.hpp"
#include "geometry/mesh_shape.hpp"
#include "geometry/stl_io.hpp"

#ifndef IBOND_SOURCE_DIR
#error "IBOND_SOURCE_DIR must point at the repository (tests/CMakeLists.txt)"
#endif

namespace ibond {
namespace {

double monteCarloSymmetricDifference(const Shape& shape, const std::vector<ClumpSphere>& spheres, int n,
                                     std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Box b = shape.boundingBox();
  const Vec3 lo = b.lo - 0.1 * b.size(), span = 1.2 * b.size();
  int differ = 0, inside = 0;
  for (int k = 0; k < n; ++k) {
    const Vec3 p = lo + Vec3(uniform01(rng), uniform01(rng), uniform01(rng)).cwiseProduct(span);
    const bool in_shape = shape.inside(p);
    bool in_union = false;
    for (const ClumpSphere& s : spheres) in_union = in_union || (p - s.x).squaredNorm() <= s.radius * s.radius;
    inside += in_shape;
    differ += in_shape != in_union;
  }
  return static_cast<double>(differ) / inside;
}

TEST(ClumpFit, ExampleStlVolumeErrorBelowFivePercentAt40AndMonotone) {
  const MeshShape shape(readStl(std::filesystem::path(IBOND_SOURCE_DIR) / "cases/shapes/lumpy_agglomerate.stl"));
  // one insertion chain to 80 spheres: its stages are the results for 5, 10, 20, 40 and 80 spheres
  std::vector<ClumpResult> stages;
  const ClumpResult c80 = buildClump(shape, 80, 100, ClumpFit::Volume, &stages);
  ASSERT_EQ(stages.size(), 5u);
  double previous = 1, ten = 0;
  for (const ClumpResult& c : stages) {
    const int n = static_cast<int>(c.spheres.size());
    const ClumpResult greedy = buildClump(shape, n, 100, ClumpFit::Inscribed);
    const double e = c.symmetricDifferenceRelative();
    std::cout << "lumpy_agglomerate.stl, " << n << " spheres: symmetric difference " << e << " (outside "
              << c.union_outside_shape_m3 / c.shape_grid_volume_m3 << ", missed "
              << c.shape_missed_m3 / c.shape_grid_volume_m3 << "); greedy inscribed "
              << greedy.symmetricDifferenceRelative() << "\n";
    EXPECT_LT(e, greedy.symmetricDifferenceRelative()) << n;
    if (n >= 10) {
      // a stage keeps the previous spheres + gap balls when the refit is worse, so the error cannot grow
      EXPECT_LE(e, previous) << n << " spheres: above the error with fewer spheres";
      previous = e;
    }
    if (n == 10) ten = e;
    if (n == 40) {
      EXPECT_LT(e, 0.05);
      const double mc = monteCarloSymmetricDifference(shape, c.spheres, 40000, 3);
      std::cout << "  Monte Carlo symmetric difference (40 000 points): " << mc << "\n";
      EXPECT_NEAR(mc, e, 0.01);
      // the command's path (40 spheres asked for) is the chain's stage
      const ClumpResult c40 = buildClump(shape, 40, 100, ClumpFit::Volume);
      ASSERT_EQ(c40.spheres.size(), 40u);
      EXPECT_EQ(c40.spheres[0].x, c.spheres[0].x);
      EXPECT_EQ(c40.symmetricDifferenceRelative(), e);
    }
  }
  EXPECT_EQ(c80.spheres.size(), 80u);
  EXPECT_LT(previous, 0.8 * ten) << "80 spheres do not improve on 10";
  std::cout << "objective evaluations of the chain to 80: " << c80.fit_evaluations << "\n";
}

TEST(ClumpFit, SphereStaysOneSphereOfTheRightRadius) {
  const double R = 50e-6;
  const ClumpResult c = buildClump(SphereShape(R), 1, 80, ClumpFit::Volume);
  ASSERT_EQ(c.spheres.size(), 1u);
  const double h = c.grid_spacing_m;
  EXPECT_LT(c.spheres[0].x.norm(), 0.5 * h);
  EXPECT_NEAR(c.spheres[0].radius, R, 0.5 * h);
  EXPECT_LT(c.symmetricDifferenceRelative(), 0.03);
}

}  // namespace
}  // namespace ibond
