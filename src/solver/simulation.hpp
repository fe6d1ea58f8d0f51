// A compression test run: the protocol segments integrated, events handled, curve and statistics recorded.
//
// Integrator (integrator.hpp): IDAS in the quasi-static mode, CVODES in the inertial mode (solver.integrator), or
// the explicit velocity-Verlet stepping of the inertial mode (explicit_integrator.hpp, solver.integrator =
// "explicit": events at step granularity through the same handlers; the step log keeps every 100th step).
// In the quasi-static mode the particle coordinates are slaved: they relax in t_relax << h towards the
// equilibrium set by the Maxwell variables w and the plate, so they are taken out of IDAS' local error test
// (Newton still converges them at every step) and the step size follows w and the event times. Under CVODES
// every kink of the quasi-static path (contact onset, a freed particle) cut the step through the error test:
// measured on the default case, 2 520 steps against 749 (scripts/bench).
//
// Event handling (the cost this design is built around):
//  - contact onset/release (sphere–pin, sphere–plate, sphere–sphere): the force is continuous at delta = 0 and
//    the Jacobian pattern holds every candidate, so the event is logged and integration continues WITHOUT a
//    re-initialisation (no BDF restart);
//  - bond breakage: all bonds whose roots fired at that instant are removed together; in the quasi-static mode
//    the new topology is relaxed to equilibrium at the event time (relaxation.hpp), bonds overloaded in the
//    relaxed state break one at a time, most overloaded first, each followed by a new relaxation (the cascade is
//    resolved before integration resumes), the dissipated energy is booked, the state is put on the slow manifold
//    and the integrator restarts at the step it had before the event. In the inertial mode the ringing is
//    physical and CVODES restarts from its own initial-step estimate;
//  - rotation rebase (|g| = 1) and protocol segment ends (plate velocity jumps): re-initialisation;
//  - neighbour-list rebuild (the two largest particle displacements add up to the skin, system_neighbours.cpp):
//    new sphere–sphere candidates. Without slip states the pattern and layout are kept: the integrator gets the
//    new root functions and keeps its preconditioner, the relaxer its factorisation; once a candidate without
//    pattern blocks touches, the pattern is rebuilt. Otherwise (and then) the state is mapped into the new layout
//    and the integrator and relaxer are re-created on the new pattern (a new symbolic analysis). First step = the
//    step before, as at a rebase.
//  - loose particles (solver.remove_loose_particles): a particle without an intact bond leaves the run once it
//    carries no load (system_loose.cpp; at the start, after a breakage, a contact release, a re-initialisation or
//    a step), logged as particle_removed, its stored energy booked as removed; a removal outside an event
//    re-initialises as a force jump; with solver.loose_fragment_max_particles > 1 the same for small bonded
//    fragments (their bonds leave with them, not broken);
// Between rebuilds the KLU symbolic analysis is kept: broken bonds keep their pattern entries as explicit zeros.
#pragma once
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "io/case.hpp"
#include "solver/explicit_integrator.hpp"
#include "solver/integrator.hpp"
#include "solver/system.hpp"

