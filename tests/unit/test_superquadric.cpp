// Tests of the analytic shapes (geometry/analytic_shapes.hpp): the superquadric's closed-form volume against
// Monte Carlo counts of its implicit function and the volume of its radial mesh, its mesh inside test against
// the implicit function, ellipsoid / sphere special cases and the surface areas.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "core/errors.hpp"
#include "core/packing.hpp"
#include "geometry/analytic_shapes.hpp"
#include "geometry/mesh_shape.hpp"

namespace ibond {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Case {
  double e1, e2;
};

class SuperquadricVolume : public ::testing::TestWithParam<Case> {};

TEST_P(SuperquadricVolume, ClosedFormMatchesMonteCarloAndMesh) {
  const SuperquadricParams q{Vec3(3.0, 2.0, 1.5), GetParam().e1, GetParam().e2};
  const double v = superquadricVolume(q), box = 8 * q.semi_axes.prod();
  std::mt19937_64 rng(11);
  const int n = 400000;
  int hits = 0;
  for (int k = 0; k < n; ++k) {
    const Vec3 u(2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1);
    hits += superquadricImplicit(q, u.cwiseProduct(q.semi_axes)) <= 1;
  }
  const double p = static_cast<double>(hits) / n, sigma = box * std::sqrt(p * (1 - p) / n);
  EXPECT_NEAR(box * p, v, 4 * sigma) << "sigma " << sigma;
  // the radial mesh has its vertices on the surface: for a convex body (e1, e2 <= 2) an inscribed polyhedron,
  // slightly smaller; in any case converging
  const TriangleMesh m = radialSurfaceMesh(q, 200, 400);
  if (q.e1 <= 2 && q.e2 <= 2) EXPECT_LT(signedVolume(m), v);
  EXPECT_NEAR(signedVolume(m), v, 3e-3 * v);
}

INSTANTIATE_TEST_SUITE_P(Exponents, SuperquadricVolume,
                         ::testing::Values(Case{1, 1}, Case{0.5, 0.3}, Case{1.5, 2}, Case{0.2, 0.2}, Case{2.5, 0.8}));

TEST(Superquadric, SpecialCasesOfTheClosedForm) {
  const Vec3 e(3.0, 2.0, 1.5);
  EXPECT_NEAR(superquadricVolume({e, 1, 1}), 4.0 / 3.0 * kPi * e.prod(), 1e-12);
  EXPECT_NEAR(superquadricVolume({e, 2, 2}), 8 * e.prod() / 6, 1e-12);  // octahedron |x|/a + |y|/b + |z|/c <= 1
  EXPECT_NEAR(superquadricVolume({e, 0.1, 0.1}), 8 * e.prod(), 0.05 * 8 * e.prod());  // close to the box
}

TEST(Superquadric, MeshInsideAgreesWithTheImplicitFunction) {
  const SuperquadricParams q{Vec3(3.0, 2.0, 1.5), 0.6, 1.7};
  const MeshShape mesh(radialSurfaceMesh(q, 120, 240));
  const SuperquadricShape shape(q);
  std::mt19937_64 rng(2);
  int checked = 0, wrong = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 p = Vec3(2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1).cwiseProduct(q.semi_axes);
    const double f = superquadricImplicit(q, p);
    EXPECT_EQ(shape.inside(p), f <= 1);
    if (std::abs(f - 1) < 0.02) continue;  // the faceting band of the mesh
    ++checked;
    wrong += mesh.inside(p) != (f < 1);
  }
  EXPECT_GT(checked, 15000);
  EXPECT_EQ(wrong, 0);
}

TEST(Superquadric, SurfaceAreas) {
  EXPECT_NEAR(SphereShape(2.0).surfaceArea(), 16 * kPi, 1e-12);
  // the radial mesh of a sphere (ellipsoid with equal axes) converges to 4 pi R^2
  EXPECT_NEAR(EllipsoidShape(Vec3::Constant(2.0)).surfaceArea(), 16 * kPi, 1e-4 * 16 * kPi);
  // prolate spheroid a = b = 1, c = 2: A = 2 pi a^2 (1 + c / (a e) asin e), e = sqrt(1 - a^2 / c^2)
  const double ecc = std::sqrt(1 - 0.25), exact = 2 * kPi * (1 + 2 / ecc * std::asin(ecc));
  EXPECT_NEAR(EllipsoidShape(Vec3(1, 1, 2)).surfaceArea(), exact, 1e-4 * exact);
  // cube-like superquadric (convex): between the isoperimetric bound (36 pi V^2)^(1/3) and the area 24 of the
  // enclosing box (a convex body inside a convex body has the smaller area); the mesh area has converged
  const SuperquadricParams boxy{Vec3::Constant(1.0), 0.1, 0.1};
  const SuperquadricShape shape(boxy);
  const double a = shape.surfaceArea(), v = shape.volume();
  std::cout << "superquadric e = 0.1: area " << a << ", volume " << v << "\n";
  EXPECT_LT(a, 24);
  EXPECT_GT(a, std::cbrt(36 * kPi * v * v));
  EXPECT_NEAR(surfaceArea(radialSurfaceMesh(boxy, 200, 400)), a, 5e-3 * a);
}

TEST(Superquadric, RejectsBadParameters) {
  EXPECT_THROW(validateSuperquadric({Vec3(1, 1, 1), 0.05, 1}, "--superquadric"), InputError);
  EXPECT_THROW(validateSuperquadric({Vec3(1, -1, 1), 1, 1}, "--superquadric"), InputError);
  try {
    validateSuperquadric({Vec3(1, 1, 1), 1, 5}, "--superquadric");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--superquadric: exponent E2 = 5 is out of range (allowed: 0.1 <= E <= 4)");
  }
}

}  // namespace
}  // namespace ibond
