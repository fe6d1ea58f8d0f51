// Greedy largest-inscribed-sphere clump on a distance field (clump_builder.hpp).
#include "geometry/clump_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "geometry/distance_field.hpp"

namespace ibond {

ClumpResult buildClump(const Shape& shape, int count, int cells) {
  if (count < 1 || count > 1000)
    throw InputError(fmt::format("--spheres = {} is out of range (allowed: 1 .. 1000)", count));
  if (cells < 16 || cells > 400)
    throw InputError(fmt::format("--grid-cells = {} is out of range (allowed: 16 .. 400)", cells));
  ClumpResult res;
  res.grid_spacing_m = shape.boundingBox().size().maxCoeff() / cells;
  const SignedDistanceField field(shape, res.grid_spacing_m);
  const GridSpec& g = field.grid();
  const std::vector<double>& d = field.values();
  const std::vector<std::uint8_t>& in = field.insideMask();
  std::vector<std::uint8_t> covered(in.size(), 0);
  const double h = g.h;
  for (int k = 0; k < count; ++k) {
    long best = -1;
    for (long q = 0; q < g.size(); ++q)
      if (in[q] && !covered[q] && d[q] > 0 && (best < 0 || d[q] > d[best])) best = q;
    if (best < 0) break;  // every inside point covered
    const int bi = static_cast<int>(best % g.n[0]), bj = static_cast<int>((best / g.n[0]) % g.n[1]);
    const int bk = static_cast<int>(best / (static_cast<long>(g.n[0]) * g.n[1]));
    const ClumpSphere s{g.point(bi, bj, bk), d[best]};
    res.spheres.push_back(s);
    const int reach = static_cast<int>(std::ceil(s.radius / h)) + 1;
    for (int kk = std::max(bk - reach, 0); kk <= std::min(bk + reach, g.n[2] - 1); ++kk)
      for (int jj = std::max(bj - reach, 0); jj <= std::min(bj + reach, g.n[1] - 1); ++jj)
        for (int ii = std::max(bi - reach, 0); ii <= std::min(bi + reach, g.n[0] - 1); ++ii)
          if ((g.point(ii, jj, kk) - s.x).squaredNorm() <= s.radius * s.radius) covered[g.index(ii, jj, kk)] = 1;
  }
  const double cell = h * h * h;
  for (size_t q = 0; q < in.size(); ++q) {
    res.shape_grid_volume_m3 += in[q] * cell;
    res.union_volume_m3 += covered[q] * cell;
    res.union_outside_shape_m3 += (covered[q] && !in[q]) * cell;
  }
  return res;
}

}  // namespace ibond
