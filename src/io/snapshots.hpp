// Particle snapshots for visualisation (case key output.snapshots_per_segment = S > 0; README "Outputs").
// The run keeps the particles at its start and at S evenly spaced times of each protocol segment, t_k = t_start +
// k (t_end - t_start) / S, k = 1..S (solver/simulation.cpp; a run stopped by its wall-time budget ends with one at
// the time reached). Each becomes one VTK XML PolyData file (ASCII; ParaView, VisIt and PyVista read it), and a
// ParaView collection gives each file its time:
//   <out>/snapshots.pvd                    the collection: timestep = t [s], file = snapshots/particles_<n>.vtp
//   <out>/snapshots/particles_<n>.vtp      n = 000000, 000001, ... in time order
// A snapshot holds, at its time t:
//   Points     the centres [m] of the spheres present: each particle (a loose particle removed before t is left
//              out), or each member sphere of a multi-sphere clump (System::spheres);
//   Verts      one vertex per sphere, so that they show without a filter;
//   Lines      one line i-j per bond intact at t;
//   PointData  id (the particle id of the input; a clump's members share their body's), radius_m [m], bonds (the
//              particle's intact bonds at t) and fragment (its connected component over the bonds intact at t,
//              numbered by size in particles: 0 is the largest, ties by the smallest particle index);
//   FieldData  time_s [s], plate_displacement_m [m], plate_z_m and pin_top_z_m [m] (the faces of plate and pin),
//              pin_radius_m, pin_center_x_m, pin_center_y_m [m] (the pin's axis is along z).
// To see spheres in ParaView: open snapshots.pvd, Glyph filter, Glyph Type Sphere, Scale Array radius_m, Scale
// Factor 2 (the sphere source's radius is 0.5). Each file is written atomically; snapshots of an earlier run in the
// same directory (snapshots.pvd, snapshots/particles_*.vtp) are removed, so that the directory describes one run.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "solver/simulation.hpp"

namespace ibond {

class System;

/// The fragment of each particle of `s` (in the order of s.particles; numbering as above).
std::vector<int> snapshotFragments(const Snapshot& s, int num_particles);

/// The .vtp text of one snapshot (particle ids and radii from sys).
std::string snapshotVtp(const System& sys, const Snapshot& s);

/// Writes snapshots.pvd and snapshots/particles_<n>.vtp into dir, or, with no snapshots, only removes an earlier
/// run's (see above).
void writeSnapshots(const std::filesystem::path& dir, const System& sys, const std::vector<Snapshot>& snapshots);

}  // namespace ibond
