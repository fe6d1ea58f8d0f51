// Building the requested Shape (shape_source.hpp).
#include "geometry/shape_source.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/errors.hpp"
#include "geometry/analytic_shapes.hpp"
#include "geometry/mesh_shape.hpp"
#include "geometry/stl_io.hpp"
#include "geometry/voxel_shape.hpp"

namespace ibond {

std::unique_ptr<Shape> makeShape(const ShapeRequest& r) {
  const auto& v = r.numbers;
  switch (r.kind) {
    case ShapeRequest::Kind::Stl:
      return std::make_unique<MeshShape>(readStl(r.path, r.stl_unit_m));
    case ShapeRequest::Kind::Voxels: {
      const int max_value = r.bits == 16 ? 65535 : 255;
      if (r.threshold < 1 || r.threshold > max_value)
        throw InputError(fmt::format("--threshold = {} is out of range (allowed: 1 .. {} for --bits {})", r.threshold,
                                     max_value, r.bits));
      return std::make_unique<VoxelShape>(readRawVoxels(r.path, r.dims, r.bits), r.voxel_size_m, r.threshold, r.path);
    }
    case ShapeRequest::Kind::Sphere:
      if (!(std::isfinite(v[0]) && v[0] > 0))
        throw InputError(fmt::format("--sphere: R = {} m is out of range (allowed: finite and > 0)", v[0]));
      return std::make_unique<SphereShape>(v[0]);
    case ShapeRequest::Kind::Ellipsoid: {
      const SuperquadricParams q{Vec3(v[0], v[1], v[2]), 1, 1};
      validateSuperquadric(q, "--ellipsoid");
      return std::make_unique<EllipsoidShape>(q.semi_axes);
    }
    case ShapeRequest::Kind::Superquadric: {
      const SuperquadricParams q{Vec3(v[0], v[1], v[2]), v[3], v[4]};
      validateSuperquadric(q, "--superquadric");
      return std::make_unique<SuperquadricShape>(q);
    }
  }
  throw InputError("unknown shape kind");
}

std::string describe(const ShapeRequest& r) {
  const auto& v = r.numbers;
  switch (r.kind) {
    case ShapeRequest::Kind::Stl: return fmt::format("{} (STL, unit {} m)", r.path, r.stl_unit_m);
    case ShapeRequest::Kind::Voxels:
      return fmt::format("{} (raw {}-bit {}x{}x{}, voxel {} m, threshold {})", r.path, r.bits, r.dims[0], r.dims[1],
                         r.dims[2], r.voxel_size_m, r.threshold);
    case ShapeRequest::Kind::Sphere: return fmt::format("sphere R = {} m", v[0]);
    case ShapeRequest::Kind::Ellipsoid: return fmt::format("ellipsoid semi-axes {}, {}, {} m", v[0], v[1], v[2]);
    case ShapeRequest::Kind::Superquadric:
      return fmt::format("superquadric semi-axes {}, {}, {} m, exponents e1 = {}, e2 = {}", v[0], v[1], v[2], v[3], v[4]);
  }
  return "";
}

}  // namespace ibond
