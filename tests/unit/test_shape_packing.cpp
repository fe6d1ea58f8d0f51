// Tests of the agglomerate builder (geometry/agglomerate_builder.hpp) and its report (io/agglomerate_report.hpp):
// STL ellipsoid vs analytic ellipsoid porosity (measured independently by Monte Carlo), the distance field,
// determinism of the written files, report values against analytic ones, and the errors naming options.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <fstream>
#include <random>
#include <sstream>

#include "core/errors.hpp"
#include "core/packing.hpp"
#include "geometry/agglomerate_builder.hpp"
#include "geometry/analytic_shapes.hpp"
#include "geometry/distance_field.hpp"
#include "geometry/mesh_shape.hpp"
#include "geometry/stl_io.hpp"
#include "geometry/voxel_shape.hpp"
#include "io/agglomerate_report.hpp"
#include "io/csv.hpp"
#include "shape_fixtures.hpp"

namespace ibond {
namespace {

constexpr double kPi = 3.14159265358979323846;

BuildParams params(double r, double porosity, std::uint64_t seed = 3) {
  BuildParams p;
  p.primary_radius_m = r;
  p.porosity = porosity;
  p.seed = seed;
  return p;
}

TEST(ShapePacking, StlEllipsoidGivesTheAnalyticEllipsoidsPorosity) {
  const Vec3 e(50e-6, 40e-6, 32e-6);
  const auto dir = test::scratchDir("stl_ellipsoid");
  const TriangleMesh m = radialSurfaceMesh(SuperquadricParams{e, 1, 1}, 48, 96);
  const MeshShape stl(readStl(test::writeFile(dir / "ellipsoid.stl", stlBinaryBytes(m))));
  const EllipsoidShape exact(e);
  const BuildParams p = params(6e-6, 0.5);
  const BuildResult a = buildAgglomerate(stl, p), b = buildAgglomerate(exact, p);
  EXPECT_FALSE(a.exact_container);
  EXPECT_TRUE(b.exact_container);
  const double pa = test::monteCarloPorosity(exact, a.agglomerate.particles, 40000, 9);
  const double pb = test::monteCarloPorosity(exact, b.agglomerate.particles, 40000, 9);
  std::cout << "porosity by Monte Carlo: STL " << pa << ", analytic " << pb << "; N " << a.agglomerate.particles.size()
            << " / " << b.agglomerate.particles.size() << "\n";
  EXPECT_NEAR(pa, pb, 0.03);
  EXPECT_NEAR(pa, 0.5, 0.03);
  EXPECT_NEAR(pb, 0.5, 0.03);
  const auto ra = agglomerateReport(stl, "stl", p, a), rb = agglomerateReport(exact, "ellipsoid", p, b);
  EXPECT_NEAR(ra["porosity"].get<double>(), rb["porosity"].get<double>(), 0.03);
  EXPECT_LT(ra["particle_volume_outside_shape_fraction"].get<double>(), 0.01);
  EXPECT_EQ(rb["particle_volume_outside_shape_fraction"].get<double>(), 0.0);
}

TEST(ShapePacking, DistanceFieldOfASphere) {
  const double R = 1.0, h = 0.05;
  const SignedDistanceField f(SphereShape(R), h);
  std::mt19937_64 rng(1);
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {
    const Vec3 p(2.4 * uniform01(rng) - 1.2, 2.4 * uniform01(rng) - 1.2, 2.4 * uniform01(rng) - 1.2);
    worst = std::max(worst, std::abs(f.value(p) - (R - p.norm())));
  }
  std::cout << "sphere distance field, h = " << h << ": largest error " << worst << " = " << worst / h << " h\n";
  EXPECT_LT(worst, h);
  EXPECT_NEAR(f.maxValue(), R, h);
  EXPECT_NEAR(f.gradient(Vec3(0.5, 0, 0)).x(), -1, 0.05);
}

TEST(ShapePacking, SameSeedGivesIdenticalFiles) {
  const SuperquadricShape shape(SuperquadricParams{Vec3(40e-6, 35e-6, 30e-6), 0.7, 1.2});
  const BuildParams p = params(6e-6, 0.5, 17);
  const auto d1 = test::scratchDir("determinism_1"), d2 = test::scratchDir("determinism_2");
  const BuildResult a = buildAgglomerate(shape, p);
  writeBuiltAgglomerate(d1 / "out", a.agglomerate, agglomerateReport(shape, "sq", p, a));
  const BuildResult b = buildAgglomerate(shape, p);
  writeBuiltAgglomerate(d2 / "out", b.agglomerate, agglomerateReport(shape, "sq", p, b));
  for (const char* f : {"particles.csv", "bonds.csv", "report.json"}) {
    EXPECT_FALSE(test::slurp(d1 / "out" / f).empty()) << f;
    EXPECT_EQ(test::slurp(d1 / "out" / f), test::slurp(d2 / "out" / f)) << f;
  }
  const BuildResult c = buildAgglomerate(shape, params(6e-6, 0.5, 18));
  EXPECT_NE(c.agglomerate.particles[0].x, a.agglomerate.particles[0].x);
  // and the case reader takes the files
  const auto ps = readParticlesCsv(d1 / "out" / "particles.csv");
  const auto bs = readBondsCsv(d1 / "out" / "bonds.csv", ps);
  EXPECT_EQ(ps.size(), a.agglomerate.particles.size());
  EXPECT_EQ(bs.size(), a.agglomerate.bonds.size());
  validateAgglomerate(Agglomerate{ps, bs, {}}, 0.02, "built");
}

TEST(ShapePacking, ReportOfASphereIsAnalytic) {
  const double R = 50e-6;
  const SphereShape shape(R);
  const BuildParams p = params(7e-6, 0.45, 7);
  const BuildResult r = buildAgglomerate(shape, p);
  const auto j = agglomerateReport(shape, "sphere", p, r);
  EXPECT_NEAR(j["shape"]["equivalent_volume_diameter_m"].get<double>(), 2 * R, 1e-12 * R);
  EXPECT_NEAR(j["shape"]["sphericity"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["shape"]["volume_m3"].get<double>(), 4.0 / 3.0 * kPi * R * R * R, 1e-25);
  // N = round(0.55 V / (4/3 pi r^3 (1 + 0.04))) = 193; the packing meets the solid fraction exactly, the
  // cluster filter may remove a few loose particles
  EXPECT_EQ(r.packed_particles, 193);
  const double porosity = j["porosity"].get<double>();
  EXPECT_GE(porosity, 0.45 - 1e-9);
  EXPECT_LT(porosity, 0.47);
  EXPECT_GT(j["cluster_filter"]["largest_cluster_fraction"].get<double>(), 0.95);
  const double z = j["coordination_number"].get<double>();
  EXPECT_NEAR(z, 2.0 * r.agglomerate.bonds.size() / r.agglomerate.particles.size(), 1e-12);
  EXPECT_GT(z, 3);
  const auto& br = j["bond_radius_m"];
  EXPECT_NEAR(br["min"].get<double>(), 0.5 * j["primary_radius_m"]["min"].get<double>(), 0.5e-6);
  EXPECT_LE(br["max"].get<double>(), 0.5 * j["primary_radius_m"]["max"].get<double>() + 1e-18);
  EXPECT_LE(br["p10"].get<double>(), br["p50"].get<double>());
  EXPECT_NEAR(j["primary_radius_m"]["mean"].get<double>(), 7e-6, 0.3e-6);
  for (int d = 0; d < 3; ++d) EXPECT_LE(j["agglomerate_bounding_box_m"]["size"][d].get<double>(), 2 * R + 1e-12);
}

TEST(ShapePacking, EllipsoidSphericityMatchesTheClosedForm) {
  const Vec3 e(1, 1, 2);  // prolate spheroid, exact area
  const double ecc = std::sqrt(0.75), area = 2 * kPi * (1 + 2 / ecc * std::asin(ecc)), v = 4.0 / 3.0 * kPi * 2;
  const auto j = shapeReport(EllipsoidShape(e), "spheroid");
  EXPECT_NEAR(j["sphericity"].get<double>(), std::cbrt(kPi) * std::pow(6 * v, 2.0 / 3.0) / area, 1e-4);
  EXPECT_NEAR(j["equivalent_volume_diameter_m"].get<double>(), 2 * std::cbrt(2.0), 1e-12);
}

TEST(ShapePacking, VoxelSphereReachesTheTargetPorosity) {
  std::vector<std::uint16_t> values;
  const int n = 30;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        values.push_back((Vec3(i + 0.5, j + 0.5, k + 0.5) - Vec3::Constant(n / 2.0)).norm() <= 13 ? 255 : 0);
  const VoxelShape shape(VoxelImage{{n, n, n}, values}, 4e-6, 128, "sphere.raw");
  const BuildParams p = params(7e-6, 0.5);
  const BuildResult r = buildAgglomerate(shape, p);
  const auto j = agglomerateReport(shape, "voxels", p, r);
  EXPECT_NEAR(j["porosity"].get<double>(), 0.5, 0.02);
  EXPECT_LT(j["particle_volume_outside_shape_fraction"].get<double>(), 0.02);
  EXPECT_NEAR(j["shape"]["sphericity"].get<double>(), 1.0, 0.06);  // the voxel area is an estimate
}

TEST(ShapePacking, ErrorsNameTheOption) {
  const SphereShape shape(50e-6);
  const auto message = [&](const BuildParams& p) {
    try {
      buildAgglomerate(shape, p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(params(7e-6, 1.2)), "--porosity = 1.2 is out of range (allowed: 0.36 <= P < 1)");
  EXPECT_EQ(message(params(-1, 0.5)), "--primary-radius = -1 is out of range (allowed: finite and > 0 m)");
  EXPECT_NE(message(params(0.3e-6, 0.5)).find("gives 2225783 particles in this shape"), std::string::npos);
  EXPECT_NE(message(params(40e-6, 0.5)).find("gives 1 particles"), std::string::npos);
  BuildParams q = params(7e-6, 0.5);
  q.bond_radius_ratio = 0;
  EXPECT_EQ(message(q), "--bond-radius-ratio = 0 is out of range (allowed: 0 < Q <= 1)");
  const std::string jam = message(params(10e-6, 0.36));
  EXPECT_NE(jam.find("--porosity = 0.36 (solid fraction 0.64): packing: solid_fraction = 0.64 is not reachable"),
            std::string::npos)
      << jam;
}

}  // namespace
}  // namespace ibond
