// Tests of the STL reader / writer, the closedness and orientation check and the mesh inside test
// (geometry/stl_io.hpp, triangle_mesh.hpp, mesh_shape.hpp) against analytic volumes and inside sets.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/errors.hpp"
#include "core/packing.hpp"
#include "geometry/analytic_shapes.hpp"
#include "geometry/mesh_shape.hpp"
#include "geometry/stl_io.hpp"
#include "shape_fixtures.hpp"

namespace ibond {
namespace {

using test::cubeMesh;
using test::octahedronMesh;
using test::scratchDir;
using test::writeFile;

constexpr double kPi = 3.14159265358979323846;

std::string errorOf(const std::filesystem::path& p) {
  try {
    readStl(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Stl, AsciiAndBinaryOfOneMeshGiveTheSameVolume) {
  const auto dir = scratchDir("ascii_binary");
  const TriangleMesh m = radialSurfaceMesh(SuperquadricParams{Vec3(50e-6, 40e-6, 30e-6), 0.7, 1.3}, 24, 48);
  const TriangleMesh a = readStl(writeFile(dir / "m_ascii.stl", stlAsciiText(m, 1e-6)), 1e-6);
  const TriangleMesh b = readStl(writeFile(dir / "m_binary.stl", stlBinaryBytes(m, 1e-6)), 1e-6);
  EXPECT_EQ(a.triangles.size(), m.triangles.size());
  EXPECT_EQ(b.vertices.size(), m.vertices.size());
  EXPECT_NEAR(signedVolume(a), signedVolume(b), 1e-9 * signedVolume(b));
  EXPECT_NEAR(signedVolume(b), signedVolume(m), 1e-6 * signedVolume(m));  // float32 coordinates
  EXPECT_NEAR(surfaceArea(a), surfaceArea(b), 1e-9 * surfaceArea(b));
}

TEST(Stl, CubeAndOctahedronVolumeAndAreaAreAnalytic) {
  const auto dir = scratchDir("cube");
  const MeshShape cube(readStl(writeFile(dir / "cube.stl", stlBinaryBytes(cubeMesh(0.5))), 2e-5));
  EXPECT_NEAR(cube.volume(), std::pow(2e-5, 3), 1e-12 * std::pow(2e-5, 3));
  EXPECT_NEAR(cube.surfaceArea(), 6 * 4e-10, 1e-12 * 6 * 4e-10);
  const MeshShape oct(octahedronMesh(3.0));
  EXPECT_NEAR(oct.volume(), 4.0 / 3.0 * 27, 1e-12);
  EXPECT_NEAR(oct.surfaceArea(), 8 * std::sqrt(3.0) / 4 * 18, 1e-10);  // 8 equilateral triangles, edge 3 sqrt 2
}

TEST(Stl, InsideMatchesAnalyticForRandomPoints) {
  const MeshShape cube(cubeMesh(1.0));
  const MeshShape oct(octahedronMesh(1.0));
  std::mt19937_64 rng(3);
  int wrong = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 p(2.4 * uniform01(rng) - 1.2, 2.4 * uniform01(rng) - 1.2, 2.4 * uniform01(rng) - 1.2);
    wrong += cube.inside(p) != (p.cwiseAbs().maxCoeff() < 1);
    wrong += oct.inside(p) != (p.cwiseAbs().sum() < 1);
  }
  EXPECT_EQ(wrong, 0);
}

TEST(Stl, InsideIsRightWhenTheRayHitsAnEdgeOrAVertex) {
  // cube: the x-faces are split along y = z, so a ray with y = z hits a shared edge exactly
  const MeshShape cube(cubeMesh(1.0));
  for (double t : {-0.75, -0.3, 0.0, 0.4, 0.9}) {
    EXPECT_TRUE(cube.inside(Vec3(0.2, t, t))) << t;
    EXPECT_FALSE(cube.inside(Vec3(-1.5, t, t))) << t;  // the ray crosses twice, both through edges
    EXPECT_FALSE(cube.inside(Vec3(1.5, t, t))) << t;
  }
  // octahedron: rays along the x axis pass through the vertices (+-1, 0, 0), rays with y = 0 or z = 0 through edges
  const MeshShape oct(octahedronMesh(1.0));
  EXPECT_TRUE(oct.inside(Vec3(0, 0, 0)));
  EXPECT_TRUE(oct.inside(Vec3(-0.9, 0, 0)));
  EXPECT_FALSE(oct.inside(Vec3(-1.5, 0, 0)));
  EXPECT_TRUE(oct.inside(Vec3(0.1, 0.3, 0)));
  EXPECT_TRUE(oct.inside(Vec3(0.1, 0, -0.3)));
  EXPECT_FALSE(oct.inside(Vec3(-2, 0.3, 0)));
  EXPECT_FALSE(oct.inside(Vec3(0.1, 0.3, 0.7)));
}

TEST(Stl, InsideOnGridMatchesPointwiseInside) {
  const MeshShape shape(radialSurfaceMesh(SuperquadricParams{Vec3(1.0, 0.8, 0.6), 0.6, 1.4}, 20, 40));
  GridSpec g{Vec3(-1.1, -0.9, -0.7), 0.05, {45, 37, 29}};  // grid lines through mesh vertices' coordinates too
  const auto bulk = shape.insideOnGrid(g);
  long differ = 0, inside = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        differ += bulk[g.index(i, j, k)] != shape.inside(g.point(i, j, k));
        inside += bulk[g.index(i, j, k)];
      }
  EXPECT_EQ(differ, 0);
  // the point count times h^3 approximates the mesh volume
  EXPECT_NEAR(inside * std::pow(g.h, 3), shape.volume(), 0.03 * shape.volume());
}

TEST(Stl, EllipsoidMeshVolumeAndInsideAgreeWithTheAnalyticEllipsoid) {
  const Vec3 e(50e-6, 35e-6, 25e-6);
  const MeshShape mesh(radialSurfaceMesh(SuperquadricParams{e, 1, 1}, 60, 120));
  const double v = 4.0 / 3.0 * kPi * e.prod();
  EXPECT_NEAR(mesh.volume(), v, 2e-3 * v);  // inscribed polyhedron, O(h^2)
  EXPECT_LT(mesh.volume(), v);
  std::mt19937_64 rng(5);
  int wrong = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 p = Vec3(2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1).cwiseProduct(1.2 * e);
    const double f = p.cwiseQuotient(e).squaredNorm();
    if (std::abs(f - 1) > 0.01) wrong += mesh.inside(p) != (f < 1);  // away from the faceting band
  }
  EXPECT_EQ(wrong, 0);
}

TEST(Stl, MeshWithAHoleIsRejected) {
  TriangleMesh m = cubeMesh(1.0);
  m.triangles.pop_back();
  const auto dir = scratchDir("hole");
  const std::string err = errorOf(writeFile(dir / "holed.stl", stlBinaryBytes(m)));
  EXPECT_NE(err.find("holed.stl: 3 boundary edges (mesh not closed), first at vertex ("), std::string::npos) << err;
}

TEST(Stl, FlippedTriangleIsRejected) {
  TriangleMesh m = octahedronMesh(1.0);
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  const auto dir = scratchDir("flipped");
  const std::string err = errorOf(writeFile(dir / "flipped.stl", stlAsciiText(m)));
  EXPECT_NE(err.find("flipped.stl: 3 inconsistently oriented edges (two triangles use it in the same direction: a "
                     "flipped triangle), first at vertex ("),
            std::string::npos)
      << err;
}

TEST(Stl, InwardMeshIsRejected) {
  TriangleMesh m = octahedronMesh(1.0);
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  const auto dir = scratchDir("inward");
  const std::string err = errorOf(writeFile(dir / "inward.stl", stlBinaryBytes(m)));
  EXPECT_NE(err.find("inward.stl: signed volume -1.33333 m^3 is not positive"), std::string::npos) << err;
}

TEST(Stl, SyntaxAndFormatErrorsNameFileAndLine) {
  const auto dir = scratchDir("syntax");
  const std::string bad = "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 abc\n";
  EXPECT_NE(errorOf(writeFile(dir / "bad.stl", bad)).find("bad.stl:5: 'abc' is not a number"), std::string::npos);
  EXPECT_NE(errorOf(writeFile(dir / "junk.stl", std::string(100, 'x'))).find("junk.stl: not an STL file"),
            std::string::npos);
  EXPECT_NE(errorOf(dir / "missing.stl").find("missing.stl: cannot open STL file"), std::string::npos);
  // two triangles only (open)
  const std::string open = stlAsciiText(TriangleMesh{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)},
                                                     {{0, 2, 1}, {0, 1, 3}}});
  EXPECT_NE(errorOf(writeFile(dir / "open.stl", open)).find("open.stl: 4 boundary edges (mesh not closed)"),
            std::string::npos);
}

}  // namespace
}  // namespace ibond
