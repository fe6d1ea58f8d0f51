// The summary of `ibond check` (case_check.hpp).
#include "solver/case_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/agglomerate_input.hpp"
#include "io/setup.hpp"
#include "solver/explicit_integrator.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"

namespace ibond {

std::string caseCheckReport(const Case& c) {
  const Agglomerate a = loadAgglomerate(c, nullptr);
  const Setup setup = makeSetup(c, a);
  const System sys(a, setup.config);
  double rmin = HUGE_VAL, rmax = 0;
  for (const Particle& p : a.particles) rmin = std::min(rmin, p.radius), rmax = std::max(rmax, p.radius);
  const bool quasi_static = c.solver.mode == SolverMode::QuasiStatic;
  std::string integrator = "explicit";
  if (c.solver.integrator != IntegratorChoice::Explicit) {
    integrator = integratorKind(c.solver.mode, c.solver.integrator) == IntegratorKind::Ida ? "ida" : "cvode";
    if (c.solver.integrator == IntegratorChoice::Auto) integrator = "auto (" + integrator + ")";
    integrator += fmt::format(", BDF order <= {}{}", bdfMaxOrder(c.solver), c.solver.max_order > 0 ? "" : " (automatic)");
  }
  std::string s = fmt::format("case: {}{}\n", c.file.string(), c.title.empty() ? "" : " (" + c.title + ")");
  s += fmt::format("agglomerate: {} particles (radius {:.3g} to {:.3g} m), {} bonds, height {:.4g} m\n",
                   a.particles.size(), rmin, rmax, a.bonds.size(), setup.height_m);
  s += fmt::format("models: bond {}, contact {}; mode {}, integrator {}\n", c.bond.model, c.contact.model,
                   quasi_static ? "quasi-static" : "inertial", integrator);
  s += fmt::format("system: {} equations, {} Jacobian entries\n", sys.size(), sys.pattern().nnz());
  const std::vector<Segment>& segs = setup.segments;
  const double duration = segs.back().t_end - segs.front().t_start;
  // The step of the explicit integrator (explicit_integrator.hpp): h = S (sqrt(1 + zeta^2) - zeta) h_crit, with the
  // damping ratios of the inertial mode that it integrates (a quasi-static system has none of its dashpots).
  const double h_crit = sys.explicitCriticalStep(), S = c.solver.explicit_safety_factor;
  s += fmt::format("explicit critical step sqrt(m_min / K_max) over the bonds: {:.4g} s; ", h_crit);
  if (quasi_static) {
    s += fmt::format("at the safety factor {} an explicit run of this protocol (inertial mode) takes at least {:.3g} "
                     "steps of at most {:.4g} s (its dashpots and stiffening contacts shorten them)\n",
                     S, duration / (S * h_crit), S * h_crit);
  } else {
    const double damping = explicitDampingFactor(sys), h = S * damping * h_crit;
    s += fmt::format("at the safety factor {} and the damping factor {:.3g} (largest damping ratio {:.3g}) an "
                     "explicit run of this protocol takes {:.3g} steps of {:.4g} s (more once contacts stiffen it)\n",
                     S, damping, sys.maxDampingRatio(), duration / h, h);
  }
  s += fmt::format("protocol: {} segment(s), {:.6g} s\n", segs.size(), duration);
  for (const Segment& g : segs)
    s += fmt::format("  {}: {:.6g} s, plate speed {:.4g} m/s, displacement {:.4g} -> {:.4g} m\n", g.name,
                     g.t_end - g.t_start, g.v, g.d_start, g.d_start + g.v * (g.t_end - g.t_start));
  const int snaps = c.output.snapshots_per_segment;
  s += fmt::format("outputs: {} samples per segment; {}\n", c.output.samples_per_segment,
                   snaps > 0 ? fmt::format("{} snapshots per segment ({} files)", snaps, 1 + snaps * segs.size())
                             : std::string("no snapshots"));
  s += "ok: the case is valid (nothing was run or written)\n";
  return s;
}

}  // namespace ibond
