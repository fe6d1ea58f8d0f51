// Acceptance 1 of issue 4: the mesh inside test (geometry/mesh_shape.hpp: ray crossing count with simulation of
// simplicity at ties) against an independent method on the same mesh, the generalised winding number
// w(p) = sum of the triangles' solid angles / 4 pi (Van Oosterom & Strackee 1983; Jacobson et al. 2013), which is
// 1 inside and 0 outside a closed outward mesh. 10^5 points per mesh, on an icosphere (subdivided icosahedron,
// 1 280 triangles) and a torus (48 x 24 quads, 2 304 triangles), both generated here:
//   - 40 000 uniform in the box (10 % margin),
//   - 50 000 near the surface: a random point of a random triangle moved along its normal by +-size 10^-u,
//     u uniform in [1, 8], so that many points sit 1e-6 .. 1e-8 of the size from the surface,
//   - 10 000 on rays through mesh vertices (y, z of a vertex, random x): the tie cases of the ray test.
// A disagreement is allowed only when the point lies within 1e-6 of the size of the mesh (point-triangle distance,
// computed by brute force over all triangles); the test counts every such point and fails on any farther one.
// The points farther than the faceting band from the analytic surface are also checked against the analytic
// implicit function (sphere / torus), so that a wrongly built mesh cannot pass by agreeing with itself.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <random>

#include "core/packing.hpp"
#include "geometry/mesh_shape.hpp"
#include "geometry/triangle_mesh.hpp"

namespace ibond {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Icosahedron subdivided `levels` times, vertices projected on the sphere of radius R (outward).
TriangleMesh icosphere(double R, int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh m;
  m.vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (Vec3& v : m.vertices) v = R * v.normalized();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back(R * (m.vertices[a] + m.vertices[b]).normalized());
      return mid[key] = static_cast<int>(m.vertices.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : m.triangles) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.insert(next.end(), {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
    }
    m.triangles = next;
  }
  return m;
}

/// Torus about z, tube centre radius Rc, tube radius a: nu x nv quads split into two triangles, outward.
TriangleMesh torus(double Rc, double a, int nu, int nv) {
  TriangleMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * kPi * i / nu, v = 2 * kPi * j / nv;
      m.vertices.emplace_back((Rc + a * std::cos(v)) * std::cos(u), (Rc + a * std::cos(v)) * std::sin(u),
                              a * std::sin(v));
    }
  auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      // (u, v) is right-handed with the outward normal: d/du x d/dv points out of the tube
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

/// Generalised winding number of a closed mesh at p.
double windingNumber(const TriangleMesh& m, const Vec3& p) {
  double sum = 0;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]] - p, b = m.vertices[t[1]] - p, c = m.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    sum += 2 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
  }
  return sum / (4 * kPi);
}

/// Distance from p to triangle (a, b, c) (Ericson, Real-Time Collision Detection, 5.1.5).
double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double den = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * den) + ac * (vc * den))).norm();
}

double meshDistance(const TriangleMesh& m, const Vec3& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles)
    d = std::min(d, pointTriangleDistance(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]));
  return d;
}

struct Tally {
  int points = 0, inside = 0, disagreements = 0, far_disagreements = 0, analytic_checked = 0, analytic_wrong = 0;
  double min_distance_seen = std::numeric_limits<double>::infinity();
};

