// Random dense packing of primary spheres inside a container (the analytic sphere / ellipsoid of a case file,
// or any shape through PackingContainer, see geometry/shape_container.hpp), and the gap rule for bonds.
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
#include <memory>
#include <random>
#include <string>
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

/// The region the particles are packed into: "clearance" is the signed distance of a centre to the surface
/// (positive inside). Implementations must be deterministic.
class PackingContainer {
 public:
  virtual ~PackingContainer() = default;
  virtual double volume() const = 0;                    ///< [m^3]
  virtual double clearance(const Vec3& c) const = 0;    ///< [m], positive inside
  virtual bool holds(const Vec3& c, double r) const = 0;  ///< ball (c, r) fully inside
  /// c itself if the ball (c, r) lies inside, else a centre near c whose ball does.
  virtual Vec3 pushInside(const Vec3& c, double r) const = 0;
  /// A point drawn uniformly inside (consumes draws of rng only through uniform01-style rng() calls).
  virtual Vec3 randomPoint(std::mt19937_64& rng) const = 0;
  /// Radius of the largest ball that fits [m], and how the error message names it.
  virtual double largestBallRadius() const = 0;
  virtual std::string largestBallName() const = 0;
};

/// The exact sphere / ellipsoid container of PackingParams (validated).
std::unique_ptr<PackingContainer> makeEllipsoidContainer(const PackingParams& p);

/// Dense random packing; particle ids are 0..N-1. Throws InputError for impossible parameters.
std::vector<Particle> generatePacking(const PackingParams& p);

/// Dense random packing of `count` spheres with radii uniform in r_mean (1 +- radius_spread), r_mean set so
/// that the solid fraction in `box` is exactly solid_fraction. generatePacking(p) is this with
/// makeEllipsoidContainer(p).
std::vector<Particle> generatePacking(const PackingContainer& box, int count, double radius_spread,
                                      double solid_fraction, std::uint64_t seed);

/// Uniform double in [0, 1) from the top 53 bits of one draw (platform independent).
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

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

/// Sizes of the bonded clusters (connected components), largest first.
std::vector<int> clusterSizes(const Agglomerate& a);

}  // namespace ibond
