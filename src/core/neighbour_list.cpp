// Cell-list neighbour search (equations and stencil in neighbour_list.hpp).
#include "core/neighbour_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace ibond {
namespace {

struct CellGrid {
  Vec3 lo{0, 0, 0};
  double h = 1;
  std::array<int, 3> n{1, 1, 1};
  std::vector<int> start;  ///< items of cell c: items[start[c] .. start[c+1])
  std::vector<int> items;

  int coord(const Vec3& p, int d) const { return std::clamp(static_cast<int>((p[d] - lo[d]) / h), 0, n[d] - 1); }
  int index(int cx, int cy, int cz) const { return (cz * n[1] + cy) * n[0] + cx; }
};

/// Cells of edge >= h over the bounding box of x (edge enlarged if the grid would be much larger than x).
CellGrid buildGrid(const std::vector<Vec3>& x, double h) {
  CellGrid g;
  Vec3 hi = x.empty() ? Vec3::Zero() : x[0];
  g.lo = hi;
  for (const Vec3& p : x) {
    g.lo = g.lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 extent = hi - g.lo;
  g.h = std::max({h, 1e-9 * extent.maxCoeff(), 1e-300});
  const double max_cells = 8.0 * static_cast<double>(x.size()) + 64.0;
  for (;;) {
    double total = 1;
    for (int d = 0; d < 3; ++d) total *= std::floor(extent[d] / g.h) + 1;
    if (total <= max_cells) break;
    g.h *= 1.25;
  }
  for (int d = 0; d < 3; ++d) g.n[d] = static_cast<int>(std::floor(extent[d] / g.h)) + 1;
  std::vector<int> cell(x.size());
  g.start.assign(static_cast<size_t>(g.n[0]) * g.n[1] * g.n[2] + 1, 0);
  for (size_t i = 0; i < x.size(); ++i) {
    cell[i] = g.index(g.coord(x[i], 0), g.coord(x[i], 1), g.coord(x[i], 2));
    ++g.start[cell[i] + 1];
  }
  std::partial_sum(g.start.begin(), g.start.end(), g.start.begin());
  g.items.resize(x.size());
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (size_t i = 0; i < x.size(); ++i) g.items[fill[cell[i]]++] = static_cast<int>(i);
  return g;
}

/// Indices j > i in the 27 cells around x[i] with |x_j - x_i| < reach_i + reach_j + margin, ascending.
void neighboursOf(int i, const CellGrid& g, const std::vector<Vec3>& x, const std::vector<double>& reach,
                  double margin, std::vector<int>& out) {
  out.clear();
  const int c[3] = {g.coord(x[i], 0), g.coord(x[i], 1), g.coord(x[i], 2)};
  for (int cz = std::max(c[2] - 1, 0); cz <= std::min(c[2] + 1, g.n[2] - 1); ++cz)
    for (int cy = std::max(c[1] - 1, 0); cy <= std::min(c[1] + 1, g.n[1] - 1); ++cy)
      for (int cx = std::max(c[0] - 1, 0); cx <= std::min(c[0] + 1, g.n[0] - 1); ++cx) {
        const int cell = g.index(cx, cy, cz);
        for (int k = g.start[cell]; k < g.start[cell + 1]; ++k) {
          const int j = g.items[k];
          const double cut = reach[i] + reach[j] + margin;
          if (j > i && cut > 0 && (x[j] - x[i]).squaredNorm() < cut * cut) out.push_back(j);
        }
      }
  std::sort(out.begin(), out.end());
}

}  // namespace

std::vector<std::pair<int, int>> pairsWithinReach(const std::vector<Vec3>& x, const std::vector<double>& reach,
                                                  double margin) {
  const double max_reach = reach.empty() ? 0 : *std::max_element(reach.begin(), reach.end());
  const CellGrid g = buildGrid(x, 2 * max_reach + margin);
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> js;
  for (int i = 0; i < static_cast<int>(x.size()); ++i) {
    neighboursOf(i, g, x, reach, margin, js);
    for (int j : js) pairs.emplace_back(i, j);
  }
  return pairs;
}

std::vector<std::pair<int, int>> pairsWithGapBelowDistance(const std::vector<Vec3>& x, const std::vector<double>& r,
                                                           double gap) {
  if (x.size() != r.size()) throw std::invalid_argument("pairsWithGapBelowDistance: one radius per centre expected");
  double rmax = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!x[k].allFinite() || !std::isfinite(r[k]) || r[k] < 0)
      throw std::invalid_argument("pairsWithGapBelowDistance: centre " + std::to_string(k) +
                                  ": position and radius must be finite, radius >= 0");
    rmax = std::max(rmax, r[k]);
  }
  if (!std::isfinite(gap)) throw std::invalid_argument("pairsWithGapBelowDistance: the gap must be finite");
  if (2 * rmax + gap <= 0) return {};  // no pair can be closer than a non-positive centre distance
  return pairsWithinReach(x, r, gap);
}

}  // namespace ibond
