// Analytic shapes centred at the origin: sphere (radius R), ellipsoid (semi-axes a, b, c) and superquadric
// (superellipsoid, Barr 1981) with semi-axes a, b, c and exponents e1 (along z) and e2 (in the x-y plane):
//   F(x) = (|x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) <= 1   (inside),
//   V = 2 a b c e1 e2 B(e1/2 + 1, e1) B(e2/2, e2/2)   (B the Beta function; e1 = e2 = 1: the ellipsoid).
// F(t x) = t^(2/e1) F(x), so the surface point along a unit direction u is u F(u)^(-e1/2) (star-shaped):
// the surface area of the ellipsoid and the superquadric is the area of this radial mesh on a fine
// (theta, phi) grid (radialSurfaceMesh), the sphere's is 4 pi R^2.
#pragma once
#include "geometry/shape.hpp"
#include "geometry/triangle_mesh.hpp"

namespace ibond {

struct SuperquadricParams {
  Vec3 semi_axes{1, 1, 1};  ///< a, b, c [m]
  double e1 = 1, e2 = 1;    ///< exponents, 0.1 <= e <= 4 (1, 1: ellipsoid; -> 0: box; 2: octahedron)
};

/// Throws InputError naming `option` when a semi-axis is not finite and > 0 or an exponent is outside [0.1, 4].
void validateSuperquadric(const SuperquadricParams& q, const std::string& option);

/// F(x) of the header (1 on the surface).
double superquadricImplicit(const SuperquadricParams& q, const Vec3& x);
/// The closed form of the header.
double superquadricVolume(const SuperquadricParams& q);
/// Closed outward mesh of the surface: the UV sphere with n_theta rings and n_phi sectors mapped radially.
TriangleMesh radialSurfaceMesh(const SuperquadricParams& q, int n_theta, int n_phi);

class SuperquadricShape : public Shape {
 public:
  explicit SuperquadricShape(const SuperquadricParams& q, std::string kind = "superquadric");
  bool inside(const Vec3& p) const override { return superquadricImplicit(q_, p) <= 1; }
  Box boundingBox() const override { return Box{-q_.semi_axes, q_.semi_axes}; }
  double volume() const override { return volume_; }
  double surfaceArea() const override { return area_; }
  std::string surfaceAreaMethod() const override { return method_; }
  std::string kind() const override { return kind_; }
  const SuperquadricParams& params() const { return q_; }

 protected:
  SuperquadricParams q_;
  std::string kind_, method_;
  double volume_ = 0, area_ = 0;
};

class EllipsoidShape final : public SuperquadricShape {
 public:
  explicit EllipsoidShape(const Vec3& semi_axes);
  bool inside(const Vec3& p) const override { return p.cwiseQuotient(q_.semi_axes).squaredNorm() <= 1; }
};

class SphereShape final : public SuperquadricShape {
 public:
  explicit SphereShape(double radius);
  bool inside(const Vec3& p) const override { return p.squaredNorm() <= q_.semi_axes.x() * q_.semi_axes.x(); }
};

}  // namespace ibond
