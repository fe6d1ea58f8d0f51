// Any Shape as a PackingContainer (core/packing.hpp) through its signed distance field: clearance = the
// interpolated field, a centre outside is moved along the field gradient until its ball fits (fallback:
// towards the deepest point of the field), random points by rejection from the bounding box.
#pragma once
#include "core/packing.hpp"
#include "geometry/distance_field.hpp"
#include "geometry/shape.hpp"

namespace ibond {

class ShapeContainer final : public PackingContainer {
 public:
  /// The field has spacing h [m]; the volume is the shape's own (exact for meshes and analytic shapes).
  ShapeContainer(const Shape& shape, double h);

  double volume() const override { return volume_; }
  double clearance(const Vec3& c) const override { return field_.value(c); }
  bool holds(const Vec3& c, double r) const override { return field_.value(c) >= r; }
  Vec3 pushInside(const Vec3& c, double r) const override;
  Vec3 randomPoint(std::mt19937_64& rng) const override;
  double largestBallRadius() const override { return field_.maxValue(); }
  std::string largestBallName() const override { return "largest inscribed radius of the distance field"; }

  const SignedDistanceField& field() const { return field_; }

 private:
  SignedDistanceField field_;
  double volume_;
  Box box_;
};

}  // namespace ibond
