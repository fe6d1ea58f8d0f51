// Case + agglomerate -> SystemConfig and protocol segments (see setup.hpp).
#include "io/setup.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/errors.hpp"
#include "core/placement.hpp"
#include "io/agglomerate_input.hpp"

namespace ibond {

Setup makeSetup(const Case& c, const Agglomerate& a) {
  Setup s;
  const ZExtent z = zExtent(a);
  s.height_m = z.height();
  SystemConfig& cfg = s.config;
  cfg.mode = c.solver.mode;
  cfg.relaxation_time_s = c.solver.relaxation_time_s;
  cfg.drag_frame = c.solver.drag_frame;
  cfg.material = c.material;
  cfg.bond = c.bond;
  cfg.contact = c.contact;
  cfg.pin = c.pin;
  // The pin face at the first touching height (placement.hpp); a clump: at its lowest member (zExtent).
  if (!cfg.pin.top_z_m)
    cfg.pin.top_z_m = a.clumps.empty() ? pinFirstContactZ(a, c.pin.center_x_m, c.pin.center_y_m, c.pin.radius_m)
                                       : z.bottom;
  cfg.plate = c.plate;
  cfg.plate_z0_m = z.top + c.plate.initial_gap_m;
  cfg.neighbour_skin_ratio = c.solver.neighbour_skin_ratio;
  cfg.assembly_threads = c.solver.assembly_threads;
  {  // a new pair interacts from the dmt tail range on: the skin must reach beyond it (system_neighbours.cpp)
    const ModelParams& m = c.contact;
    const double range = m.model == "dmt" && m["vdw_cutoff_distance_m"] > 0 && std::isfinite(m["vdw_range_m"])
                             ? m["vdw_range_m"]
                             : 0.0;
    double rmean = 0;
    for (const Particle& p : a.particles) rmean += p.radius / double(a.particles.size());
    if (range > 0 && !(c.solver.neighbour_skin_ratio * rmean > range))
      throw InputError(c.file.string() + ": solver.neighbour_skin_ratio: " + fmt::format("{:g}", c.solver.neighbour_skin_ratio) +
                       " gives a skin of " + fmt::format("{:g}", c.solver.neighbour_skin_ratio * rmean) +
                       " m, not beyond the dmt tail range contact.vdw_range_m = " + fmt::format("{:g}", range) +
                       " m (allowed: (vdw_range_m / mean radius, 100] = (" + fmt::format("{:g}", range / rmean) +
                       ", 100])");
  }
  cfg.rig_compliance_m_per_N = c.rig.compliance_m_per_N;

  double t = 0, d = c.plate.preload_displacement_m;
  for (const SegmentInput& in : c.protocol) {
    const std::string where = c.file.string() + ":" + std::to_string(in.line) + ": protocol segment '" + in.name + "'";
    Segment seg;
    seg.name = in.name;
    seg.t_start = t;
    seg.d_start = d;
    if (in.hold_s) {
      seg.v = 0;
      seg.t_end = t + *in.hold_s;
    } else {
      const double target = in.to_displacement_m ? *in.to_displacement_m : *in.to_height_fraction * s.height_m;
      if (std::abs(target - d) <= 1e-12 * s.height_m)
        throw InputError(where + ": target displacement " + std::to_string(target) +
                         " m equals the current one (a moving segment must move)");
      seg.v = target > d ? in.speed_m_per_s : -in.speed_m_per_s;
      seg.t_end = t + std::abs(target - d) / in.speed_m_per_s;
      d = target;
    }
    t = seg.t_end;
    s.segments.push_back(seg);
  }
  return s;
}

}  // namespace ibond
