// Signed distance field of a Shape sampled on a regular grid (positive inside, [m]), from the inside test at
// the grid points and the exact Euclidean distance transform of Felzenszwalb & Huttenlocher (2012) of the
// inside and the outside point sets: d(p) = +(distance to the nearest outside point - h/2) at inside points,
// -(distance to the nearest inside point - h/2) at outside points. The surface lies between neighbouring
// inside and outside points, so |d - true signed distance| <= ~h. Trilinear interpolation between points.
#pragma once
#include <vector>

#include "geometry/shape.hpp"

namespace ibond {

/// Squared Euclidean distance (in grid units) of every point to the nearest point with feature[k] != 0;
/// a very large value when there is no feature point.
std::vector<double> squaredDistanceTransform(const std::vector<std::uint8_t>& feature, const std::array<int, 3>& n);

class SignedDistanceField {
 public:
  /// Grid of spacing h covering the shape's bounding box with two points of margin on every side.
  SignedDistanceField(const Shape& shape, double h);

  /// Trilinear interpolation; outside the grid: the value at the nearest grid point minus the distance to it.
  double value(const Vec3& p) const;
  /// Central-difference gradient of value() with step h / 2.
  Vec3 gradient(const Vec3& p) const;

  const GridSpec& grid() const { return g_; }
  const std::vector<double>& values() const { return d_; }
  const std::vector<std::uint8_t>& insideMask() const { return in_; }
  double maxValue() const { return max_value_; }
  const Vec3& deepestPoint() const { return deepest_; }

 private:
  GridSpec g_;
  std::vector<std::uint8_t> in_;
  std::vector<double> d_;
  double max_value_ = 0;
  Vec3 deepest_{0, 0, 0};
};

}  // namespace ibond
