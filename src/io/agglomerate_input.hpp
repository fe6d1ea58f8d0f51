// The agglomerate of a case: read from particles.csv (+ bonds.csv or the gap rule) or generated.
#pragma once
#include <optional>
#include <string>

#include "core/types.hpp"
#include "io/case.hpp"

namespace ibond {

/// What loadAgglomerate did (for the run log).
struct AgglomerateReport {
  bool generated = false;         ///< from [agglomerate.generate] rather than particles_csv
  bool gap_rule_bonds = false;    ///< bonds made by the gap rule (no bonds_csv)
  int removed_particles = 0;      ///< generated only: particles outside the largest bonded cluster
  std::string source;             ///< particles file, or "<case>: agglomerate.generate"
  int clump_members = 0;          ///< multisphere: member spheres of the clump
  double envelope_volume_m3 = 0;  ///< multisphere filled from [agglomerate.generate]: 4/3 pi a b c
  std::optional<PlacementRecord> placement;  ///< [agglomerate.placement] applied (core/placement.hpp)
};

/// Reads the CSVs or generates the packing (bonds by the gap rule when there is no bonds_csv; a generated
/// agglomerate keeps only its largest bonded cluster), then validateAgglomerate(). Throws InputError.
Agglomerate loadAgglomerate(const Case& c, AgglomerateReport* report = nullptr);

/// Vertical extent of the particles: bottom = min(z - r), top = max(z + r). Requires particles.
struct ZExtent {
  double bottom = 0, top = 0;
  double height() const { return top - bottom; }
};
ZExtent zExtent(const Agglomerate& a);

/// Agglomerate height max(z + r) - min(z - r) [m].
inline double agglomerateHeight(const Agglomerate& a) { return zExtent(a).height(); }

}  // namespace ibond
