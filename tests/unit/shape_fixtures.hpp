// Shared helpers of the shape tests: a scratch directory, file reading and writing, a Monte Carlo porosity, and small closed meshes
// (unit-free coordinates; cube with split faces, octahedron) whose inside sets are known analytically.
#pragma once
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <random>
#include <vector>

#include "core/packing.hpp"
#include "geometry/triangle_mesh.hpp"

namespace ibond::test {

/// Porosity of particles in a shape by Monte Carlo: the fraction of n points, uniform in the shape (rejection from
/// its bounding box with the shape's own inside test), that lie in no particle.
inline double monteCarloPorosity(const Shape& shape, const std::vector<Particle>& ps, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Box b = shape.boundingBox();
  int in_shape = 0, solid = 0;
  while (in_shape < n) {
    const Vec3 p = b.lo + Vec3(uniform01(rng), uniform01(rng), uniform01(rng)).cwiseProduct(b.size());
    if (!shape.inside(p)) continue;
    ++in_shape;
    for (const Particle& q : ps)
      if ((q.x - p).squaredNorm() < q.radius * q.radius) {
        ++solid;
        break;
      }
  }
  return 1 - static_cast<double>(solid) / n;
}

inline std::filesystem::path scratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("ibond_shape_tests_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The bytes of a file ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::filesystem::path writeFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

/// Cube [-h, h]^3, every face split along the diagonal through (-h,-h) -> (h,h) of its own plane, outward.
inline TriangleMesh cubeMesh(double h) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) m.vertices.emplace_back(k & 1 ? h : -h, k & 2 ? h : -h, k & 4 ? h : -h);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

/// Octahedron |x| + |y| + |z| <= s (volume 4/3 s^3), outward.
inline TriangleMesh octahedronMesh(double s) {
  TriangleMesh m;
  m.vertices = {Vec3(s, 0, 0), Vec3(-s, 0, 0), Vec3(0, s, 0), Vec3(0, -s, 0), Vec3(0, 0, s), Vec3(0, 0, -s)};
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 0; sy < 2; ++sy)
      for (int sz = 0; sz < 2; ++sz) {
        std::array<int, 3> t{sx, 2 + sy, 4 + sz};
        const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
        if (n.dot(m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) < 0) std::swap(t[1], t[2]);
        m.triangles.push_back(t);
      }
  return m;
}

}  // namespace ibond::test
