// A closed, outward-oriented triangle mesh as a Shape. Inside test: signed crossing count of the ray
// p + t e_x (t > 0) with the triangles (the winding number of a closed mesh along one ray), with ties
// (the ray through an edge or a vertex) broken by simulation of simplicity: the query point is moved by
// (0, eps, eps^2) with eps -> 0+, and every edge function is evaluated with its endpoints in index order,
// so the two triangles sharing an edge always agree about the side the ray passes. Thus each crossing of the
// surface is counted exactly once, also through edges and vertices. Triangles are bucketed by their (y, z)
// bounds; insideOnGrid fills whole grid lines from one sorted crossing list each.
#pragma once
#include <vector>

#include "geometry/shape.hpp"
#include "geometry/triangle_mesh.hpp"

namespace ibond {

class MeshShape final : public Shape {
 public:
  /// The mesh must have passed checkClosedOutward (readStl does this).
  explicit MeshShape(TriangleMesh mesh);

  bool inside(const Vec3& p) const override;
  Box boundingBox() const override { return box_; }
  double volume() const override { return volume_; }
  double surfaceArea() const override { return area_; }
  std::string surfaceAreaMethod() const override { return "sum of triangle areas"; }
  std::string kind() const override { return "stl"; }
  std::vector<std::uint8_t> insideOnGrid(const GridSpec& g) const override;

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  struct Crossing {
    double x;  ///< where the ray meets the triangle's plane
    int sign;  ///< +1 leaving the solid (outward normal along +x), -1 entering
  };
  /// Crossing of the line {(t, y, z)} with triangle t, if the (perturbed) line passes through it.
  bool crossing(int t, double y, double z, Crossing& c) const;
  /// Triangles whose (y, z) bounds may contain (y, z).
  const std::vector<int>& bucket(double y, double z) const;

  TriangleMesh mesh_;
  Box box_;
  double volume_ = 0, area_ = 0;
  int nb_ = 1;  ///< buckets per direction (y, z)
  double bh_y_ = 1, bh_z_ = 1;
  std::vector<std::vector<int>> buckets_;
  std::vector<int> empty_;
};

}  // namespace ibond
