// Multi-sphere (clump) approximation of a shape by greedy largest inscribed spheres on its distance field:
// sphere k is centred at the grid point not yet covered by spheres 1..k-1 with the largest distance d to the
// surface, with radius d. The volume of the union is measured on the same grid (points inside any sphere).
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
};

/// `count` spheres (1..1000) on a distance field with `cells` points along the longest side (16..400).
/// Throws InputError naming --spheres / --grid-cells when out of range.
ClumpResult buildClump(const Shape& shape, int count, int cells);

}  // namespace ibond
