// Run settings shared by the inertial friction tests (test_friction.cpp: the sled on an incline;
// test_rolling_resistance.cpp: the sphere on the pin face): tight tolerances on positions (1e-15 m) and angles
// (1e-10 rad), steps of at most 1 us, 50 samples per segment.
#pragma once
#include "solver/simulation.hpp"

namespace ibond::friction_test {

inline RunSettings inertialSettings() {
  RunSettings rs;
  rs.solver.mode = SolverMode::Inertial;
  rs.solver.rtol = 1e-8;
  rs.solver.atol_position_m = 1e-15;
  rs.solver.atol_velocity_m_per_s = 1e-8;
  rs.solver.atol_angle_rad = 1e-10;
  rs.solver.atol_angular_velocity_rad_per_s = 1e-3;
  rs.solver.max_step_s = 1e-6;
  rs.samples_per_segment = 50;
  return rs;
}

}  // namespace ibond::friction_test
