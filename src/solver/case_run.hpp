// From a checked case to a finished run, shared by `ibond run`, `ibond compare` and the tests:
//   agglomerate (io/agglomerate_input.hpp) -> Setup (io/setup.hpp) -> System -> settled inertial start under a
//   preload (settle.hpp) -> runSimulation, optionally only up to until_s (the protocol cut there: a capped run
//   whose cost is extrapolated, `ibond compare --explicit-until-s`).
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
CaseRun runCase(const Case& c, bool quiet, double until_s = std::numeric_limits<double>::infinity());

}  // namespace ibond
