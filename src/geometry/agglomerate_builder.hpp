// Agglomerate from a shape: N primary spheres (radius r (1 +- spread), N from the target porosity) packed
// into the shape (core/packing.hpp: the exact container for a sphere / ellipsoid, the signed distance field
// of geometry/shape_container.hpp otherwise), bonded by the gap rule, reduced to the largest bonded cluster.
#pragma once
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "geometry/shape.hpp"

namespace ibond {

struct BuildParams {
  double primary_radius_m = 7e-6;  ///< mean primary radius (target) [m]
  double radius_spread = 0.2;      ///< radii uniform in r (1 +- spread), 0 <= spread < 1
  double porosity = 0.45;          ///< target 1 - solid fraction, 0.36 <= porosity < 1
  double bond_radius_ratio = 0.5;  ///< R_b = ratio min(r_i, r_j), 0 < ratio <= 1
  double bond_gap_ratio = 0.05;    ///< bond when gap < ratio (r_i + r_j), 0 <= ratio <= 1
  std::uint64_t seed = 1;
  int max_particles = 100000;
};

struct BuildResult {
  Agglomerate agglomerate;    ///< largest bonded cluster, particle ids 0..N-1
  int packed_particles = 0;   ///< before the cluster filter
  std::vector<int> clusters;  ///< bonded cluster sizes before the filter, largest first
  bool exact_container = false;
  double field_spacing_m = 0;  ///< distance-field grid spacing (0 for the exact container)
};

/// Throws InputError naming the option (--primary-radius, --porosity, ...) for values out of range or an
/// unreachable porosity.
BuildResult buildAgglomerate(const Shape& shape, const BuildParams& p);

/// Number of particles for the target: round((1 - porosity) V / (4/3 pi r^3 (1 + spread^2))),
/// E[(1 + spread U)^3] = 1 + spread^2 for U uniform in [-1, 1].
long particleCountFor(double volume_m3, const BuildParams& p);

}  // namespace ibond
