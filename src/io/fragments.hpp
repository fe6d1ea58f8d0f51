// Fragments of a crushed agglomerate at the end of a run, for solver_stats.json ("fragments"):
//   a fragment is a connected component of the particles over the intact bonds (union-find);
//   a contact between fragments is a sphere-sphere contact_on event (events.csv) whose two particles lay in
//   different fragments at its time: not connected by the bonds intact then (a pair of unbonded neighbours that
//   touches while its agglomerate is still whole does not count).
// Multi-sphere clumps have no bonds: every body is its own fragment.
#pragma once
#include <vector>

#include "solver/simulation.hpp"

namespace ibond {

struct FragmentSummary {
  int count = 0;              ///< fragments (a single particle counts as one)
  int largest_particles = 0;  ///< particles of the largest fragment
  int single_particles = 0;   ///< fragments of one particle
  long contacts_between_fragments = 0;  ///< sphere-sphere contact_on events between fragments separate at that time
};

FragmentSummary fragmentSummary(const System& sys, const std::vector<EventRecord>& events);

}  // namespace ibond
