// The tight quasi-static run settings shared by the verification tests that compare a run with a closed-form or
// reference answer (test_hertz, test_drag_frame, test_machine_compliance, test_neighbour_rebuild,
// test_loose_particles): rtol 1e-9, atol 1e-18 m on positions and 1e-12 rad on angles, far below the tolerances
// those tests assert; `samples` samples per protocol segment. Each test adds its own keys (max_step_s, ...).
#pragma once
#include "solver/simulation.hpp"

namespace ibond {

inline RunSettings tightRunSettings(int samples) {
  RunSettings rs;
  rs.solver.rtol = 1e-9;
  rs.solver.atol_position_m = 1e-18;
  rs.solver.atol_angle_rad = 1e-12;
  rs.samples_per_segment = samples;
  return rs;
}

}  // namespace ibond
