// Tests of the greedy inscribed-sphere clump (geometry/clump_builder.hpp): a sphere is one sphere, the union of
// two balls is found back as its two balls, the volume error of an ellipsoid falls with N, and nothing sticks out.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/errors.hpp"
#include "geometry/analytic_shapes.hpp"
#include "geometry/clump_builder.hpp"

namespace ibond {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Union of two balls (a known clump), volume by inclusion-exclusion of the lens.
class TwoBalls final : public Shape {
 public:
  TwoBalls(Vec3 c1, double r1, Vec3 c2, double r2) : c1_(c1), c2_(c2), r1_(r1), r2_(r2) {}
  bool inside(const Vec3& p) const override {
    return (p - c1_).squaredNorm() <= r1_ * r1_ || (p - c2_).squaredNorm() <= r2_ * r2_;
  }
  Box boundingBox() const override {
    return Box{(c1_ - Vec3::Constant(r1_)).cwiseMin(c2_ - Vec3::Constant(r2_)),
               (c1_ + Vec3::Constant(r1_)).cwiseMax(c2_ + Vec3::Constant(r2_))};
  }
  double volume() const override {
    const double d = (c2_ - c1_).norm(), R = r1_, r = r2_;
    const double lens = kPi * std::pow(R + r - d, 2) * (d * d + 2 * d * r - 3 * r * r + 2 * d * R + 6 * r * R - 3 * R * R) / (12 * d);
    return 4.0 / 3.0 * kPi * (R * R * R + r * r * r) - lens;
  }
  double surfaceArea() const override { return 1; }
  std::string surfaceAreaMethod() const override { return "not needed"; }
  std::string kind() const override { return "two balls"; }

 private:
  Vec3 c1_, c2_;
  double r1_, r2_;
};

TEST(Clump, SphereIsOneSphere) {
  const double R = 50e-6;
  const ClumpResult c = buildClump(SphereShape(R), 1, 80);
  ASSERT_EQ(c.spheres.size(), 1u);
  const double h = c.grid_spacing_m;
  EXPECT_LT(c.spheres[0].x.norm(), h);
  EXPECT_NEAR(c.spheres[0].radius, R, h);
  const double v = 4.0 / 3.0 * kPi * R * R * R;
  EXPECT_NEAR(c.union_volume_m3, v, 3 * h / R * v);
}

TEST(Clump, TwoBallsAreFoundBack) {
  const TwoBalls shape(Vec3(0, 0, 0), 30e-6, Vec3(40e-6, 0, 0), 20e-6);
  const ClumpResult c = buildClump(shape, 2, 120);
  ASSERT_EQ(c.spheres.size(), 2u);
  const double h = c.grid_spacing_m;
  EXPECT_NEAR(c.spheres[0].radius, 30e-6, 1.5 * h);
  EXPECT_LT(c.spheres[0].x.norm(), 1.5 * h);
  // the second sphere: the largest uncovered inscribed ball lies in the small lobe, near its centre
  EXPECT_GT(c.spheres[1].radius, 15e-6);
  EXPECT_LT((c.spheres[1].x - Vec3(40e-6, 0, 0)).norm(), 0.3 * 20e-6);
  const double v = shape.volume();
  EXPECT_NEAR(c.union_volume_m3, v, 0.08 * v);
  EXPECT_LT(c.union_outside_shape_m3, 0.01 * v);
}

TEST(Clump, EllipsoidVolumeErrorFallsWithTheNumberOfSpheres) {
  const EllipsoidShape shape(Vec3(60e-6, 30e-6, 20e-6));
  double previous = 1;
  for (int n : {1, 4, 16, 64}) {
    const ClumpResult c = buildClump(shape, n, 100);
    const double error = (shape.volume() - c.union_volume_m3) / shape.volume();
    std::cout << "ellipsoid 60 x 30 x 20 um, " << n << " spheres: volume error " << error << "\n";
    EXPECT_LE(error, previous + 1e-12) << n;
    EXPECT_LT(c.union_outside_shape_m3, 0.01 * shape.volume());
    previous = error;
  }
  EXPECT_LT(previous, 0.25);
}

TEST(Clump, RejectsBadCounts) {
  EXPECT_THROW(buildClump(SphereShape(1), 0, 50), InputError);
  EXPECT_THROW(buildClump(SphereShape(1), 5, 8), InputError);
}

}  // namespace
}  // namespace ibond
