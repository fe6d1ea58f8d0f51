// Fragments of a crushed agglomerate at the end of a run, for solver_stats.json ("fragments"):
//   a fragment is a connected component of the particles over the intact bonds (union-find);
//   a contact between fragments is a sphere-sphere contact_on event (events.csv) whose two particles lie in
//   different final fragments, i.e. fragments that touched after their bonds were gone (or never had one).
// Multi-sphere clumps have no bonds: every body is its own fragment.
#pragma once
#include <vector>

#include "solver/simulation.hpp"

namespace ibond {

struct FragmentSummary {
  int count = 0;              ///< fragments (a single particle counts as one)
  int largest_particles = 0;  ///< particles of the largest fragment
  int single_particles = 0;   ///< fragments of one particle
  long contacts_between_fragments = 0;  ///< sphere-sphere contact_on events between different fragments
};

FragmentSummary fragmentSummary(const System& sys, const std::vector<EventRecord>& events);

}  // namespace ibond
