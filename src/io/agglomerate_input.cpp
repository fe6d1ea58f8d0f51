// Loading the agglomerate of a case (see agglomerate_input.hpp).
#include "io/agglomerate_input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/clump.hpp"
#include "core/errors.hpp"
#include "core/packing.hpp"
#include "io/csv.hpp"

namespace ibond {

namespace {
/// bond.per_bond_values of yade_cohfrict (models/yade_bond.hpp): 0 or 1, and 1 needs the six value columns of
/// bonds.csv (types.hpp BondValues) on every bond.
void checkPerBondValues(const Case& c, const Agglomerate& a) {
  if (c.bond.model != "yade_cohfrict") return;
  const double flag = c.bond["per_bond_values"];
  if (flag != 0 && flag != 1)
    throw InputError(fmt::format("{}: [bond] per_bond_values: {} must be 0 (formulas) or 1 (bonds.csv columns)",
                                 c.file.string(), flag));
  if (flag == 0) return;
  const std::string src = c.agglomerate.bonds_csv ? c.agglomerate.bonds_csv->string() : std::string("the gap rule");
  for (const BondSpec& b : a.bonds)
    if (!b.values)
      throw InputError(fmt::format(
          "{}: bond model 'yade_cohfrict' with per_bond_values = 1 needs the bonds.csv columns kn_N_per_m, "
          "ks_N_per_m, kr_Nm_per_rad, ktw_Nm_per_rad, normal_strength_N, shear_strength_N; the bonds from {} have "
          "none (set per_bond_values = 0 to use Yade's formulas)",
          c.file.string(), src));
}
}  // namespace

Agglomerate loadAgglomerate(const Case& c, AgglomerateReport* report) {
  const AgglomerateInput& in = c.agglomerate;
  AgglomerateReport r;
  Agglomerate a;
  if (in.representation == Representation::Multisphere) {
    Clump clump;
    if (in.clump_csv) {
      r.source = in.clump_csv->string();
      std::vector<Vec3> centres;
      std::vector<double> radii;
      readClumpCsv(*in.clump_csv, centres, radii);
      validateClump(centres, radii, r.source);
      clump = unionMassProperties(centres, radii);
    } else {
      r.source = c.file.string() + ": agglomerate.clump_spheres";
      r.generated = true;
      clump = clumpFillingShape(*in.generate, in.clump_spheres, in.clump_fill_grid);
      const Vec3& e = in.generate->semi_axes;
      r.envelope_volume_m3 = 4.0 / 3.0 * 3.141592653589793 * e.x() * e.y() * e.z();
    }
    r.clump_members = static_cast<int>(clump.radii.size());
    if (report) *report = r;
    return clumpAgglomerate(clump);
  }
  if (in.particles_csv) {
    r.source = in.particles_csv->string();
    a.particles = readParticlesCsv(*in.particles_csv);
    r.gap_rule_bonds = !in.bonds_csv;
    a.bonds = in.bonds_csv ? readBondsCsv(*in.bonds_csv, a.particles)
                           : bondsByGapRule(a.particles, in.bond_gap_ratio, in.bond_radius_ratio);
  } else if (in.generate) {
    r.source = c.file.string() + ": agglomerate.generate";
    r.generated = r.gap_rule_bonds = true;
    try {
      a.particles = generatePacking(*in.generate);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", r.source, e.what()));
    }
    a.bonds = bondsByGapRule(a.particles, in.bond_gap_ratio, in.bond_radius_ratio);
    r.removed_particles = keepLargestCluster(a);
  } else {
    throw InputError(fmt::format("{}: agglomerate: no particle source (particles_csv or [agglomerate.generate])",
                                 c.file.string()));
  }
  validateAgglomerate(a, in.overlap_tolerance, r.source);
  checkPerBondValues(c, a);
  if (in.placement) r.placement = applyPlacement(a, *in.placement, c.pin.center_x_m, c.pin.center_y_m);
  if (report) *report = r;
  return a;
}

ZExtent zExtent(const Agglomerate& a) {
  if (a.particles.empty()) throw std::invalid_argument("zExtent: empty agglomerate");
  ZExtent e{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Clump& k : a.clumps)  // a multi-sphere body: the extent of its members
    for (std::size_t m = 0; m < k.radii.size(); ++m)
      e.bottom = std::min(e.bottom, k.centres[m].z() - k.radii[m]), e.top = std::max(e.top, k.centres[m].z() + k.radii[m]);
  if (!a.clumps.empty()) return e;
  for (const Particle& p : a.particles) {
    e.bottom = std::min(e.bottom, p.x.z() - p.radius);
    e.top = std::max(e.top, p.x.z() + p.radius);
  }
  return e;
}

}  // namespace ibond
