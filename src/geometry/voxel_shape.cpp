// Raw voxel image reading (size-checked) and the thresholded voxel Shape (voxel_shape.hpp).
#include "geometry/voxel_shape.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "core/errors.hpp"

namespace ibond {

VoxelImage readRawVoxels(const std::filesystem::path& path, std::array<int, 3> dims, int bits) {
  if (bits != 8 && bits != 16) throw InputError(fmt::format("--bits = {} is out of range (allowed: 8 or 16)", bits));
  for (int d = 0; d < 3; ++d)
    if (dims[d] < 1 || dims[d] > 4096)
      throw InputError(
          fmt::format("--dims: {} = {} is out of range (allowed: 1 .. 4096)", d == 0 ? "NX" : d == 1 ? "NY" : "NZ", dims[d]));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open voxel file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const long count = static_cast<long>(dims[0]) * dims[1] * dims[2];
  const long expected = count * (bits / 8);
  if (static_cast<long>(bytes.size()) != expected)
    throw InputError(fmt::format("{}: file size {} bytes does not match --dims {},{},{} with --bits {} (expected {} "
                                 "bytes)",
                                 path.string(), bytes.size(), dims[0], dims[1], dims[2], bits, expected));
  VoxelImage img{dims, std::vector<std::uint16_t>(static_cast<size_t>(count))};
  const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
  for (long k = 0; k < count; ++k)
    img.values[k] = bits == 8 ? u[k] : static_cast<std::uint16_t>(u[2 * k] | (u[2 * k + 1] << 8));
  return img;
}

VoxelShape::VoxelShape(const VoxelImage& image, double voxel_size_m, int threshold, const std::string& name)
    : dims_(image.dims), h_(voxel_size_m) {
  if (!(std::isfinite(voxel_size_m) && voxel_size_m > 0))
    throw InputError(fmt::format("--voxel-size = {} m is out of range (allowed: finite and > 0)", voxel_size_m));
  solid_.resize(image.values.size());
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (long k = 0; k < dims_[2]; ++k)
    for (long j = 0; j < dims_[1]; ++j)
      for (long i = 0; i < dims_[0]; ++i) {
        const long idx = (k * dims_[1] + j) * dims_[0] + i;
        solid_[idx] = image.values[idx] >= threshold ? 1 : 0;
        if (!solid_[idx]) continue;
        ++solid_count_;
        lo = lo.cwiseMin(Vec3(i, j, k) * h_);
        hi = hi.cwiseMax(Vec3(i + 1, j + 1, k + 1) * h_);
      }
  if (solid_count_ == 0)
    throw InputError(fmt::format("{}: no voxel reaches --threshold {} (the shape is empty)", name, threshold));
  box_ = Box{lo, hi};
  volume_ = static_cast<double>(solid_count_) * h_ * h_ * h_;
  long faces = 0;
  for (long k = 0; k < dims_[2]; ++k)
    for (long j = 0; j < dims_[1]; ++j)
      for (long i = 0; i < dims_[0]; ++i)
        if (solid(i, j, k))
          faces += !solid(i - 1, j, k) + !solid(i + 1, j, k) + !solid(i, j - 1, k) + !solid(i, j + 1, k) +
                   !solid(i, j, k - 1) + !solid(i, j, k + 1);
  area_ = static_cast<double>(faces) * h_ * h_ * 2.0 / 3.0;
}

bool VoxelShape::solid(long i, long j, long k) const {
  if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2]) return false;
  return solid_[(k * dims_[1] + j) * dims_[0] + i] != 0;
}

bool VoxelShape::inside(const Vec3& p) const {
  const Vec3 q = p / h_;
  if (!(q.minCoeff() >= 0) || !(q.x() < dims_[0] && q.y() < dims_[1] && q.z() < dims_[2])) return false;
  return solid(static_cast<long>(q.x()), static_cast<long>(q.y()), static_cast<long>(q.z()));
}

}  // namespace ibond
