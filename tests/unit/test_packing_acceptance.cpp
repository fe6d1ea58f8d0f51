// Acceptance 3 of issue 4 on three shapes: the analytic sphere (exact container), a superquadric (distance-field
// container) and the shipped example STL (cases/shapes/lumpy_agglomerate.stl, distance-field container):
//   - porosity within +-0.02 of the target, measured independently by Monte Carlo (60 000 points uniform in the
//     shape by its own inside test, a point is solid when it lies in any particle) and by the report's volume sum;
//   - all particles inside: 400 points on every particle's surface (Fibonacci sphere) are tested with the shape's
//     inside test; a point outside is allowed only within the distance-field error (the field spacing h, README):
//     its depth outside is measured by bisection along the segment to the particle centre;
//   - one connected cluster (bonds of the result, breadth-first search);
//   - same seed -> byte-identical particles.csv, bonds.csv, report.json; different seed -> different files.
// Acceptance 2 (voxel import): a voxelised ellipsoid's volume equals the analytic one within the voxel error
// (|V_vox - V| <= A h sqrt(3)/2: every voxel the surface does not cut is classified right), and the packing in it
// passes the checks above (target porosity 0.55).
// Targets: 0.45 (sphere), 0.5 (superquadric, example STL). The irregular shapes jam near 0.46 at N ~ 100 (README),
// so 0.5 is what the packing honestly reaches there.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "core/packing.hpp"
#include "geometry/agglomerate_builder.hpp"
#include "geometry/analytic_shapes.hpp"
#include "geometry/mesh_shape.hpp"
#include "geometry/stl_io.hpp"
#include "geometry/voxel_shape.hpp"
#include "io/agglomerate_report.hpp"
#include "shape_fixtures.hpp"

#ifndef IBOND_SOURCE_DIR
#error "IBOND_SOURCE_DIR must point at the repository (tests/CMakeLists.txt)"
#endif

namespace ibond {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Largest depth [m] by which a particle's surface leaves the shape (0 when all 400 surface points are inside).
double deepestPokeOut(const Shape& shape, const std::vector<Particle>& ps, int* centres_outside) {
  const int m = 400;
  const double golden = kPi * (3 - std::sqrt(5.0));
  double worst = 0;
  *centres_outside = 0;
  for (const Particle& q : ps) {
    if (!shape.inside(q.x)) ++*centres_outside;
    for (int k = 0; k < m; ++k) {
      const double z = 1 - (2 * k + 1.0) / m, rho = std::sqrt(1 - z * z), phi = golden * k;
      const Vec3 s = q.x + q.radius * Vec3(rho * std::cos(phi), rho * std::sin(phi), z);
      if (shape.inside(s)) continue;
      double lo = 0, hi = 1;  // fraction along centre -> s: inside at lo, outside at hi
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        (shape.inside(q.x + mid * (s - q.x)) ? lo : hi) = mid;
      }
      worst = std::max(worst, (1 - lo) * q.radius);
    }
  }
  return worst;
}

bool connected(const Agglomerate& a) {
  const std::vector<int> c = clusterSizes(a);
  return c.size() == 1 && c[0] == static_cast<int>(a.particles.size());
}

