// The distance-field packing container of a Shape (shape_container.hpp).
#include "geometry/shape_container.hpp"

namespace ibond {

ShapeContainer::ShapeContainer(const Shape& shape, double h)
    : field_(shape, h), volume_(shape.volume()), box_(shape.boundingBox()) {}

Vec3 ShapeContainer::pushInside(const Vec3& c, double r) const {
  if (holds(c, r)) return c;
  const double target = r * (1 + 1e-9) + 1e-3 * field_.grid().h;
  Vec3 x = c;
  for (int it = 0; it < 8; ++it) {
    const Vec3 g = field_.gradient(x);
    const double gn = g.norm();
    if (!(gn > 1e-12)) break;
    x += (target - field_.value(x)) * g / gn;
    if (holds(x, r)) return x;
  }
  const Vec3 deep = field_.deepestPoint();
  for (int k = 1; k <= 64; ++k) {
    const Vec3 y = c + (k / 64.0) * (deep - c);
    if (holds(y, r)) return y;
  }
  return deep;
}

Vec3 ShapeContainer::randomPoint(std::mt19937_64& rng) const {
  for (;;) {
    const Vec3 u(uniform01(rng), uniform01(rng), uniform01(rng));
    const Vec3 p = box_.lo + u.cwiseProduct(box_.size());
    if (field_.value(p) > 0) return p;
  }
}

}  // namespace ibond
