// The shape interface of the agglomerate builder (`ibond build-agglomerate`): an inside test, a bounding box,
// the volume and the surface area. Implementations: analytic_shapes.hpp (sphere, ellipsoid, superquadric),
// mesh_shape.hpp (closed STL meshes), voxel_shape.hpp (thresholded raw voxel images). SI units (m).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace ibond {

/// Axis-aligned box [lo, hi] [m].
struct Box {
  Vec3 lo{0, 0, 0};
  Vec3 hi{0, 0, 0};
  Vec3 size() const { return hi - lo; }
};

/// A regular grid of sample points origin + h (i, j, k), 0 <= i < n[0] etc.; index (k n1 + j) n0 + i.
struct GridSpec {
  Vec3 origin{0, 0, 0};
  double h = 1;
  std::array<int, 3> n{1, 1, 1};
  long size() const { return static_cast<long>(n[0]) * n[1] * n[2]; }
  long index(int i, int j, int k) const { return (static_cast<long>(k) * n[1] + j) * n[0] + i; }
  Vec3 point(int i, int j, int k) const { return origin + h * Vec3(i, j, k); }
};

class Shape {
 public:
  virtual ~Shape() = default;
  /// True for points inside the solid (points exactly on the surface may go either way).
  virtual bool inside(const Vec3& p) const = 0;
  virtual Box boundingBox() const = 0;
  virtual double volume() const = 0;       ///< [m^3]
  virtual double surfaceArea() const = 0;  ///< [m^2]
  /// How surfaceArea() is obtained (exact, mesh sum, voxel-face estimate...), for the report.
  virtual std::string surfaceAreaMethod() const = 0;
  /// "stl", "voxels", "sphere", "ellipsoid", "superquadric".
  virtual std::string kind() const = 0;
  /// inside() at every grid point (1 = inside). Shapes with a faster bulk test override it.
  virtual std::vector<std::uint8_t> insideOnGrid(const GridSpec& g) const;
};

}  // namespace ibond
