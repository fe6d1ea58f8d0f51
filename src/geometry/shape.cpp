// The default bulk inside test of a Shape: one inside() call per grid point.
#include "geometry/shape.hpp"

namespace ibond {

std::vector<std::uint8_t> Shape::insideOnGrid(const GridSpec& g) const {
  std::vector<std::uint8_t> in(static_cast<size_t>(g.size()));
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) in[g.index(i, j, k)] = inside(g.point(i, j, k)) ? 1 : 0;
  return in;
}

}  // namespace ibond
