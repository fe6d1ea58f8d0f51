// Greedy largest-inscribed-sphere clump on a distance field (clump_builder.hpp).
#include "geometry/clump_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "geometry/clump_fit.hpp"
#include "geometry/distance_field.hpp"

namespace ibond {

namespace {

/// Marks the grid points inside sphere s.
void cover(const GridSpec& g, const ClumpSphere& s, std::vector<std::uint8_t>& covered) {
  const Vec3 c = (s.x - g.origin) / g.h;
  const double reach = s.radius / g.h + 1;
  const int i0 = std::max(0, static_cast<int>(std::floor(c.x() - reach))), i1 = std::min(g.n[0] - 1, static_cast<int>(std::ceil(c.x() + reach)));
  const int j0 = std::max(0, static_cast<int>(std::floor(c.y() - reach))), j1 = std::min(g.n[1] - 1, static_cast<int>(std::ceil(c.y() + reach)));
  const int k0 = std::max(0, static_cast<int>(std::floor(c.z() - reach))), k1 = std::min(g.n[2] - 1, static_cast<int>(std::ceil(c.z() + reach)));
  for (int kk = k0; kk <= k1; ++kk)
    for (int jj = j0; jj <= j1; ++jj)
      for (int ii = i0; ii <= i1; ++ii)
        if ((g.point(ii, jj, kk) - s.x).squaredNorm() <= s.radius * s.radius) covered[g.index(ii, jj, kk)] = 1;
}

}  // namespace

void measureUnion(const GridSpec& g, const std::vector<std::uint8_t>& in, ClumpResult& res) {
  std::vector<std::uint8_t> covered(in.size(), 0);
  for (const ClumpSphere& s : res.spheres) cover(g, s, covered);
  const double cell = g.h * g.h * g.h;
  res.shape_grid_volume_m3 = res.union_volume_m3 = res.union_outside_shape_m3 = res.shape_missed_m3 = 0;
  for (size_t q = 0; q < in.size(); ++q) {
    res.shape_grid_volume_m3 += in[q] * cell;
    res.union_volume_m3 += covered[q] * cell;
    res.union_outside_shape_m3 += (covered[q] && !in[q]) * cell;
    res.shape_missed_m3 += (!covered[q] && in[q]) * cell;
  }
}

ClumpResult buildClump(const Shape& shape, int count, int cells, ClumpFit fit, std::vector<ClumpResult>* stage_results) {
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
  for (int k = 0; fit == ClumpFit::Inscribed && k < count; ++k) {
    long best = -1;
    for (long q = 0; q < g.size(); ++q)
      if (in[q] && !covered[q] && d[q] > 0 && (best < 0 || d[q] > d[best])) best = q;
    if (best < 0) break;  // every inside point covered
    const int bi = static_cast<int>(best % g.n[0]), bj = static_cast<int>((best / g.n[0]) % g.n[1]);
    const int bk = static_cast<int>(best / (static_cast<long>(g.n[0]) * g.n[1]));
    res.spheres.push_back(ClumpSphere{g.point(bi, bj, bk), d[best]});
    cover(g, res.spheres.back(), covered);
  }
  if (fit == ClumpFit::Volume) {
    // the fit's grid: about 50 points along the longest side (the full grid measures the result)
    const auto stages = fitClumpVolume(g, in, count, std::max(1, (cells + 49) / 50), 5, &res.fit_evaluations);
    if (stage_results)
      for (const auto& s : stages) {
        ClumpResult r = res;
        r.spheres = s;
        measureUnion(g, in, r);
        stage_results->push_back(r);
      }
    res.spheres = stages.back();
  }
  measureUnion(g, in, res);
  return res;
}

}  // namespace ibond
