// Case -> run (see case_run.hpp).
#include "solver/case_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/agglomerate_input.hpp"
#include "solver/settle.hpp"

namespace ibond {

std::vector<Segment> cutProtocol(const std::vector<Segment>& segments, double until_s) {
  std::vector<Segment> out;
  for (const Segment& s : segments) {
    if (s.t_start >= until_s) break;
    out.push_back(s);
    if (s.t_end > until_s) out.back().t_end = until_s;
  }
  if (out.empty()) throw InputError("the run is cut before the protocol starts");
  return out;
}

CaseRun runCase(const Case& c, bool quiet, double until_s, double wall_time_limit_s, double wall_start_s) {
  if (std::isnan(wall_start_s)) wall_start_s = wallClock();
  CaseRun run;
  run.c = c;
  run.agglomerate = loadAgglomerate(c, &run.agglomerate_report);
  run.setup = makeSetup(c, run.agglomerate);
  run.protocol_end_s = run.setup.segments.back().t_end;
  run.capped = until_s < run.protocol_end_s;
  run.segments = run.capped ? cutProtocol(run.setup.segments, until_s) : run.setup.segments;
  run.sys = std::make_unique<System>(run.agglomerate, run.setup.config);
  System& sys = *run.sys;
  if (!quiet)
    std::fprintf(stderr, "ibond: %s: %d particles, %d bonds, %ld equations, Jacobian nnz %ld, mode %s%s\n",
                 c.file.c_str(), sys.numParticles(), sys.numBonds(), long(sys.size()), long(sys.pattern().nnz()),
                 c.solver.mode == SolverMode::QuasiStatic ? "quasi-static" : "inertial",
                 c.solver.integrator == IntegratorChoice::Explicit ? ", explicit integrator" : "");
  RunSettings rs{c.solver, c.output.samples_per_segment, !quiet, {}};
  rs.wall_deadline = wall_start_s + wall_time_limit_s;
  rs.snapshots_per_segment = c.output.snapshots_per_segment;
  if (run.setup.config.mode == SolverMode::Inertial && run.segments.front().d_start > 0)
    rs.start_state = settledInertialStart(run.agglomerate, run.setup.config, sys, c.solver, run.segments.front());
  run.result = runSimulation(sys, run.segments, rs);
  RunResult& r = run.result;
  r.wall_time_limit_s = wall_time_limit_s;
  r.protocol_end_s = run.protocol_end_s;
  r.protocol_max_displacement_m = 0;
  for (const Segment& s : run.setup.segments)
    r.protocol_max_displacement_m =
        std::max({r.protocol_max_displacement_m, s.d_start, s.d_start + s.v * (s.t_end - s.t_start)});
  if (!std::isnan(r.stopped_at_s)) run.segments = cutProtocol(run.segments, r.stopped_at_s);
  return run;
}

}  // namespace ibond
