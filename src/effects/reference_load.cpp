// Reference load of a case (see reference_load.hpp).
#include "effects/reference_load.hpp"

#include <fmt/format.h>

#include <vector>

#include "core/errors.hpp"
#include "io/agglomerate_input.hpp"
#include "io/setup.hpp"
#include "solver/relaxation.hpp"

namespace ibond {

double protocolDuration(const Case& c) {
  const Setup setup = makeSetup(c, loadAgglomerate(c));
  return setup.segments.back().t_end - setup.segments.front().t_start;
}

double meanParticleRadius(const Case& c) {
  const Agglomerate a = loadAgglomerate(c);
  double sum = 0;
  for (const Particle& p : a.particles) sum += p.radius;
  return sum / double(a.particles.size());
}

ReferenceLoad computeReferenceLoad(const Case& c) {
  ReferenceLoad ref;
  const Agglomerate a = loadAgglomerate(c);
  Setup setup = makeSetup(c, a);
  ref.duration_s = setup.segments.back().t_end - setup.segments.front().t_start;
  const Segment* first = nullptr;
  for (const Segment& s : setup.segments)
    if (s.v != 0) {
      first = &s;
      break;
    }
  if (!first) throw InputError(c.file.string() + ": protocol: no moving segment (the reference load needs one)");
  ref.displacement_m = first->d_start + first->v * (first->t_end - first->t_start);
  ref.specimen_displacement_m = ref.displacement_m - c.plate.initial_gap_m;
  if (!(ref.specimen_displacement_m > 0))
    throw InputError(fmt::format("{}: protocol: the first moving segment ends at {} m, which does not close the initial "
                                 "gap of {} m (the reference load needs a compressed specimen)",
                                 c.file.string(), ref.displacement_m, c.plate.initial_gap_m));
  SystemConfig cfg = setup.config;
  cfg.mode = SolverMode::QuasiStatic;
  cfg.rig_compliance_m_per_N = 0;
  System sys(a, cfg);
  std::vector<double> y(sys.size()), atol(sys.size());
  sys.initialState(y.data());
  sys.absoluteTolerances(c.solver, atol.data());
  Relaxer relaxer(sys, c.solver, atol);
  constexpr int kIncrements = 20;
  for (int k = 1; k <= kIncrements; ++k) {
    const double d = ref.displacement_m * k / kIncrements;
    sys.plate() = {0.0, d, 0.0};
    const RelaxationStats st = relaxer.relax(0.0, y.data(), c.solver.max_step_s, kRelaxationTolerance, 500);
    if (!st.converged && !(st.residual < 1.0))
      throw SolverError(fmt::format("reference load: the relaxation at plate displacement {} m did not converge "
                                    "(residual {})", d, st.residual));
  }
  ref.force_N = sys.measure(0.0, y.data()).plate_force_N;
  if (!(ref.force_N > 0))
    throw InputError(fmt::format("{}: the rig-free plate force at the reference displacement {} m is {} N (the effects "
                                 "compliance and sensor need a loaded specimen)",
                                 c.file.string(), ref.displacement_m, ref.force_N));
  return ref;
}

}  // namespace ibond
