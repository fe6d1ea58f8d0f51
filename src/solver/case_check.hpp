// `ibond check CASE`: validates a case without running it. What `ibond run` checks before it integrates is checked
// (the case file and its overrides, the agglomerate's files or its generation and placement, the protocol, the
// System's construction; not the settling under a preload, which is a solve), and a summary says what the run would integrate: particles, bonds, radii and height [m], models,
// mode and integrator, equations and Jacobian entries, the explicit critical step sqrt(m_min / K_max) [s] and what
// the protocol would cost an explicit integrator at the case's safety factor, the protocol's segments (duration
// [s], plate speed [m/s], end displacement [m]) and the outputs (samples, snapshots). Nothing is written.
#pragma once
#include <string>

#include "io/case.hpp"

namespace ibond {

/// The summary of a checked case (throws InputError, as `ibond run` would, for anything wrong with it).
std::string caseCheckReport(const Case& c);

}  // namespace ibond
