// Indexed triangle meshes: welding a triangle soup (exactly equal coordinates become one vertex), the
// closedness / orientation check of a solid's surface, signed volume, surface area and bounding box.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "geometry/shape.hpp"

namespace ibond {

struct TriangleMesh {
  std::vector<Vec3> vertices;                 ///< [m]
  std::vector<std::array<int, 3>> triangles;  ///< vertex indices, counter-clockwise seen from outside
};

/// One vertex per distinct coordinate triple (bitwise equal after reading), triangles in soup order.
TriangleMesh weldSoup(const std::vector<std::array<Vec3, 3>>& soup);

/// Sum over triangles of det(v0, v1, v2) / 6 [m^3]: the enclosed volume for a closed outward mesh.
double signedVolume(const TriangleMesh& m);
double surfaceArea(const TriangleMesh& m);  ///< [m^2]
Box boundingBox(const TriangleMesh& m);

/// Throws InputError "<name>: <problem>" unless the mesh is the closed, consistently outward-oriented surface
/// of a solid: no degenerate triangle (repeated vertex), every edge shared by exactly two triangles that use
/// it in opposite directions, positive signed volume. The message counts the faulty edges and gives the
/// position of the first one, e.g. "scan.stl: 3 boundary edges (mesh not closed), first at vertex (x, y, z)".
void checkClosedOutward(const TriangleMesh& m, const std::string& name);

}  // namespace ibond
