// Sphere, ellipsoid and superquadric shapes: implicit function, closed-form volume, radial surface mesh.
#include "geometry/analytic_shapes.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/errors.hpp"

namespace ibond {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kAreaTheta = 400, kAreaPhi = 800;  ///< radial mesh for the surface area (relative error ~1e-5)
}  // namespace

void validateSuperquadric(const SuperquadricParams& q, const std::string& option) {
  for (int k = 0; k < 3; ++k)
    if (!(std::isfinite(q.semi_axes[k]) && q.semi_axes[k] > 0))
      throw InputError(fmt::format("{}: semi-axis {} = {} m is out of range (allowed: finite and > 0)", option,
                                   "ABC"[k], q.semi_axes[k]));
  for (const auto& [name, e] : {std::pair{"E1", q.e1}, std::pair{"E2", q.e2}})
    if (!(e >= 0.1 && e <= 4))
      throw InputError(fmt::format("{}: exponent {} = {} is out of range (allowed: 0.1 <= E <= 4)", option, name, e));
}

double superquadricImplicit(const SuperquadricParams& q, const Vec3& x) {
  const Vec3 u = x.cwiseQuotient(q.semi_axes).cwiseAbs();
  const double xy = std::pow(u.x(), 2 / q.e2) + std::pow(u.y(), 2 / q.e2);
  return std::pow(xy, q.e2 / q.e1) + std::pow(u.z(), 2 / q.e1);
}

double superquadricVolume(const SuperquadricParams& q) {
  return 2 * q.semi_axes.prod() * q.e1 * q.e2 * std::beta(q.e1 / 2 + 1, q.e1) * std::beta(q.e2 / 2, q.e2 / 2);
}

TriangleMesh radialSurfaceMesh(const SuperquadricParams& q, int n_theta, int n_phi) {
  TriangleMesh m;
  const auto surface = [&](double theta, double phi) {
    const Vec3 u(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    return Vec3(u * std::pow(superquadricImplicit(q, u), -q.e1 / 2));
  };
  m.vertices.push_back(surface(0, 0));  // north pole: index 0
  for (int i = 1; i < n_theta; ++i)
    for (int j = 0; j < n_phi; ++j) m.vertices.push_back(surface(kPi * i / n_theta, 2 * kPi * j / n_phi));
  const int south = static_cast<int>(m.vertices.size());
  m.vertices.push_back(surface(kPi, 0));
  const auto ring = [&](int i, int j) { return i == 0 ? 0 : i == n_theta ? south : 1 + (i - 1) * n_phi + j % n_phi; };
  for (int i = 0; i < n_theta; ++i)
    for (int j = 0; j < n_phi; ++j) {
      // quad (i, j) (i+1, j) (i+1, j+1) (i, j+1): theta-hat x phi-hat is the outward normal
      if (i + 1 < n_theta || i == 0) m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      if (i > 0) m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  return m;
}

SuperquadricShape::SuperquadricShape(const SuperquadricParams& q, std::string kind) : q_(q), kind_(std::move(kind)) {
  volume_ = superquadricVolume(q_);
  area_ = ibond::surfaceArea(radialSurfaceMesh(q_, kAreaTheta, kAreaPhi));
  method_ = fmt::format("radial surface mesh, {} x {} (theta, phi) cells", kAreaTheta, kAreaPhi);
}

EllipsoidShape::EllipsoidShape(const Vec3& semi_axes) : SuperquadricShape(SuperquadricParams{semi_axes, 1, 1}, "ellipsoid") {
  volume_ = 4.0 / 3.0 * kPi * semi_axes.prod();
}

SphereShape::SphereShape(double radius) : SuperquadricShape(SuperquadricParams{Vec3::Constant(radius), 1, 1}, "sphere") {
  volume_ = 4.0 / 3.0 * kPi * radius * radius * radius;
  area_ = 4 * kPi * radius * radius;
  method_ = "exact (4 pi R^2)";
}

}  // namespace ibond
