// From a checked case to a finished run, shared by `ibond run`, `ibond compare` and the tests:
//   agglomerate (io/agglomerate_input.hpp) -> Setup (io/setup.hpp) -> System -> settled inertial start under a
//   preload (settle.hpp) -> runSimulation, optionally only up to until_s (the protocol cut there: a capped run
//   whose cost is extrapolated, `ibond compare --explicit-until-s`), or until a wall-time budget is spent (`ibond run
//   --wall-time-limit-s`: the protocol is then cut at the time reached).
#pragma once
#include <limits>
#include <memory>

#include "core/types.hpp"
#include "io/agglomerate_input.hpp"
#include "io/case.hpp"
#include "io/setup.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"

namespace ibond {

struct CaseRun {
  Case c;
  Agglomerate agglomerate;
  AgglomerateReport agglomerate_report;  ///< what loading it did (placement applied)
  Setup setup;                     ///< segments: the whole protocol
  std::vector<Segment> segments;   ///< what was run (cut at until_s)
  std::unique_ptr<System> sys;
  RunResult result;
  double protocol_end_s = 0;       ///< end of the whole protocol [s]
  bool capped = false;             ///< the run stopped at until_s < protocol_end_s
};

/// The protocol up to until_s (segments after it dropped, the one containing it shortened).
std::vector<Segment> cutProtocol(const std::vector<Segment>& segments, double until_s);

/// Builds and runs case c (progress on stderr unless quiet); until_s: stop there (inf: the whole protocol).
/// wall_time_limit_s: a wall-time budget counted from wall_start_s (a wallClock() value; NaN: this call), which
/// includes building the agglomerate and the system; once spent, the run stops cleanly after the current step
/// (RunSettings::wall_deadline), the protocol is cut at the time reached and the result says so (stopped_at_s).
CaseRun runCase(const Case& c, bool quiet, double until_s = std::numeric_limits<double>::infinity(),
                double wall_time_limit_s = std::numeric_limits<double>::infinity(),
                double wall_start_s = std::numeric_limits<double>::quiet_NaN());

}  // namespace ibond