namespace ibond {

/// A resolved protocol segment: plate speed v (m/s, > 0 compresses) from t_start to t_end.
struct Segment {
  std::string name;
  double t_start = 0, t_end = 0, d_start = 0, v = 0;
};

struct Sample {
  double t = 0, displacement = 0;
  Measures m;
  double plate_work = 0, drag_loss = 0, maxwell_loss = 0, damping_loss = 0, event_loss = 0, broken_energy = 0;
  double friction_loss = 0;  ///< slip work of the Hertz–Mindlin contacts [J]
  double removed_energy = 0;  ///< stored energy the loose particles took with them (contacts; inertial: also kinetic) [J]
  double initial_energy = 0;  ///< stored energy of the settled start state (reference of the balance) [J]
};

/// Energy balance of a sample: W_plate + E_stored(0) = E_stored + dissipated + lost with broken bonds + removed with
/// loose particles [J].
struct EnergyBalance {
  double stored, dissipated, error;
};
inline EnergyBalance energyBalance(const Sample& s) {
  const double stored = s.m.bond_energy_J + s.m.contact_energy_J + s.m.kinetic_energy_J + s.m.rig_energy_J;
  const double diss = s.drag_loss + s.maxwell_loss + s.damping_loss + s.friction_loss + s.event_loss;
  return {stored, diss, s.plate_work + s.initial_energy - stored - diss - s.broken_energy - s.removed_energy};
}

/// The largest |plate work| over the samples [J] (the net work of a load-unload cycle can be ~0), and the balance
/// error of the last sample relative to it (0 without samples or plate work): solver_stats.json's
/// energy_J.balance_error_relative_to_max_plate_work, and the energy criterion of a run (1 %: README "Outputs").
inline double maxPlateWork(const std::vector<Sample>& samples) {
  double w = 0;
  for (const Sample& s : samples) w = std::max(w, std::abs(s.plate_work));
  return w;
}
inline double relativeBalanceError(const std::vector<Sample>& samples) {
  const double w = maxPlateWork(samples);
  return samples.empty() || !(w > 0) ? 0.0 : energyBalance(samples.back()).error / w;
}

struct EventRecord {
  double t = 0, displacement = 0;
  std::string kind;  ///< bond_tensile, bond_shear, bond_plastic, yield_on, yield_off, contact_on, contact_off,
                     ///< stick, slip, rebase, integrator_recovery (yield: id_a = bond, target = mode group),
                     ///< attach, detach (jkr), unload, reload (thornton_ning), tail_on, tail_off (dmt),
                     ///< bridge_on, bridge_off (liquid bridge), neighbour_rebuild (id_a = number of
                     ///< pair candidates after it, target = pairs), particle_removed (id_a = particle
                     ///< id, target = loose, or fragment for a member of a loose fragment;
                     ///< solver.remove_loose_particles)
  long id_a = -1, id_b = -1;  ///< bond: bond index and -1; contact: particle ids (b = -1 for pin/plate)
  std::string target;         ///< pin, plate, particle, bond
  double sigma = 0, tau = 0;  ///< stresses at breakage [Pa]
  int generation = 0;         ///< 0: located by CVODE, k > 0: k-th bond of the cascade in the relaxation
  bool isBondBreakage() const { return kind == "bond_tensile" || kind == "bond_shear" || kind == "bond_plastic"; }
};

struct EventCost {
  double t = 0;
  int bonds = 0;              ///< bonds broken in this event (incl. cascade)
  long steps_to_recover = 0;  ///< CVODE steps until the step size is back to half its pre-event value
  double wall_s = 0;          ///< wall time of relaxation + recovery steps
  int relax_iterations = 0;
};

/// Which state components set the step size: for every accepted step, the component with the largest weighted
/// local error estimate (CVODE's |e_k| w_k), counted by kind and by particle.
struct StepLimiters {
  long position = 0, rotation = 0, velocity = 0, angular_velocity = 0, slip = 0, maxwell = 0;
  std::vector<long> per_particle;  ///< counts by particle index (position/rotation/velocity components)
};

/// One accepted step: the time reached, its size, the failure counters so far and the wall time since the start of
/// the run (steps.csv; the cost along the protocol, e.g. for scripts/bench's scaling variant).
struct StepRecord {
  double t = 0, h = 0;
  long newton_conv_fails = 0, err_test_fails = 0;
  double wall_s = 0;
};

/// The particles at one time, for the snapshots (RunSettings::snapshots_per_segment; written by io/snapshots.hpp).
struct Snapshot {
  double t = 0;                     ///< [s]
  double plate_displacement_m = 0;  ///< [m]
  double plate_z_m = 0;             ///< the plate's face [m]
  double pin_top_z_m = 0;           ///< the pin's face (with a compliant rig, where it has yielded to) [m]
  std::vector<int> particles;       ///< per sphere present at t: its particle (body) index (System::spheres)
  std::vector<double> positions;    ///< per sphere its centre, x y z [m]
  std::vector<double> radii;        ///< per sphere its radius [m]
  std::vector<std::pair<int, int>> bonds;  ///< the bonds intact at t, as particle indices
};

struct RunResult {
  std::vector<Sample> samples;
  std::vector<Snapshot> snapshots;  ///< the start, then snapshots_per_segment per segment (empty: none)
  std::vector<EventRecord> events;
  std::vector<EventCost> event_costs;
  std::vector<StepRecord> step_log;     ///< every accepted step
  std::vector<double> bond_break_time;  ///< per bond, NaN if intact
  std::vector<std::string> bond_break_mode;
  std::vector<double> final_state;
  std::vector<double> start_state;  ///< the state at t0 after the settling under the preload (placement.json)
  IntegratorStats stats;
  std::string integrator;  ///< "cvodes" or "idas"
  SparseLu sparse_lu;      ///< the sparse LU of the run's factorisations (solver.sparse_lu resolved)
  Timers timers;
  double wall_s = 0;
  double explicit_step_s = 0;
  long relax_factorizations = 0;
  long relax_iterations = 0;  ///< pseudo-transient iterations of the settling and the event relaxations
  /// The relaxations' sparse LU time (klu_setup, klu_solve) of a quasi-static run: the event relaxations' part is
  /// inside timers.events, the settling under the preload's in neither (it precedes the first step). (The inertial
  /// mode settles on a quasi-static twin, settle.hpp, outside the run: not counted.)
  Timers relax_timers;
  long relax_krylov_iterations = 0;  ///< GMRES iterations of the event relaxations (each one KLU solve)
  long relax_local_iterations = 0;      ///< iterations of their local phases (solver.relaxation_local_layers)
  long relax_local_factorizations = 0;  ///< factorisations of the local phases' sub-systems
  long relax_failures = 0;  ///< event relaxations that did not converge (state kept as far as relaxed)
  long slow_manifold_starts = 0;  ///< breakage events restarted on the slow manifold (relaxation.hpp)
  double first_break_plate_force = std::numeric_limits<double>::quiet_NaN();  ///< at the first breakage [N]
  long recoveries = 0;  ///< integrator convergence failures recovered by a relaxation (simulation.cpp)
  long removed_particles = 0;  ///< loose particles removed (solver.remove_loose_particles)
  std::optional<ExplicitStats> explicit_stats;  ///< solver.integrator = "explicit" only
  long neighbour_rebuilds = 0;  ///< neighbour-list rebuilds (system_neighbours.cpp)
  long neighbour_restarts = 0;  ///< of which changed the candidates
  /// of those, how many kept the Jacobian pattern, integrator and relaxer (System::NeighbourChange::Candidates)
  long neighbour_patterns_kept = 0;
  /// rebuilds with the same candidates that rebuilt the pattern for a candidate without blocks that touches
  long neighbour_pattern_completions = 0;
  long pair_candidates_initial = 0, pair_candidates_final = 0, pair_candidates_max = 0;  ///< sphere–sphere candidates
  StepLimiters limiters;
  /// Wall-time budget (RunSettings::wall_deadline): the protocol time at which the run stopped because the budget
  /// was spent (NaN: the protocol was run to its end). The outputs then cover [t0, stopped_at_s].
  double stopped_at_s = std::numeric_limits<double>::quiet_NaN();
  /// ... and it was spent inside an event at stopped_at_s (an event relaxation or a breakage cascade): the event
  /// was left unresolved there (the relaxation in progress undone, the bonds broken so far kept).
  bool stopped_inside_event = false;
  double wall_time_limit_s = std::numeric_limits<double>::infinity();  ///< the budget given (inf: none) [s]
  /// The whole protocol (case_run.cpp; for the fraction reached when stopped): its end time [s] and the largest
  /// commanded plate displacement [m].
  double protocol_end_s = std::numeric_limits<double>::quiet_NaN();
  double protocol_max_displacement_m = std::numeric_limits<double>::quiet_NaN();
};

struct RunSettings {
  SolverInput solver;
  int samples_per_segment = 200;
  bool progress = false;  ///< progress lines on stderr
  /// Start state (settle.hpp: the inertial mode under a preload); empty: System::initialState.
  std::vector<double> start_state;
  /// Wall-clock time (wallClock(), sundials_handles.hpp) after which the run stops cleanly: checked after every
  /// accepted integrator step (an event relaxation in progress finishes first); the state reached is recorded as
  /// the last sample and RunResult::stopped_at_s is set. inf: no budget.
  double wall_deadline = std::numeric_limits<double>::infinity();
  /// Particle snapshots at the start and at this many evenly spaced times of each segment (0: none); a run stopped by
  /// its budget ends with one at the time reached.
  int snapshots_per_segment = 0;
};

RunResult runSimulation(System& sys, const std::vector<Segment>& segments, const RunSettings& s);

/// The implicit integrator of solver.integrator = c (auto: IDAS in the quasi-static mode, CVODES in the inertial one;
/// the explicit choice is handled before it).
IntegratorKind integratorKind(SolverMode mode, IntegratorChoice c);

/// The largest BDF order the implicit integrator uses: solver.max_order when set (1..5); automatic (0): 2 in the
/// inertial mode at rtol >= kLooseInertialRtol, else 5. BDF of order 3-5 is not A-stable, and the inertial mode's
/// damped oscillations lie where it is unstable once the steps stride over them: measured on
/// cases/explicit_comparison.toml at 0.05, 0.01 and 0.002 m/s (README "inertial"; MEASUREMENTS.md "The BDF order of
/// the inertial mode"), order 5 created 0.08-80 times the plate work in six of eleven runs at rtol 1e-3-1e-1, order 2
/// closed ten of them within 4.3e-3 (the eleventh, rtol 1e-1, to 3.6e-2); at rtol 1e-4-1e-6 both closed within
/// 2e-4 and order 2 took 1.1-3.7x the steps of order 5.
int bdfMaxOrder(const SolverInput& s);
/// The rtol from which the automatic BDF order of the inertial mode is 2 (bdfMaxOrder).
inline constexpr double kLooseInertialRtol = 1e-3;

}  // namespace ibond
