// Triangle-mesh welding, closedness / orientation check, volume, area and bounds (see triangle_mesh.hpp).
#include "geometry/triangle_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "core/errors.hpp"

namespace ibond {

TriangleMesh weldSoup(const std::vector<std::array<Vec3, 3>>& soup) {
  TriangleMesh m;
  std::map<std::array<double, 3>, int> index;
  for (const auto& tri : soup) {
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const std::array<double, 3> key{tri[k].x(), tri[k].y(), tri[k].z()};
      const auto [it, added] = index.emplace(key, static_cast<int>(m.vertices.size()));
      if (added) m.vertices.push_back(tri[k]);
      t[k] = it->second;
    }
    m.triangles.push_back(t);
  }
  return m;
}

double signedVolume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return v / 6;
}

double surfaceArea(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles)
    a += (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  return a / 2;
}

Box boundingBox(const TriangleMesh& m) {
  Box b{m.vertices.empty() ? Vec3::Zero() : m.vertices[0], m.vertices.empty() ? Vec3::Zero() : m.vertices[0]};
  for (const Vec3& v : m.vertices) {
    b.lo = b.lo.cwiseMin(v);
    b.hi = b.hi.cwiseMax(v);
  }
  return b;
}

namespace {

std::string at(const Vec3& v) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x(), v.y(), v.z()); }

/// Uses of an undirected edge: how often as (lo -> hi) and as (hi -> lo).
struct EdgeUse {
  int forward = 0, backward = 0;
};

}  // namespace

void checkClosedOutward(const TriangleMesh& m, const std::string& name) {
  if (m.triangles.empty()) throw InputError(name + ": no triangles");
  for (size_t k = 0; k < m.triangles.size(); ++k) {
    const auto& t = m.triangles[k];
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
      throw InputError(fmt::format("{}: triangle {} is degenerate (two equal vertices), at vertex {}", name, k + 1,
                                   at(m.vertices[t[0] == t[1] ? t[0] : t[2]])));
  }
  std::map<std::pair<int, int>, EdgeUse> edges;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      EdgeUse& e = edges[{std::min(a, b), std::max(a, b)}];
      ++(a < b ? e.forward : e.backward);
    }
  struct Fault {
    long count = 0;
    int first_vertex = -1;
    void add(int v) {
      if (count++ == 0) first_vertex = v;
    }
  } boundary, non_manifold, same_direction;
  for (const auto& [key, e] : edges) {
    const int uses = e.forward + e.backward;
    if (uses == 1) boundary.add(key.first);
    else if (uses > 2) non_manifold.add(key.first);
    else if (e.forward != 1) same_direction.add(key.first);
  }
  const std::pair<const char*, const char*> kinds[3] = {
      {"boundary", "(mesh not closed)"},
      {"non-manifold", "(shared by more than two triangles)"},
      {"inconsistently oriented", "(two triangles use it in the same direction: a flipped triangle)"}};
  const Fault* faults[3] = {&boundary, &non_manifold, &same_direction};
  for (int k = 0; k < 3; ++k)
    if (faults[k]->count > 0)
      throw InputError(fmt::format("{}: {} {} edge{} {}, first at vertex {}", name, faults[k]->count, kinds[k].first,
                                   faults[k]->count == 1 ? "" : "s", kinds[k].second,
                                   at(m.vertices[faults[k]->first_vertex])));
  const double v = signedVolume(m);
  if (!(v > 0))
    throw InputError(fmt::format("{}: signed volume {:.6g} m^3 is not positive (the triangles face inwards; "
                                 "allowed: counter-clockwise seen from outside)",
                                 name, v));
}

}  // namespace ibond
