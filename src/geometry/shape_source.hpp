// The shape named on the command line of `ibond build-agglomerate` / `build-clump`: an STL file, a raw voxel
// image, or an analytic sphere / ellipsoid / superquadric. makeShape() reads and checks it.
#pragma once
#include <array>
#include <memory>
#include <string>

#include "geometry/shape.hpp"

namespace ibond {

struct ShapeRequest {
  enum class Kind { Stl, Voxels, Sphere, Ellipsoid, Superquadric } kind = Kind::Sphere;
  std::string path;                   ///< STL or raw voxel file
  double stl_unit_m = 1;              ///< metres per STL coordinate unit
  std::array<int, 3> dims{0, 0, 0};   ///< voxel image NX, NY, NZ
  double voxel_size_m = 0;            ///< voxel edge [m]
  int threshold = 1;                  ///< solid when value >= threshold
  int bits = 8;                       ///< 8 or 16
  std::array<double, 5> numbers{};    ///< sphere: R; ellipsoid: A, B, C; superquadric: A, B, C, E1, E2 [m, -]
};

/// Throws InputError naming the file or option at fault.
std::unique_ptr<Shape> makeShape(const ShapeRequest& r);

/// "scan.stl", "sphere R = 5e-05 m", ... for the report.
std::string describe(const ShapeRequest& r);

}  // namespace ibond
