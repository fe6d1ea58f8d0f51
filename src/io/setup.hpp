// From a validated case and its agglomerate to the solver's inputs: rig positions, the system configuration and
// the resolved protocol (times, plate displacements and speeds).
//   pin face  z_pin = top_z_m, or the height of first contact (core/placement.hpp: pinFirstContactZ; the lowest
//             particle over the face touches it at t = 0, or a particle beyond it touches the rim)
//   plate     z_p0  = max(z + r) + initial_gap_m, displacement d(0) = preload_displacement_m
//   a moving segment to displacement d1 at speed v lasts |d1 - d0| / v; to_height_fraction f means d1 = f H,
//   H = max(z + r) - min(z - r).
#pragma once
#include <vector>

#include "core/types.hpp"
#include "io/case.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"

namespace ibond {

struct Setup {
  SystemConfig config;
  std::vector<Segment> segments;
  double height_m = 0;
};

/// Throws InputError naming the protocol segment (file and line) for a zero-length or unreachable segment.
Setup makeSetup(const Case& c, const Agglomerate& a);

}  // namespace ibond
