// Raw voxel images (8 or 16 bit unsigned, 16 bit little-endian, x fastest then y then z, no header) as a
// Shape: voxel (i, j, k) is solid when its value >= threshold and occupies [i S, (i+1) S) x ... (S the voxel
// size in m, origin at 0). Volume = solid voxels x S^3. Surface area: exposed voxel faces x S^2 x 2/3 (the
// mean of |n_x| + |n_y| + |n_z| over isotropic normals is 3/2, so a staircase over-counts a smooth surface
// by 3/2 on average; an estimate, the report says so: on the shipped example it is 5 % below the STL's area).
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "geometry/shape.hpp"

namespace ibond {

struct VoxelImage {
  std::array<int, 3> dims{0, 0, 0};
  std::vector<std::uint16_t> values;  ///< dims[0] dims[1] dims[2] values, x fastest
};

/// Reads the raw file; bits is 8 or 16. Throws InputError naming the file when it cannot be read or its size
/// is not dims[0] dims[1] dims[2] bits / 8 bytes, or naming --dims / --bits when they are out of range.
VoxelImage readRawVoxels(const std::filesystem::path& path, std::array<int, 3> dims, int bits);

class VoxelShape final : public Shape {
 public:
  /// Throws InputError when voxel_size is not > 0 or no voxel reaches the threshold (`name` in the message).
  VoxelShape(const VoxelImage& image, double voxel_size_m, int threshold, const std::string& name);

  bool inside(const Vec3& p) const override;
  Box boundingBox() const override { return box_; }
  double volume() const override { return volume_; }
  double surfaceArea() const override { return area_; }
  std::string surfaceAreaMethod() const override { return "exposed voxel faces x 2/3 (isotropic estimate)"; }
  std::string kind() const override { return "voxels"; }

  long solidVoxels() const { return solid_count_; }

 private:
  bool solid(long i, long j, long k) const;

  std::array<int, 3> dims_;
  std::vector<std::uint8_t> solid_;
  double h_;
  long solid_count_ = 0;
  double volume_ = 0, area_ = 0;
  Box box_;
};

}  // namespace ibond
