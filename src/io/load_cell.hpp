// The load cell of the test machine ([rig] force_offset_N, force_drift_N_per_s): what the recorded ("measured")
// force columns of force_displacement.csv show for a true force F at time t,
//   F_measured = F + offset + drift t      [N],
// a zero offset and a linear drift of the cell (both 0 by default: measured = true). The true forces stay in
// their own columns (plate_force_true_N, pin_force_true_N); every energy and every result in solver_stats.json
// uses the true force.
#pragma once
#include "io/case.hpp"

namespace ibond {

inline double loadCellReading(const RigInput& rig, double force_N, double t_s) {
  return force_N + rig.force_offset_N + rig.force_drift_N_per_s * t_s;
}

}  // namespace ibond