/// analytic(p): signed distance-like value of the exact shape (> 0 inside); band: faceting band of the mesh.
template <class Analytic>
Tally classify(const TriangleMesh& mesh, Analytic analytic, double band, std::uint64_t seed) {
  checkClosedOutward(mesh, "test mesh");
  const MeshShape shape(mesh);
  const Box box = shape.boundingBox();
  const double size = box.size().maxCoeff();
  std::mt19937_64 rng(seed);
  std::vector<Vec3> pts;
  const Vec3 lo = box.lo - 0.1 * box.size(), span = 1.2 * box.size();
  for (int k = 0; k < 40000; ++k)
    pts.push_back(lo + Vec3(uniform01(rng), uniform01(rng), uniform01(rng)).cwiseProduct(span));
  const int nt = static_cast<int>(mesh.triangles.size());
  for (int k = 0; k < 50000; ++k) {
    const auto& t = mesh.triangles[std::min(nt - 1, static_cast<int>(uniform01(rng) * nt))];
    double s = uniform01(rng), r = uniform01(rng);
    if (s + r > 1) s = 1 - s, r = 1 - r;
    const Vec3 a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    const double off = size * std::pow(10.0, -1 - 7 * uniform01(rng)) * (uniform01(rng) < 0.5 ? -1 : 1);
    pts.push_back(a + s * (b - a) + r * (c - a) + off * n);
  }
  const int nv = static_cast<int>(mesh.vertices.size());
  for (int k = 0; k < 10000; ++k) {
    const Vec3& v = mesh.vertices[std::min(nv - 1, static_cast<int>(uniform01(rng) * nv))];
    pts.emplace_back(lo.x() + span.x() * uniform01(rng), v.y(), v.z());
  }
  Tally tl;
  for (const Vec3& p : pts) {
    ++tl.points;
    const bool ray = shape.inside(p);
    const double w = windingNumber(mesh, p);
    tl.inside += ray;
    if (ray != (w > 0.5)) {
      ++tl.disagreements;
      const double d = meshDistance(mesh, p);
      tl.min_distance_seen = std::min(tl.min_distance_seen, d);
      if (d > 1e-6 * size) {
        ++tl.far_disagreements;
        ADD_FAILURE() << "point (" << p.transpose() << ") at " << d / size << " of the size from the mesh: ray "
                      << ray << ", winding number " << w;
      }
    }
    const double f = analytic(p);
    if (std::abs(f) > band) {
      ++tl.analytic_checked;
      tl.analytic_wrong += ray != (f > 0);
    }
  }
  return tl;
}

void expectAgreement(const char* name, const Tally& t, int min_checked) {
  std::cout << name << ": " << t.points << " points, " << t.inside << " inside, " << t.disagreements
            << " disagreements with the winding number (" << t.far_disagreements
            << " farther than 1e-6 size from the mesh), " << t.analytic_checked << " checked against the analytic shape, "
            << t.analytic_wrong << " wrong\n";
  EXPECT_EQ(t.points, 100000) << name;
  EXPECT_EQ(t.far_disagreements, 0) << name;
  EXPECT_EQ(t.analytic_wrong, 0) << name;
  EXPECT_GT(t.analytic_checked, min_checked) << name;
  EXPECT_GT(t.inside, 20000) << name;
}

TEST(MeshInsideWinding, IcosphereAgreesWithTheWindingNumber) {
  const double R = 50e-6;
  const TriangleMesh m = icosphere(R, 3);
  ASSERT_EQ(m.triangles.size(), 1280u);
  // faceting band: the flat triangles lie inside the sphere, at most R (1 - cos(edge angle)) below it
  const Tally t = classify(m, [R](const Vec3& p) { return R - p.norm(); }, 0.01 * R, 1);
  expectAgreement("icosphere", t, 50000);
}

TEST(MeshInsideWinding, TorusAgreesWithTheWindingNumber) {
  const double Rc = 40e-6, a = 15e-6;
  const TriangleMesh m = torus(Rc, a, 48, 24);
  const Tally t = classify(
      m, [&](const Vec3& p) { return a - std::hypot(std::hypot(p.x(), p.y()) - Rc, p.z()); }, 0.05 * a, 2);
  expectAgreement("torus", t, 40000);
  // the hole is outside: the winding number and the ray test agree there
  const MeshShape shape(m);
  EXPECT_FALSE(shape.inside(Vec3(0, 0, 0)));
  EXPECT_NEAR(windingNumber(m, Vec3(0, 0, 0)), 0.0, 1e-12);
  EXPECT_NEAR(windingNumber(m, Vec3(Rc, 0, 0)), 1.0, 1e-12);
}

}  // namespace
}  // namespace ibond
