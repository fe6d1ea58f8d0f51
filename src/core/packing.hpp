// Random dense packing of primary spheres inside a sphere or an ellipsoid, and the gap rule for bonds.
//
// Packing ("grow and relax"): N centres are drawn uniformly inside the shape with radii
// r_k = s * r_mean * (1 + spread * U(-1,1)); the common scale s is grown step by step while a relaxation
// removes overlaps (pairwise push-apart along the centre line, each sphere kept fully inside the shape),
// until the solid fraction  phi = sum(4/3 pi r^3) / V_shape  reaches the target or the packing jams.
// Gap rule: particles i, j are bonded when their surface gap  |x_j - x_i| - r_i - r_j  is below
// gap_ratio * (r_i + r_j); the bond radius is  bond_radius_ratio * min(r_i, r_j).
// Deterministic for a given seed (std::mt19937_64, no platform-dependent distributions).
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace ibond {

enum class PackingShape { Sphere, Ellipsoid };

struct PackingParams {
  PackingShape shape = PackingShape::Sphere;
  Vec3 semi_axes{50e-6, 50e-6, 50e-6};  ///< [m]; a sphere uses semi_axes.x() as its radius
  int count = 1000;                      ///< number of primary particles N
  double radius_spread = 0.2;            ///< radii uniform in r_mean (1 +- spread), 0 <= spread < 1
  double solid_fraction = 0.55;          ///< target phi = 1 - porosity
  std::uint64_t seed = 1;
};

/// Dense random packing; particle ids are 0..N-1. Throws InputError for impossible parameters.
std::vector<Particle> generatePacking(const PackingParams& p);

/// Distance of c to the surface of the packing's shape (centred at the origin), positive inside, negative outside.
double shapeClearance(const PackingParams& p, const Vec3& c);

/// All index pairs (i < j) whose surface gap is below gap_ratio * (r_i + r_j) (negative gap = overlap),
/// found with a cell list. Sorted by (i, j).
std::vector<std::pair<int, int>> pairsWithGapBelow(const std::vector<Particle>& particles, double gap_ratio);

/// Bonds by the gap rule (see header comment).
std::vector<BondSpec> bondsByGapRule(const std::vector<Particle>& particles, double gap_ratio,
                                     double bond_radius_ratio);

/// Keeps the largest bonded cluster, drops every other particle and re-indexes the bonds.
/// Returns the number of particles removed.
int keepLargestCluster(Agglomerate& a);

}  // namespace ibond
