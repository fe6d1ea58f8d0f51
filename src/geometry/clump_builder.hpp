// Multi-sphere (clump) approximation of a shape. Fit "inscribed": greedy largest inscribed spheres on its distance
// field: sphere k is centred at the grid point not yet covered by spheres 1..k-1 with the largest distance d to the
// surface, with radius d. Fit "volume": spheres inserted in the gaps in stages and refitted to minimise the
// symmetric-difference volume of union and shape (geometry/clump_fit.hpp); spheres may leave the shape. The union is
// measured on the same grid (points inside any sphere): its volume, the part outside the shape and the part of
// the shape it misses.
#pragma once
#include <vector>

#include "core/types.hpp"
#include "geometry/shape.hpp"

namespace ibond {

struct ClumpSphere {
  Vec3 x{0, 0, 0};    ///< centre [m]
  double radius = 0;  ///< [m]
};

struct ClumpResult {
  std::vector<ClumpSphere> spheres;
  double grid_spacing_m = 0;
  double union_volume_m3 = 0;         ///< grid points inside any sphere x h^3
  double union_outside_shape_m3 = 0;  ///< of these, points outside the shape x h^3
  double shape_grid_volume_m3 = 0;    ///< grid points inside the shape x h^3
  double shape_missed_m3 = 0;         ///< shape points inside no sphere x h^3
  /// (union outside + shape missed) / shape grid volume: the symmetric difference, the clump's volume error
  double symmetricDifferenceRelative() const {
    return (union_outside_shape_m3 + shape_missed_m3) / shape_grid_volume_m3;
  }
  int fit_evaluations = 0;  ///< objective evaluations of the volume fit (0: inscribed)
};

enum class ClumpFit { Inscribed, Volume };

/// `count` spheres (1..1000) on a distance field with `cells` points along the longest side (16..400).
/// Throws InputError naming --spheres / --grid-cells when out of range.
/// stage_results (fit volume): the measured result of every insertion stage (5, 10, 20, ..., count spheres).
ClumpResult buildClump(const Shape& shape, int count, int cells, ClumpFit fit = ClumpFit::Inscribed,
                       std::vector<ClumpResult>* stage_results = nullptr);

/// Union measures of `spheres` on the grid of `inside` (fills the volume fields of ClumpResult).
void measureUnion(const GridSpec& g, const std::vector<std::uint8_t>& inside, ClumpResult& res);

}  // namespace ibond
