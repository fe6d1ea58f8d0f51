// Packing, gap-rule bonding and cluster filter of an agglomerate built from a shape (agglomerate_builder.hpp).
#include "geometry/agglomerate_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/packing.hpp"
#include "geometry/analytic_shapes.hpp"
#include "geometry/shape_container.hpp"

namespace ibond {
namespace {

constexpr double kPi = 3.14159265358979323846;

void check(bool ok, const std::string& option, double value, const std::string& allowed) {
  if (!ok) throw InputError(fmt::format("{} = {} is out of range (allowed: {})", option, value, allowed));
}

void validate(const BuildParams& p) {
  check(std::isfinite(p.primary_radius_m) && p.primary_radius_m > 0, "--primary-radius", p.primary_radius_m,
        "finite and > 0 m");
  check(p.radius_spread >= 0 && p.radius_spread < 1, "--radius-spread", p.radius_spread, "0 <= S < 1");
  check(p.porosity >= 0.36 && p.porosity < 1, "--porosity", p.porosity, "0.36 <= P < 1");
  check(p.bond_radius_ratio > 0 && p.bond_radius_ratio <= 1, "--bond-radius-ratio", p.bond_radius_ratio, "0 < Q <= 1");
  check(p.bond_gap_ratio >= 0 && p.bond_gap_ratio <= 1, "--bond-gap-ratio", p.bond_gap_ratio, "0 <= G <= 1");
}

/// Distance-field spacing: a sixth of the smallest primary radius, coarsened so that the grid stays below
/// ~160 points along the longest side of the bounding box.
double fieldSpacing(const Shape& shape, const BuildParams& p) {
  const double fine = p.primary_radius_m * (1 - p.radius_spread) / 6;
  return std::max(fine, shape.boundingBox().size().maxCoeff() / 160);
}

}  // namespace

long particleCountFor(double volume_m3, const BuildParams& p) {
  const double r = p.primary_radius_m;
  return std::lround((1 - p.porosity) * volume_m3 /
                     (4.0 / 3.0 * kPi * r * r * r * (1 + p.radius_spread * p.radius_spread)));
}

BuildResult buildAgglomerate(const Shape& shape, const BuildParams& p) {
  validate(p);
  const long n = particleCountFor(shape.volume(), p);
  if (n < 2 || n > p.max_particles)
    throw InputError(fmt::format("--primary-radius = {} m with --porosity = {} gives {} particles in this shape of "
                                 "volume {:.6g} m^3 (allowed: 2 .. {} particles)",
                                 p.primary_radius_m, p.porosity, n, shape.volume(), p.max_particles));
  BuildResult res;
  std::unique_ptr<PackingContainer> box;
  if (const auto* sq = dynamic_cast<const SuperquadricShape*>(&shape); sq && sq->kind() != "superquadric") {
    PackingParams pp;
    pp.shape = sq->kind() == "sphere" ? PackingShape::Sphere : PackingShape::Ellipsoid;
    pp.semi_axes = sq->params().semi_axes;
    box = makeEllipsoidContainer(pp);
    res.exact_container = true;
  } else {
    res.field_spacing_m = fieldSpacing(shape, p);
    box = std::make_unique<ShapeContainer>(shape, res.field_spacing_m);
  }
  Agglomerate& a = res.agglomerate;
  try {
    a.particles = generatePacking(*box, static_cast<int>(n), p.radius_spread, 1 - p.porosity, p.seed);
  } catch (const InputError& e) {
    throw InputError(fmt::format("--porosity = {} (solid fraction {:.6g}): {}", p.porosity, 1 - p.porosity, e.what()));
  }
  res.packed_particles = static_cast<int>(a.particles.size());
  a.bonds = bondsByGapRule(a.particles, p.bond_gap_ratio, p.bond_radius_ratio);
  res.clusters = clusterSizes(a);
  keepLargestCluster(a);
  for (size_t k = 0; k < a.particles.size(); ++k) a.particles[k].id = static_cast<long>(k);
  return res;
}

}  // namespace ibond
