// Cell-list neighbour search (O(N) for bounded radii): all pairs of spheres whose surface gap is below a distance.
//
//   pairs (i < j) with |x_j - x_i| < reach_i + reach_j + margin          (pairsWithinReach)
//   surface gap:  |x_j - x_i| - r_i - r_j < gap                         (pairsWithGapBelowDistance: reach = r,
//                                                                          margin = gap; gap < 0 = overlap)
// Cells are cubes of edge h >= 2 max(reach) + margin over the bounding box of the centres (the edge is enlarged
// while the grid would hold more than 8 N + 64 cells, so a sparse cloud does not make a huge grid); every pair
// within the cut-off lies in the same or in adjacent cells (27-cell stencil). Used by the packing generator and by
// the System's sphere–sphere contact candidates (the neighbour list rebuilt at the NeighbourRebuild root).
#pragma once
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace ibond {

/// All pairs (i < j) with |x_j - x_i| < reach_i + reach_j + margin (reach >= 0, reach_i + reach_j + margin > 0),
/// sorted by (i, j).
std::vector<std::pair<int, int>> pairsWithinReach(const std::vector<Vec3>& x, const std::vector<double>& reach,
                                                  double margin);

/// All pairs (i < j) of spheres (x, r) whose surface gap |x_j - x_i| - r_i - r_j is below gap [m], sorted by (i, j).
/// Throws std::invalid_argument for non-finite input, a negative radius or r_i + r_j + gap <= 0 for every pair.
std::vector<std::pair<int, int>> pairsWithGapBelowDistance(const std::vector<Vec3>& x, const std::vector<double>& r,
                                                           double gap);

}  // namespace ibond
