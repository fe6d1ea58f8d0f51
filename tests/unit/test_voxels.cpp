// Tests of the raw voxel reader and the voxel shape (geometry/voxel_shape.hpp): a voxelised sphere's volume
// within the rigorous discretisation bounds, 8 and 16 bit agree, the size check and the empty-image error.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/errors.hpp"
#include "geometry/voxel_shape.hpp"
#include "shape_fixtures.hpp"

namespace ibond {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// n^3 image, value `in` for voxel centres within radius R (voxels) of the image centre, 0 elsewhere.
std::string sphereImage(int n, double R, int bits, int in) {
  std::string bytes;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 c = Vec3(i + 0.5, j + 0.5, k + 0.5) - Vec3::Constant(n / 2.0);
        const int v = c.norm() <= R ? in : 0;
        bytes.push_back(static_cast<char>(v & 0xff));
        if (bits == 16) bytes.push_back(static_cast<char>(v >> 8));
      }
  return bytes;
}

TEST(Voxels, SphereVolumeWithinDiscretisationBounds) {
  const auto dir = test::scratchDir("voxel_sphere");
  const double S = 2.5e-6, R = 15;  // radius 15 voxels in a 40^3 image
  const auto path = test::writeFile(dir / "sphere.raw", sphereImage(40, R, 8, 200));
  const VoxelShape v(readRawVoxels(path, {40, 40, 40}, 8), S, 128, path.string());
  // every voxel whose centre is within R lies inside the ball of radius R + sqrt(3)/2 and contains ... so the
  // count is between the volumes of the balls R -+ sqrt(3)/2 (in voxels)
  const double half_diag = std::sqrt(3.0) / 2;
  const auto ball = [&](double r) { return 4.0 / 3.0 * kPi * std::pow(r * S, 3); };
  EXPECT_GT(v.volume(), ball(R - half_diag));
  EXPECT_LT(v.volume(), ball(R + half_diag));
  EXPECT_NEAR(v.volume(), ball(R), 0.02 * ball(R));  // measured: +1.35 %
  // exposed faces x 2/3: the isotropic staircase estimate
  const double area = 4 * kPi * std::pow(R * S, 2);
  std::cout << "voxel sphere R = 15 voxels: area " << v.surfaceArea() / area << " of 4 pi R^2, volume "
            << v.volume() / ball(R) << " of 4/3 pi R^3\n";
  EXPECT_NEAR(v.surfaceArea(), area, 0.05 * area);
  EXPECT_TRUE(v.inside(Vec3::Constant(20 * S)));
  EXPECT_FALSE(v.inside(Vec3(0.5 * S, 0.5 * S, 0.5 * S)));
  EXPECT_FALSE(v.inside(Vec3(-1e-9, 20 * S, 20 * S)));
  EXPECT_NEAR(v.boundingBox().size().x(), 30 * S, 1e-12);
}

TEST(Voxels, SixteenBitImageGivesTheSameShape) {
  const auto dir = test::scratchDir("voxel_16");
  const auto p8 = test::writeFile(dir / "s8.raw", sphereImage(24, 9, 8, 200));
  const auto p16 = test::writeFile(dir / "s16.raw", sphereImage(24, 9, 16, 40000));
  const VoxelShape a(readRawVoxels(p8, {24, 24, 24}, 8), 1e-6, 128, "a");
  const VoxelShape b(readRawVoxels(p16, {24, 24, 24}, 16), 1e-6, 30000, "b");
  EXPECT_EQ(a.solidVoxels(), b.solidVoxels());
  EXPECT_GT(a.solidVoxels(), 0);
  const VoxelShape c(readRawVoxels(p16, {24, 24, 24}, 16), 1e-6, 40001 - 1, "c");
  EXPECT_EQ(c.solidVoxels(), b.solidVoxels());
}

TEST(Voxels, WrongFileSizeIsRejected) {
  const auto dir = test::scratchDir("voxel_size");
  const auto path = test::writeFile(dir / "scan.raw", std::string(63999, '\1'));
  try {
    readRawVoxels(path, {40, 40, 40}, 8);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "scan.raw: file size 63999 bytes does not match --dims 40,40,40 with --bits 8 (expected 64000 bytes)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(readRawVoxels(path, {40, 40, 40}, 12), InputError);
  EXPECT_THROW(readRawVoxels(path, {0, 40, 40}, 8), InputError);
}

TEST(Voxels, EmptyImageIsRejected) {
  const VoxelImage img{{4, 4, 4}, std::vector<std::uint16_t>(64, 10)};
  try {
    VoxelShape(img, 1e-6, 128, "blank.raw");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("blank.raw: no voxel reaches --threshold 128"), std::string::npos);
  }
}

}  // namespace
}  // namespace ibond