void checkShape(const Shape& shape, const std::string& name, double r, double porosity, const std::string& tag) {
  BuildParams p;
  p.primary_radius_m = r;
  p.porosity = porosity;
  p.seed = 5;
  const BuildResult a = buildAgglomerate(shape, p);
  const auto report = agglomerateReport(shape, name, p, a);
  const double mc = test::monteCarloPorosity(shape, a.agglomerate.particles, 60000, 11);
  const double sigma = std::sqrt(mc * (1 - mc) / 60000);
  int centres_out = 0;
  const double poke = deepestPokeOut(shape, a.agglomerate.particles, &centres_out);
  std::cout << name << ": N = " << a.agglomerate.particles.size() << " (packed " << a.packed_particles
            << "), porosity report " << report["porosity"].get<double>() << ", Monte Carlo " << mc << " +- " << sigma
            << " (target " << porosity << "); deepest poke-out " << poke << " m = " << poke / r
            << " r (field spacing " << a.field_spacing_m << " m); clusters before the filter " << a.clusters.size()
            << "\n";
  EXPECT_NEAR(report["porosity"].get<double>(), porosity, 0.02) << name;
  EXPECT_NEAR(mc, porosity, 0.02) << name;
  EXPECT_EQ(centres_out, 0) << name;
  // exact container: no poke-out beyond round-off; distance field: within its error bound h
  EXPECT_LE(poke, a.exact_container ? 1e-9 * r : a.field_spacing_m) << name;
  EXPECT_TRUE(connected(a.agglomerate)) << name;

  const auto d1 = test::scratchDir(tag + "_1"), d2 = test::scratchDir(tag + "_2"), d3 = test::scratchDir(tag + "_3");
  writeBuiltAgglomerate(d1, a.agglomerate, report);
  const BuildResult b = buildAgglomerate(shape, p);
  writeBuiltAgglomerate(d2, b.agglomerate, agglomerateReport(shape, name, p, b));
  BuildParams q = p;
  q.seed = 6;
  const BuildResult c = buildAgglomerate(shape, q);
  writeBuiltAgglomerate(d3, c.agglomerate, agglomerateReport(shape, name, q, c));
  for (const char* f : {"particles.csv", "bonds.csv", "report.json"}) {
    EXPECT_FALSE(test::slurp(d1 / f).empty()) << name << " " << f;
    EXPECT_EQ(test::slurp(d1 / f), test::slurp(d2 / f)) << name << " " << f << ": same seed, different file";
    EXPECT_NE(test::slurp(d1 / f), test::slurp(d3 / f)) << name << " " << f << ": different seed, same file";
  }
}

TEST(PackingAcceptance, Sphere) { checkShape(SphereShape(50e-6), "sphere", 7e-6, 0.45, "acc_sphere"); }

TEST(PackingAcceptance, Superquadric) {
  checkShape(SuperquadricShape(SuperquadricParams{Vec3(50e-6, 40e-6, 35e-6), 0.7, 1.3}), "superquadric", 7e-6, 0.5,
             "acc_superquadric");
}

TEST(PackingAcceptance, ExampleStl) {
  const MeshShape shape(readStl(std::filesystem::path(IBOND_SOURCE_DIR) / "cases/shapes/lumpy_agglomerate.stl"));
  checkShape(shape, "lumpy_agglomerate.stl", 8e-6, 0.5, "acc_stl");
}

TEST(PackingAcceptance, VoxelisedEllipsoid) {
  constexpr double kPi = 3.14159265358979323846;
  const int n = 48;
  const double h = 2.5e-6, a = 22, b = 17, c = 14;  // semi-axes in voxels
  std::string bytes;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 x = Vec3(i + 0.5, j + 0.5, k + 0.5) - Vec3::Constant(n / 2.0);
        const double q = std::pow(x.x() / a, 2) + std::pow(x.y() / b, 2) + std::pow(x.z() / c, 2);
        bytes.push_back(static_cast<char>(q <= 1 ? 200 : 0));
      }
  const auto dir = test::scratchDir("voxel_ellipsoid");
  const auto path = test::writeFile(dir / "ellipsoid.raw", bytes);
  const VoxelShape v(readRawVoxels(path, {n, n, n}, 8), h, 128, path.string());
  const double V = 4.0 / 3.0 * kPi * a * b * c * h * h * h;
  // ellipsoid area by Thomsen's formula (error < 1.1 %), with 10 % margin for the bound
  const double p = 1.6075, A = 4 * kPi * std::pow((std::pow(a * b, p) + std::pow(a * c, p) + std::pow(b * c, p)) / 3, 1 / p) * h * h;
  std::cout << "voxel ellipsoid: volume " << v.volume() / V << " of the analytic, bound " << 1.1 * A * h * std::sqrt(3.0) / 2 / V << "\n";
  EXPECT_NEAR(v.volume(), V, 1.1 * A * h * std::sqrt(3.0) / 2);
  EXPECT_NEAR(v.volume(), V, 0.01 * V);  // measured: +0.09 %
  checkShape(v, "voxel ellipsoid", 6e-6, 0.55, "acc_voxel");
}

}  // namespace
}  // namespace ibond
