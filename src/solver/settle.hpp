// The settled start of a preloaded inertial run.
//
// With [plate] preload_displacement_m > 0 the agglomerate first settles to static equilibrium under the preload
// (F_i = 0, T_i = 0 for every particle, Maxwell variables w at their initial values). The quasi-static mode does
// this inside the run (Relaxer, pseudo-transient continuation on the overdamped equations). The inertial mode
// starts from the same equilibrium, at rest: the same relaxation runs on a quasi-static twin of the system (same
// agglomerate, laws and rig; drag instead of inertia, which does not change the equilibrium), and its particle
// coordinates (x_i, Gibbs vector g_i) and Maxwell variables are copied into the inertial layout with v_i = 0 and
// omega_i = 0. Both systems start from the same reference rotations, so g copies unchanged. This is the settling
// stage an explicit DEM code runs before the test, done in one Newton relaxation; without it the plate would
// overlap the top particles by the preload at t = 0 and launch them.
#pragma once
#include <vector>

#include "core/types.hpp"
#include "io/case.hpp"
#include "solver/relaxation.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"

namespace ibond {

class Relaxer;

/// Iterations of one settling relaxation. Settling runs once per run, so its cap is generous: a slow mechanism of
/// the frictionless pin and plate (the agglomerate tipping on its two contacts) is a soft mode, which the residual
/// merit (solver.relaxation_merit = residual) follows at a pseudo-time step that grows only by the residual's ratio
/// per iteration. Measured on the N = 1 000 scaling template with seed 9 (README, Status): on the residual merit
/// the residual stalled near 250 for ~150 iterations and converged after 290 (about 20 s; with the earlier cap of
/// 200 the run failed with residual 137); on the energy merit (the default) it settled in 19.
constexpr int kSettleMaxIterations = 1000;

/// One settling relaxation of y in place to equilibrium at t under the plate position at t (tolerance 1e-2, at most
/// kSettleMaxIterations). It stops early with needs_rebuild when a particle reaches the neighbour list's validity
/// radius (relaxation.hpp): the quasi-static run then rebuilds the list there and settles on (Simulation's settle),
/// from the stopped one's pseudo-time step dtau0 (RelaxationStats::dtau; 0: h_ref).
RelaxationStats settleOnce(Relaxer& relaxer, double t, double* y, double h_ref, double dtau0 = 0);

/// Throws SolverError when a settling did not converge: not to 1e-2 and not below 1 either (below 1 what still
/// moves is a slow mechanism the integrator resolves), or still asking for a neighbour-list rebuild.
void checkSettled(const RelaxationStats& rs);

/// settleOnce + checkSettled without rebuilds (the inertial twin below, whose layout must stay the target's);
/// returns the KLU factorisations used.
long settleUnderPreload(Relaxer& relaxer, double t, double* y, double h_ref);

/// State vector in the layout of `target` (the inertial system built from agglomerate and inertial_config) at
/// first.t_start, settled under the plate position of the first segment. Throws SolverError when the relaxation
/// does not converge.
std::vector<double> settledInertialStart(const Agglomerate& agglomerate, const SystemConfig& inertial_config,
                                         const System& target, const SolverInput& solver, const Segment& first);

}  // namespace ibond
