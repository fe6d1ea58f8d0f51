// Output files of `ibond run --out DIR` (CSV with SI units in every column name, written atomically):
//   force_displacement.csv  time_s, plate_displacement_m (the commanded crosshead displacement, which is also what
//                           the machine's displacement transducer records), plate_force_N and pin_force_N (the
//                           load-cell reading, "measured": true + [rig] offset + drift t, io/load_cell.hpp),
//                           plate_force_true_N, pin_force_true_N (the contact forces), specimen_displacement_m
//                           (crosshead minus rig deflection: the true compression between pin face and plate),
//                           rig_deflection_m (C_m F, 0 for a rigid rig), intact_bonds, contacts,
//                           energy columns [J] (stored incl. rig_energy_J, dissipated, plate work, balance error)
//   steps.csv               every accepted step (every 100th of an explicit run): time_s, step_size_s, the
//                           cumulative newton_convergence_failures and error_test_failures, wall_s (wall time
//                           since the start of the run)
//   events.csv              every root event: time_s, plate_displacement_m, kind, id_a, id_b, target,
//                           tensile_stress_Pa, shear_stress_Pa, cascade_generation
//   solver_stats.json       CVODE counters (summed over re-initialisations), step sizes vs the explicit critical
//                           step, event costs, time split, energy balance, key results, and which state
//                           components limited the step size (largest weighted local error per step); with the
//                           explicit integrator an "explicit" block (steps, critical steps, wall time per step);
//                           results.fragments: the final fragments and the contacts made between them (fragments.hpp);
//                           "non_physical": overrides such as --mass-scaling (also a "# non-physical:" first line
//                           of force_displacement.csv); "klu_factor": the largest KLU factor of the integrator
//                           (lu_nnz_max = KLU's lnz + unz, offdiagonal_nnz_max = nzoff, their sum over
//                           jacobian_nnz); "memory": peak_rss_bytes of the process; time_s.cpu_user /
//                           cpu_system: CPU time of the process [s]; "wall_time_limit": the budget of
//                           `ibond run --wall-time-limit-s` (limit_s, null without one), whether it stopped the run
//                           and the protocol time / plate displacement reached against the whole protocol's
//                           end time and largest commanded displacement (the outputs cover what was reached)
//   final_particles.csv     id, x_m, y_m, z_m, radius_m (readable as particles.csv), removed (1: a loose particle
//                           or a member of a loose fragment taken out of the run, solver.remove_loose_particles;
//                           its position at the removal)
//   final_bonds.csv         i, j, radius_m, broken, break_time_s, break_mode
#pragma once
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/types.hpp"
#include "io/case.hpp"
#include "solver/simulation.hpp"

namespace ibond {

/// The statistics and key results of a run (the content of solver_stats.json).
/// What produced the outputs: ibond's version, git commit (and whether the tree was modified), build type, and the
/// SUNDIALS and SuiteSparse versions it was compiled against (solver_stats.json "ibond"; core/build_info.hpp).
nlohmann::json provenance();

nlohmann::json runSummary(const Case& c, const System& sys, const std::vector<Segment>& segs, const RunResult& r);

/// The "explicit" block of solver_stats.json (step statistics of the explicit integrator; null for the others).
nlohmann::json explicitSummary(const RunResult& r);

/// Writes all output files into dir (created if missing); each file atomically.
void writeOutputs(const std::filesystem::path& dir, const Case& c, const Agglomerate& a, const System& sys,
                  const std::vector<Segment>& segs, const RunResult& r);

}  // namespace ibond
