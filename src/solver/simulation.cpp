// The run loop: protocol segments, sampling, event handling and statistics (see simulation.hpp).
#include "solver/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "solver/explicit_integrator.hpp"
#include "solver/relaxation.hpp"
#include "solver/schur_lu.hpp"
#include "solver/settle.hpp"

namespace ibond {
namespace {

/// Accepted steps of an explicit run between two entries of the step log (steps.csv): 1e5-1e7 steps of one size.
constexpr long kExplicitStepLogStride = 100;

/// solver.linear_solver: "auto" takes KLU-preconditioned GMRES under IDAS from kGmresAutoEquations equations on,
/// KLU otherwise (CVODES: "gmres" only when asked for).
/// Measured (this machine): 3 456 equations (default case) klu 4.8 s vs gmres 8.5 s; 23 820 equations (N = 1000,
/// first 0.78 um of the load) klu 60.6 s vs gmres 19.8 s — a KLU factorisation costs 6 ms vs 0.35 s there.
constexpr long kGmresAutoEquations = 10000;
bool useKrylov(const std::string& choice, IntegratorKind kind, long equations) {
  if (choice == "auto") return kind == IntegratorKind::Ida && equations >= kGmresAutoEquations;
  return choice == "gmres";
}

/// Everything the loop carries between steps.
class Runner {
 public:
  Runner(System& sys, const std::vector<Segment>& segs, const RunSettings& s)
      : sys_(sys), segs_(segs), s_(s), n_(sys.size()), y_(n_), ys_(n_), q_(kNumQuadratures, 0.0),
        qs_(kNumQuadratures, 0.0) {
    sys.initialState(y_.data());
    setSegment(0);
    // Rattlers (loose and unloaded at the initial state, as settledInertialStart's twin finds them) leave before
    // the settling: logged, their energy is not in the balance, which starts from the settled state.
    if (s.solver.remove_loose_particles) {
      sys.syncContacts(segs[0].t_start, y_.data());
      takeOut(segs[0].t_start, looseNow(segs[0].t_start));
    }
    if (!s.start_state.empty()) {
      if (Index(s.start_state.size()) != n_)
        throw SolverError("start state has " + std::to_string(s.start_state.size()) + " components, the system " +
                          std::to_string(n_));
      y_ = s.start_state;
    } else if (sys.mode() == SolverMode::Inertial && segs[0].d_start > 0) {
      throw SolverError("an inertial run under a preload needs its settled start state (settledInertialStart)");
    }
    sys.syncContacts(segs[0].t_start, y_.data());  // touching flags of the start state (not events)
    cb_.rhs = [&sys](double t, const double* y, double* f) { sys.rhs(t, y, f); };
    cb_.jacobian = [&sys](double t, const double* y, double* v) { sys.jacobian(t, y, v); };
    cb_.roots = [&sys](double t, const double* y, double* g) { sys.roots(t, y, g); };
    cb_.quadratures = [&sys](double t, const double* y, double* q) { sys.quadratureRates(t, y, q); };
    cb_.symmetric_scaling = [&sys](const double* y, double* blocks) { sys.symmetricRowScaling(y, blocks); };
    kind_ = integratorKind(sys.mode(), s.solver.integrator);
    explicit_ = s.solver.integrator == IntegratorChoice::Explicit;  // no linear solver
    // decided once, on the size of the matrix the integrator factorises: a rebuild does not switch it
    sparse_lu_ = s.solver.sparseLu(schurFrom() > 0 ? schurFrom() : sys.size());
    R_.sparse_lu = sparse_lu_;
    createSolvers(segs[0].t_start);
    R_.integrator = explicit_ ? "explicit" : kind_ == IntegratorKind::Ida ? "idas" : "cvodes";
    relax_at_events_ = relaxer_ && s.solver.relax_at_events;
    R_.bond_break_time.assign(sys.numBonds(), std::numeric_limits<double>::quiet_NaN());
    R_.bond_break_mode.assign(sys.numBonds(), "");
    R_.explicit_step_s = sys.explicitCriticalStep();
    R_.limiters.per_particle.assign(sys.numParticles(), 0);
    R_.pair_candidates_initial = R_.pair_candidates_max = sys.numPairCandidates();
  }

  RunResult run() {
    const double w0 = wallClock();
    run_wall0_ = w0;
    double t = segs_[0].t_start;
    if (relaxer_ && sys_.plate().displacement(t) > 0) settle(t);
    if (!s_.start_state.empty()) initial_energy_ = storedEnergy(t, y_.data());
    R_.start_state = y_;
    record(t, y_.data(), q_.data());
    if (s_.snapshots_per_segment > 0) snapshot(t, y_.data());
    for (std::size_t k = 0; k < segs_.size(); ++k) {
      if (k > 0) {
        setSegment(k);
        reinit(t, restartStep(integ_->lastStep()));
      }
      runSegment(k, t);
      if (!std::isnan(R_.stopped_at_s)) break;  // the wall-time budget is spent
    }
    closePending();
    R_.final_state = y_;
    R_.stats = totalStats();
    R_.timers = carried_timers_;
    R_.timers += integ_->timers();
    R_.timers.events += event_wall_;
    R_.relax_timers = carried_relax_timers_;
    if (relaxer_) R_.relax_timers += relaxer_->timers();
    if (const ExplicitStats* es = explicitStats(*integ_)) R_.explicit_stats = *es;
    R_.pair_candidates_final = sys_.numPairCandidates();
    R_.wall_s = wallClock() - w0;
    return std::move(R_);
  }

 private:
  /// Settling under the preload before t0: relax (rebuilding the neighbour list whenever a particle reaches its
  /// validity radius, as at an event), book the settled energy as the reference of the balance. (The energy
  /// released while settling is not part of the balance: it starts from the settled state.)
  void settle(double t) {
    RelaxationStats rs;
    for (int rebuilds = 0;; ++rebuilds) {
      rs = settleOnce(*relaxer_, t, y_.data(), s_.solver.max_step_s, rs.dtau);  // 0 (h_ref) the first time
      R_.relax_factorizations += rs.factorizations;
      R_.relax_iterations += rs.iterations;
      if (!rs.needs_rebuild || rs.interrupted || rebuilds == kMaxRelaxationRebuilds) break;
      rebuildNeighbours(t);
    }
    checkSettled(rs);
    initial_energy_ = storedEnergy(t, y_.data());
    reinit(t, 0.0);
  }

  /// First step after a re-initialisation that changes the forcing (plate velocity jump, breakage without
  /// relaxation). Quasi-static: the slow variables are continuous, keep h_before. Inertial: the jump excites the
  /// fast (ringing) modes physically, so start on their scale, a tenth of the explicit critical step, and let
  /// CVODES grow the step as they decay (starting at h_before failed its error test repeatedly at the start of
  /// a hold on a 5-particle case; tests/verification/test_qs_vs_inertial.cpp).
  double restartStep(double h_before) const {
    return sys_.mode() == SolverMode::Inertial ? std::min(h_before, 0.1 * R_.explicit_step_s) : h_before;
  }

  void setSegment(std::size_t k) {
    seg_ = k;
    sys_.plate() = {segs_[k].t_start, segs_[k].d_start, segs_[k].v};
  }

  /// The integrators' Options::schur_from: the fast components' count with solver.schur_reduction where the
  /// internal block is diagonal (schur_lu.hpp), else 0.
  Index schurFrom() const {
    return s_.solver.schur_reduction && schurApplies(sys_.pattern(), sys_.fastComponents()) ? sys_.fastComponents()
                                                                                            : 0;
  }

  /// (Re-)creates the integrator at (t, y_) for the current layout of the System (at the start and after a
  /// neighbour-list rebuild, whose pattern, size and roots differ), and the quasi-static event relaxer.
  void createSolvers(double t) {
    std::vector<double> atol(n_);
    sys_.absoluteTolerances(s_.solver, atol.data());
    Integrator::Options o;
    o.rtol = s_.solver.rtol;
    o.atol = atol;
    o.max_step = s_.solver.max_step_s;
    o.max_order = bdfMaxOrder(s_.solver);
    o.max_newton_iterations = s_.solver.max_newton_iterations;
    if (kind_ == IntegratorKind::Ida && sys_.mode() == SolverMode::QuasiStatic) {
      // The overdamped particle coordinates are slaved to the Maxwell variables and the plate (they relax in
      // t_relax << h): out of the local error test, converged by Newton at every step (see simulation.hpp).
      o.error_controlled = sys_.slavedCoordinatesMask();
    }
    o.sparse_lu = sparse_lu_;
    o.schur_from = schurFrom();
    // decided once (on the start size) so that a rebuild does not switch the linear solver
    if (!integ_) krylov_ = !explicit_ && useKrylov(s_.solver.linear_solver, kind_, sys_.size());
    o.krylov = krylov_;
    // The symmetric preconditioner where the laws allow (solver.preconditioner; symmetric_preconditioner.hpp).
    if (krylov_ && kind_ == IntegratorKind::Ida && s_.solver.preconditioner != "lu" && o.schur_from > 0 &&
        sys_.symmetrisable())
      o.symmetric_particles = sys_.numParticles();
    // GMRES on the exact operator makes each Newton iteration a true (inexact) Newton step, which converges
    // through the kinks of a step (a Hertz contact whose stiffness grows from zero at its onset) in a few more
    // iterations; IDAS' default of 4 turns those into convergence failures (step cut x4, refactorisation).
    if (o.max_newton_iterations == 0 && krylov_ && kind_ == IntegratorKind::Ida &&
        sys_.mode() == SolverMode::QuasiStatic)
      o.max_newton_iterations = kKrylovNewtonIterations;
    o.num_roots = sys_.numRoots();
    o.root_directions = sys_.rootDirections();
    o.num_quadratures = kNumQuadratures;
    if (integ_) carried_stats_ += integ_->stats(), carried_timers_ += integ_->timers();
    integ_ = explicit_ ? makeExplicitIntegrator(sys_, o, {s_.solver.explicit_safety_factor}, t, y_.data())
                       : makeIntegrator(kind_, sys_.pattern(), cb_, o, t, y_.data());
    integ_->setStopTime(segs_[seg_].t_end);
    // Quasi-static mode: the relaxer settles the preloaded start and (relax_at_events) relaxes breakage events.
    // The inertial mode starts from s.start_state, settled on a quasi-static twin (settle.hpp).
    if (relaxer_) carried_relax_timers_ += relaxer_->timers();
    if (sys_.mode() == SolverMode::QuasiStatic)
      relaxer_.emplace(sys_, s_.solver.rtol, atol, sparse_lu_, s_.solver.relaxation_chord_steps, krylov_,
                       s_.solver.relaxation_local_layers, s_.solver.relaxation_merit);
    if (relaxer_) relaxer_->setDeadline(s_.wall_deadline);
  }

  /// Counters of every integrator of the run (one per neighbour-list layout).
  IntegratorStats totalStats() const {
    IntegratorStats st = carried_stats_;
    st += integ_->stats();
    return st;
  }

  /// Neighbour-list rebuild at t (root NeighbourRebuild, an event relaxation reached the list's validity bound, or
  /// a candidate without pattern blocks touches). The caller re-initialises in every case (see handleRoots).
  ///   Same:       the same candidates, only the root's reference positions moved;
  ///   Candidates: new candidates and roots on the same pattern and layout: the integrator gets the new root
  ///               functions and keeps its preconditioner, the relaxer its factorisation (system_neighbours.cpp);
  ///   Pattern, PatternCompleted: the state is mapped into the new layout and the integrator and relaxer are
  ///               re-created.
  System::NeighbourChange rebuildNeighbours(double t) {
    rebuild_requested_ = false;
    std::vector<double> y_new;
    const System::NeighbourChange change = sys_.rebuildNeighbours(y_.data(), y_new);
    ++R_.neighbour_rebuilds;
    R_.events.push_back({t, sys_.plate().displacement(t), "neighbour_rebuild", sys_.numPairCandidates(), -1,
                         "pairs", 0, 0, 0});
    if (change == System::NeighbourChange::Same) return change;
    R_.pair_candidates_max = std::max<long>(R_.pair_candidates_max, sys_.numPairCandidates());
    if (change == System::NeighbourChange::PatternCompleted) ++R_.neighbour_pattern_completions;
    else ++R_.neighbour_restarts;
    if (change == System::NeighbourChange::Candidates) {
      ++R_.neighbour_patterns_kept;
      integ_->setRoots(sys_.numRoots(), sys_.rootDirections());
      return change;
    }
    y_ = std::move(y_new);
    n_ = sys_.size();
    ys_.assign(n_, 0.0);
    createSolvers(t);
    return change;
  }

  void runSegment(std::size_t k, double& t) {
    const Segment& seg = segs_[k];
    integ_->setStopTime(seg.t_end);
    const double dt = (seg.t_end - seg.t_start) / s_.samples_per_segment;
    int next = 1;
    const int snaps = s_.snapshots_per_segment;
    int next_snap = 1;
    for (;;) {
      const auto status = integ_->step(t, y_.data());
      // q_ holds the quadratures at the run's time t from here on: every re-initialisation (roots, a recovery, a
      // loose particle leaving after the step, the next segment) and the last sample start from them. (Each site
      // interpolated them itself until 2026-12-24, and the one after an ordinary step did not: the balance lost
      // what was integrated since the last root; test
      // LooseParticles.AParticleUnloadedWithinAStepLeavesWithTheBalanceClosed.)
      integ_->interpolateQuadratures(t, q_.data());
      noteStep(t);
      for (; next <= s_.samples_per_segment; ++next) {
        const double ts = next == s_.samples_per_segment ? seg.t_end : seg.t_start + next * dt;
        if (ts > t) break;
        integ_->interpolate(ts, ys_.data());
        integ_->interpolateQuadratures(ts, qs_.data());
        record(ts, ys_.data(), qs_.data());
      }
      // Taken before the roots at t are handled, as the samples: the bonds and particles present are those at ts.
      for (; next_snap <= snaps; ++next_snap) {
        const double ts = next_snap == snaps ? seg.t_end : seg.t_start + next_snap * (seg.t_end - seg.t_start) / snaps;
        if (ts > t) break;
        integ_->interpolate(ts, ys_.data());
        snapshot(ts, ys_.data());
      }
      if (status == Integrator::Status::Root) handleRoots(t);
      if (status == Integrator::Status::ConvergenceFailure) recover(t);
      if (R_.stopped_inside_event) return stopAtDeadline(t);
      if (status == Integrator::Status::ConvergenceFailure) continue;
      // A loose particle the step left unloaded without a contact release (pushed out to delta ~ 0+, grazing): a
      // re-initialisation as at a force jump (its remaining force is ~0)
      if (status != Integrator::Status::Root && removeLooseNow(t)) reinit(t, restartStep(integ_->lastStep()));
      progress(t);
      if (status == Integrator::Status::StopTime) return;
      if (budgetSpent()) return stopAtDeadline(t);
    }
  }

  bool budgetSpent() const { return wallClock() >= s_.wall_deadline; }

  /// The wall-time budget is spent at protocol time t (after an accepted step): the state reached becomes the last
  /// sample and the run ends there (RunSettings::wall_deadline).
  void stopAtDeadline(double t) {
    if (R_.samples.empty() || R_.samples.back().t < t) record(t, y_.data(), q_.data());
    if (s_.snapshots_per_segment > 0 && (R_.snapshots.empty() || R_.snapshots.back().t < t)) snapshot(t, y_.data());
    R_.stopped_at_s = t;
    if (s_.progress)
      std::fprintf(stderr, "ibond: wall-time budget spent: stopped at t = %.6g s%s\n", t,
                   R_.stopped_inside_event ? ", inside an event (its last sample is the event's state unresolved)"
                                             : "");
  }

  void noteStep(double t) {
    const IntegratorStats st = totalStats();
    const long nst = st.steps;
    if (nst == last_nst_) return;
    last_nst_ = nst;
    recoveries_in_a_row_ = 0;
    if (nst > s_.solver.max_steps)
      throw SolverError("more than solver.max_steps = " + std::to_string(s_.solver.max_steps) + " integrator steps");
    const double h = integ_->lastStep();
    if (explicit_) {  // no error estimate to attribute; a thinned step log
      if (nst % kExplicitStepLogStride == 0) R_.step_log.push_back({t, h, 0, 0, wallClock() - run_wall0_});
    } else {
      R_.step_log.push_back({t, h, st.newton_conv_fails, st.err_test_fails, wallClock() - run_wall0_});
      noteLimiter();
    }
    if (pending_) {
      ++pending_->steps_to_recover;
      if (h >= 0.5 * pending_h_) closePending();
    }
  }

  void noteLimiter() {
    const std::vector<double>& e = integ_->weightedLocalErrors();
    const Index k = std::max_element(e.begin(), e.end(), [](double a, double b) { return std::abs(a) < std::abs(b); }) -
                    e.begin();
    const Index D = sys_.dofs(), nparticle = Index(sys_.numParticles()) * D;
    StepLimiters& L = R_.limiters;
    if (k >= nparticle) {
      ++(k < sys_.fastComponents() ? L.slip : L.maxwell);
      return;
    }
    const Index c = k % D;
    ++(c < 3 ? L.position : c < 6 ? L.rotation : c < 9 ? L.velocity : L.angular_velocity);
    ++L.per_particle[k / D];
  }

  void closePending() {
    if (!pending_) return;
    pending_->wall_s = wallClock() - pending_wall0_;
    R_.event_costs.push_back(*pending_);
    pending_.reset();
  }

  void record(double t, const double* y, const double* q) {
    Sample s;
    s.t = t;
    s.displacement = sys_.plate().displacement(t);
    s.m = sys_.measure(t, y);
    s.plate_work = q[kPlateWork], s.drag_loss = q[kDragLoss], s.maxwell_loss = q[kMaxwellLoss];
    s.damping_loss = q[kDampingLoss], s.event_loss = event_loss_, s.broken_energy = broken_energy_;
    s.removed_energy = removed_energy_;
    s.friction_loss = q[kFrictionLoss];
    s.initial_energy = initial_energy_;
    R_.samples.push_back(s);
  }

  /// The spheres present (a clump's members) and the bonds intact now, at the positions of y (the state at t).
  void snapshot(double t, const double* y) {
    Snapshot s;
    s.t = t;
    s.plate_displacement_m = sys_.plate().displacement(t);
    s.plate_z_m = sys_.plateZ(t);
    s.pin_top_z_m = sys_.pinTopZ(y);
    sys_.spheres(y, s.particles, s.positions, s.radii);
    for (int b = 0; b < sys_.numBonds(); ++b)
      if (sys_.bondAlive(b)) s.bonds.push_back(sys_.bondEnds(b));
    R_.snapshots.push_back(std::move(s));
  }

  double storedEnergy(double t, const double* y) {
    const Measures m = sys_.measure(t, y);
    return m.bond_energy_J + m.contact_energy_J + m.kinetic_energy_J + m.rig_energy_J;
  }

  /// Removes bond b at the current state, whose stored energy is e_before; returns the stored energy after.
  /// mode: 0 tensile, 1 shear (strength roots), 2 plastic (failure plastic strain of an elastic_plastic bond).
  double breakBond(double t, int b, int mode, int generation, double e_before) {
    const auto st = bondStresses(sys_.bondLaw(b), sys_.bondSpringForces(b, y_.data()));
    if (std::isnan(R_.first_break_plate_force))
      R_.first_break_plate_force = sys_.measure(t, y_.data()).plate_force_N;
    // Energy lost with the bond: the stored energy before minus after removal at the same state (includes the
    // Hertz energy of a sphere–sphere contact that takes over if the pair overlaps).
    sys_.breakBond(b);
    const double e_after = storedEnergy(t, y_.data());
    broken_energy_ += e_before - e_after;
    R_.bond_break_time[b] = t;
    static const char* const kModes[3] = {"tensile", "shear", "plastic"};
    R_.bond_break_mode[b] = kModes[mode];
    EventRecord e{t, sys_.plate().displacement(t), std::string("bond_") + kModes[mode], b, -1, "bond",
                  st[0], st[1], generation};
    R_.events.push_back(e);
    return removeLoose(t, looseNow(t), e_after);
  }

  /// The particles solver.remove_loose_particles takes out now (System::looseUnloadedParticles; none if off).
  std::vector<int> looseNow(double t) const {
    return s_.solver.remove_loose_particles
               ? sys_.looseUnloadedParticles(t, y_.data(), s_.solver.loose_fragment_max_particles)
               : std::vector<int>{};
  }

  /// Takes `loose` (looseNow: single particles and the members of loose fragments) out of the run at rest, with
  /// the bonds within the fragments, and logs each.
  void takeOut(double t, const std::vector<int>& loose) {
    std::vector<char> in_fragment(loose.size());
    for (std::size_t k = 0; k < loose.size(); ++k) in_fragment[k] = sys_.intactBonds(loose[k]) > 0;
    sys_.retireBondsWithin(loose);
    for (std::size_t k = 0; k < loose.size(); ++k) {
      const int p = loose[k];
      logRemoval(t, p, sys_.removeParticle(p), in_fragment[k] ? "fragment" : "loose");
      if (sys_.dofs() == 12)  // inertial: it leaves at rest, its kinetic energy with it
        std::fill(y_.begin() + Index(p) * 12 + 6, y_.begin() + Index(p + 1) * 12, 0.0);
    }
  }

  /// Removes `loose` (takeOut), the stored energy they take booked as removed; e_before is the stored energy now,
  /// the one after is returned.
  double removeLoose(double t, const std::vector<int>& loose, double e_before) {
    if (loose.empty()) return e_before;
    takeOut(t, loose);
    const double e_after = storedEnergy(t, y_.data());
    removed_energy_ += e_before - e_after;
    return e_after;
  }

  /// removeLoose where the stored energy is not at hand (a contact release, a re-initialisation, a step); true
  /// when it removed a particle.
  bool removeLooseNow(double t) {
    const std::vector<int> loose = looseNow(t);
    if (loose.empty()) return false;
    removeLoose(t, loose, storedEnergy(t, y_.data()));  // (the stored energy is a load pass: only when one leaves)
    return true;
  }

  /// Logs the removal of loose particle p (solver.remove_loose_particles, system_loose.cpp) and the contacts it
  /// ended; target "loose" (a single particle) or "fragment" (a member of a loose fragment).
  void logRemoval(double t, int p, const std::vector<RootId>& ended, const char* target) {
    for (const RootId& r : ended) logContact(t, r, false);
    R_.events.push_back({t, sys_.plate().displacement(t), "particle_removed", sys_.particleIds()[p], -1, target, 0,
                         0, 0});
    ++R_.removed_particles;
  }

  /// The most overloaded intact bond (root value < 0), or -1.
  std::pair<int, int> mostOverloaded(double t) {
    std::vector<double> g(sys_.numRoots());
    sys_.roots(t, y_.data(), g.data());
    const int nb = sys_.numBonds();
    int best = -1, mode = 0;
    double gmin = 0;
    for (int b = 0; b < nb; ++b) {
      if (!sys_.bondAlive(b)) continue;
      for (int m = 0; m < 2; ++m)
        if (g[m * nb + b] < gmin) gmin = g[m * nb + b], best = b, mode = m;
    }
    return {best, mode};
  }

  void handleRoots(double t) {
    const std::vector<int> found = integ_->rootsFound();
    std::vector<std::pair<int, int>> broke;
    bool rebase = false, jump = false;  // jump: a contact force is discontinuous at this event (re-initialise)
    std::optional<double> e_before;  // stored energy before the first contact-state toggle (its jump is booked)
    bool released = false;           // a contact was released here
    for (int k = 0; k < static_cast<int>(found.size()); ++k) {
      if (!found[k]) continue;
      const RootId& r = sys_.rootId(k);
      switch (r.kind) {
        case RootKind::BondTensile:
        case RootKind::BondShear:
          if (sys_.bondAlive(r.index)) broke.emplace_back(r.index, r.kind == RootKind::BondShear ? 1 : 0);
          break;
        case RootKind::BondPlasticFailure:
          if (sys_.bondAlive(r.index)) broke.emplace_back(r.index, 2);
          break;
        case RootKind::BondYield:  // a kink of the rhs (continuous): logged, no re-initialisation
          R_.events.push_back({t, sys_.plate().displacement(t), found[k] < 0 ? "yield_on" : "yield_off",
                               r.index / 4, -1, kGroupName[r.index % 4], 0, 0, 0});
          break;
        case RootKind::PinContact:
        case RootKind::PlateContact:
        case RootKind::PairContact: {
          jump = jump || sys_.contactOnsetDiscontinuous();
          const bool touching = sys_.toggleContact(r);
          logContact(t, r, touching);
          // a candidate that joined at a rebuild that kept the pattern touches: rebuild the pattern now
          if (touching && r.kind == RootKind::PairContact && !sys_.pairPatterned(r.index)) rebuild_requested_ = true;
          released = released || !touching;  // may leave a loose particle unloaded (removeLooseNow below)
          break;
        }
        case RootKind::Rebase:
          rebase = true;
          break;
        case RootKind::NeighbourRebuild:  // a re-initialisation that keeps the step, like a rebase
          rebuild_requested_ = true;
          break;
        case RootKind::PairFriction:
        case RootKind::PinFriction:
        case RootKind::PlateFriction:
        case RootKind::PairRolling:
        case RootKind::PinRolling:
        case RootKind::PlateRolling:
          logFriction(t, r, sys_.toggleFriction(r));
          break;
        case RootKind::PairSwitch:
        case RootKind::PinSwitch:
        case RootKind::PlateSwitch:
        case RootKind::PairBridge:
        case RootKind::PinBridge:
        case RootKind::PlateBridge: {
          jump = true;
          if (!e_before) e_before = storedEnergy(t, y_.data());
          logContactState(t, r, sys_.toggleContactState(r, t, y_.data()));
          break;
        }
      }
    }
    // A toggled contact state may change the stored energy at fixed y (jkr snap-in / detachment, the plastic work
    // of a thornton_ning loading, bridge formation): booked as an event loss.
    if (e_before) event_loss_ += *e_before - storedEnergy(t, y_.data());
    // A removal takes the particle's (small) remaining contact force away: restart as at a force jump.
    if (released && removeLooseNow(t)) jump = true;
    if (broke.empty()) {
      const double h = integ_->lastStep();
      bool restart = jump || rebase;  // a force jump restarts like a forcing change; a rebase keeps the step
      // A neighbour-list rebuild alone: the right-hand side is continuous, and with the same candidates it is the
      // same function (no unlisted pair within the skin at t, so none touches before the next root), so the
      // integrator goes on with its history; only the root's reference positions moved, and CVODE / IDAS evaluate
      // the roots afresh at t before the next search. The flags are synced as at a re-initialisation; new
      // candidates (or a new pattern) or a changed flag restart at the step before. Measured on
      // cases/explicit_comparison.toml (inertial; a freed fragment flying at ~15 m/s rebuilt the list every
      // 0.23 us): 7 396 instead of 12 213 steps, 2.0 s instead of 3.5 s, the same RMS difference to the explicit
      // run (5.3e-4 of the peak). The explicit integrator has no history to keep (a restart costs it one force
      // evaluation) and restarts, with the rebase that comes with it, at every rebuild as before: without, the
      // explicit peer-yade n250 run (friction) broke 375 instead of 288 bonds with an energy balance error of
      // 4.7 % of the plate work, within what a 0.1 % change of its step does to its cascades (275-350 bonds,
      // -1.3 to -3.6 %; README "Peer comparison with Yade").
      if (rebuild_requested_ && !restart)
        restart = explicit_ || rebuildNeighbours(t) != System::NeighbourChange::Same || syncFlags(t);
      if (restart) {
        reinit(t, jump ? restartStep(h) : h);
        if (rebase) R_.events.push_back({t, sys_.plate().displacement(t), "rebase", -1, -1, "", 0, 0, 0});
      }
      return;
    }
    const double h_before = integ_->lastStep();
    topologyChange(t, broke, relax_at_events_, h_before, h_before, restartStep(h_before));
  }

  /// Removes the bonds `broke` (located by the integrator at t) and, with `relax`, relaxes the new topology to
  /// equilibrium at t (reference step h_ref, relaxation.hpp) and resolves the cascade (bonds overloaded in the
  /// relaxed state break one at a time, most overloaded first); then re-initialises the integrator with first
  /// step h_relaxed after a converged relaxation, h_unrelaxed otherwise (0: the integrator's estimate). A change
  /// that broke bonds becomes the pending EventCost (steps until h is back to half of h_ref).
  void topologyChange(double t, const std::vector<std::pair<int, int>>& broke, bool relax, double h_ref,
                      double h_relaxed, double h_unrelaxed) {
    const double w0 = wallClock();
    EventCost cost;
    cost.t = t;
    double e = storedEnergy(t, y_.data());  // stored energy of the current state, kept up to date below
    for (const auto& [b, shear] : broke) e = breakBond(t, b, shear, 0, e);
    cost.bonds = static_cast<int>(broke.size());
    bool relaxed = false;
    if (relax) {
      std::vector<double> y_before;
      // From y_, kept in y_before for a relaxation the wall-time budget interrupts; dtau0 > 0 continues a
      // relaxation stopped for a neighbour-list rebuild at its pseudo-time step (relaxation.hpp).
      const auto relaxOnce = [&](double dtau0) {
        y_before = y_;
        const RelaxationStats rs = relaxer_->relax(t, y_.data(), h_ref, kRelaxationTolerance,
                                                   s_.solver.relaxation_max_iterations, dtau0);
        cost.relax_iterations += rs.iterations;
        R_.relax_iterations += rs.iterations;
        R_.relax_factorizations += rs.factorizations;
        R_.relax_krylov_iterations += rs.krylov_iterations;
        R_.relax_local_iterations += rs.local_iterations;
        R_.relax_local_factorizations += rs.local_factorizations;
        return rs;
      };
      int rebuilds = 0;
      for (int generation = 1;; ++generation) {
        double e0 = e;
        RelaxationStats rs = relaxOnce(0.0);
        // A particle reached the list's validity radius: book the relaxation so far, rebuild the list there
        // (which re-creates the relaxer on the new pattern) and relax on, in the same generation. The stored
        // energy at y_ is unchanged by the rebuild: no unlisted pair was within the contact range.
        while (rs.needs_rebuild && !rs.interrupted && ++rebuilds <= kMaxRelaxationRebuilds) {
          e = storedEnergy(t, y_.data());
          event_loss_ += e0 - e;
          e0 = e;
          rebuildNeighbours(t);
          rs = relaxOnce(rs.dtau);
        }
        if (rs.interrupted) {  // the wall-time budget is spent: keep the unrelaxed state, the run stops here
          y_ = y_before;
          R_.stopped_inside_event = true;
          break;
        }
        // Not converged within relaxation_max_iterations (a mechanism of the frictionless contacts: a fragment
        // tipping or squeezed out): the state is kept as far as it relaxed, its energy change booked, and the
        // cascade goes on from it (a bond overloaded there breaks now, since a root already past cannot be
        // located); the integrator resolves what is left of the transient.
        if (!rs.converged) ++R_.relax_failures;
        e = storedEnergy(t, y_.data());
        event_loss_ += e0 - e;
        relaxed = rs.converged;
        const auto [b, shear] = mostOverloaded(t);
        if (b < 0) break;
        e = breakBond(t, b, shear, generation, e);
        ++cost.bonds;
        progressCascade(t, cost);
        relaxed = false;
        // The wall-time budget ends inside a cascade (a large one can take minutes): stop resolving it; the run
        // stops after this event (runSegment) with the cascade's state so far as its last sample.
        if (budgetSpent()) {
          R_.stopped_inside_event = true;
          break;
        }
      }
      if (relaxed && !broke.empty()) {
        relaxed = relaxer_->startOnSlowManifold(t, y_.data(), h_ref);
        if (relaxed) {
          event_loss_ += e - storedEnergy(t, y_.data());
          ++R_.slow_manifold_starts;
        }
      }
    }
    reinit(t, relaxed ? h_relaxed : h_unrelaxed);
    event_wall_ += wallClock() - w0;
    if (cost.bonds == 0) return;
    closePending();
    pending_ = cost;
    pending_h_ = h_ref;
    pending_wall0_ = w0;
  }

  /// The integrator's Newton iteration failed repeatedly at t (typically a fragment freed by a cascade that the
  /// event relaxation could not bring to rest gliding far within one step): in the quasi-static mode the state is
  /// relaxed to equilibrium at t as at a breakage event (energy booked as event relaxation loss; bonds it
  /// overloads break as a cascade), then the integrator restarts from its own first-step estimate (inertial:
  /// from a tenth of the explicit critical step). Logged as an "integrator_recovery" event; after
  /// kMaxRecoveriesInARow failures without an accepted step in between, the run stops with the package's message.
  void recover(double t) {
    if (++recoveries_in_a_row_ > kMaxRecoveriesInARow)
      throw SolverError(integ_->lastFailure() + " (" + std::to_string(kMaxRecoveriesInARow) +
                        " recoveries at this time did not help)");
    ++R_.recoveries;
    R_.events.push_back({t, sys_.plate().displacement(t), "integrator_recovery", -1, -1, "", 0, 0, 0});
    const bool inertial = sys_.mode() == SolverMode::Inertial;
    topologyChange(t, {}, relaxer_.has_value(), s_.solver.max_step_s, 0.0,
                   inertial ? 0.1 * R_.explicit_step_s : 0.0);
  }

  /// Every re-initialisation: rebase the orientations (and re-anchor the friction measures), rebuild the neighbour
  /// list when its root fired or a relaxation reached its validity bound, bring the stick/slip
  /// flags in line with the (possibly relaxed) state, logging each change as an event, restart the integrator.
  void reinit(double t, double h0) {
    sys_.rebase(y_.data());
    if (rebuild_requested_ || sys_.neighbourRoot(y_.data()) <= 0 || sys_.hasUnpatternedContact(y_.data()))
      rebuildNeighbours(t);
    syncFlags(t);
    integ_->reinit(t, y_.data(), q_.data(), h0);
  }

  /// Brings the contact, contact-state and stick/slip flags in line with y_ at t (logging each change; a toggled
  /// contact state's jump of the stored energy booked as an event loss) and removes the particles that are loose
  /// now (e.g. a sphere an event relaxation pushed out of its cradle). True when anything changed.
  bool syncFlags(double t) {
    bool changed = false;
    for (const auto& [r, touching] : sys_.syncContacts(t, y_.data())) logContact(t, r, touching), changed = true;
    if (removeLooseNow(t)) changed = true;
    const double e_before = storedEnergy(t, y_.data());
    const auto switched = sys_.syncContactStates(t, y_.data());
    if (!switched.empty()) event_loss_ += e_before - storedEnergy(t, y_.data()), changed = true;
    for (const auto& [r, what] : switched) logContactState(t, r, what);
    for (const auto& [r, stick] : sys_.syncFrictionModes(t, y_.data())) logFriction(t, r, stick), changed = true;
    return changed;
  }

  void logContact(double t, const RootId& r, bool touching) {
    const auto& ids = sys_.particleIds();
    const char* kind = touching ? "contact_on" : "contact_off";
    if (r.kind == RootKind::PairContact) {
      const auto [i, j] = sys_.pairEnds(r.index);
      R_.events.push_back({t, sys_.plate().displacement(t), kind, ids[i], ids[j], "particle", 0, 0, 0});
    } else {
      R_.events.push_back({t, sys_.plate().displacement(t), kind, ids[sys_.wallBody(r.index)], -1,
                           r.kind == RootKind::PinContact ? "pin" : "plate", 0, 0, 0});
    }
  }

  void logContactState(double t, const RootId& r, const std::string& what) {
    const auto& ids = sys_.particleIds();
    const bool pair = r.kind == RootKind::PairSwitch || r.kind == RootKind::PairBridge;
    const bool pin = r.kind == RootKind::PinSwitch || r.kind == RootKind::PinBridge;
    const auto [i, j] = pair ? sys_.pairEnds(r.index) : std::make_pair(sys_.wallBody(r.index), -1);
    R_.events.push_back({t, sys_.plate().displacement(t), what, ids[i], j < 0 ? -1 : ids[j],
                         pair ? "particle" : pin ? "pin" : "plate", 0, 0, 0});
  }

  void logFriction(double t, const RootId& r, bool stick) {
    const auto& ids = sys_.particleIds();
    long a = -1, b = -1;
    std::string target = "particle";
    const bool roll = r.kind == RootKind::PairRolling || r.kind == RootKind::PinRolling ||
                      r.kind == RootKind::PlateRolling;
    if (r.kind == RootKind::PairFriction || r.kind == RootKind::PairRolling) {
      const auto [i, j] = sys_.pairEnds(r.index);
      a = ids[i], b = ids[j];
    } else {
      a = ids[r.index];
      target = r.kind == RootKind::PinFriction || r.kind == RootKind::PinRolling ? "pin" : "plate";
    }
    const char* kind = roll ? (stick ? "hold" : "roll") : (stick ? "stick" : "slip");
    R_.events.push_back({t, sys_.plate().displacement(t), kind, a, b, target, 0, 0, 0});
  }

  /// Progress inside a long cascade (each generation is a relaxation; large agglomerates spend minutes here).
  void progressCascade(double t, const EventCost& cost) {
    if (!s_.progress) return;
    const double now = wallClock();
    if (now - last_progress_ < 2.0) return;
    last_progress_ = now;
    std::fprintf(stderr, "        cascade at t = %.6g s: %d bonds broken in this event so far, %d relaxation "
                 "iterations\n", t, cost.bonds, cost.relax_iterations);
  }

  void progress(double t) {
    if (!s_.progress) return;
    const double now = wallClock();
    if (now - last_progress_ < 2.0) return;
    if (last_progress_ == 0) start_wall_ = now;
    last_progress_ = now;
    const double t0 = segs_.front().t_start, t1 = segs_.back().t_end;
    long broken = 0;
    for (double bt : R_.bond_break_time) broken += !std::isnan(bt);
    const IntegratorStats st = totalStats();
    // An integrator just re-initialised or re-created (at an event, a rebuild) has no step yet (lastStep 0).
    char h[32] = "restarting";
    if (integ_->lastStep() > 0) std::snprintf(h, sizeof h, "%.2g s", integ_->lastStep());
    std::fprintf(stderr, "[%5.1f%%] t = %.4g s, d = %.4g m, bonds broken %ld, steps %zu (h = %s, Newton "
                 "failures %ld), events %zu, elapsed %.1f s\n", 100 * (t - t0) / (t1 - t0), t,
                 sys_.plate().displacement(t), broken, st.steps, h, st.newton_conv_fails,
                 R_.events.size(), now - start_wall_);
  }

  System& sys_;
  const std::vector<Segment>& segs_;
  const RunSettings& s_;
  Index n_;
  // y_, q_: state and quadratures at the run's time (q_ refreshed after every step, runSegment); ys_, qs_: a
  // sample's
  std::vector<double> y_, ys_, q_, qs_;
  std::unique_ptr<Integrator> integ_;
  Integrator::Callbacks cb_;
  IntegratorKind kind_ = IntegratorKind::Ida;
  bool krylov_ = false;
  SparseLu sparse_lu_;  // solver.sparse_lu resolved on the start size
  std::size_t seg_ = 0;                 // current protocol segment
  bool rebuild_requested_ = false;      // the NeighbourRebuild root fired
  IntegratorStats carried_stats_;       // of the integrators replaced at rebuilds
  Timers carried_timers_;
  Timers carried_relax_timers_;  ///< of the relaxers replaced at neighbour-list rebuilds
  std::optional<Relaxer> relaxer_;
  bool relax_at_events_ = false;
  bool explicit_ = false;  // solver.integrator = "explicit" (explicit_integrator.hpp)
  static constexpr int kMaxRecoveriesInARow = 3;
  /// IDAS Newton iterations per step attempt on the quasi-static GMRES path when the case leaves
  /// solver.max_newton_iterations at 0 (measured on titania_pin_short, README "Linear algebra").
  static constexpr int kKrylovNewtonIterations = 20;
  /// Neighbour-list rebuilds within one event's relaxations (all its cascade generations) before the relaxation
  /// counts as unconverged (relaxation.hpp).
  static constexpr int kMaxRelaxationRebuilds = 50;
  int recoveries_in_a_row_ = 0;
  RunResult R_;
  double event_loss_ = 0, broken_energy_ = 0, removed_energy_ = 0, event_wall_ = 0, initial_energy_ = 0;
  long last_nst_ = 0;
  std::optional<EventCost> pending_;
  double pending_h_ = 0, pending_wall0_ = 0, last_progress_ = 0, start_wall_ = 0;
  double run_wall0_ = 0;  // wallClock() at the start of run() (steps.csv wall_s)
};

}  // namespace

int bdfMaxOrder(const SolverInput& s) {
  if (s.max_order > 0) return s.max_order;
  return s.mode == SolverMode::Inertial && s.rtol >= kLooseInertialRtol ? 2 : 5;
}

IntegratorKind integratorKind(SolverMode mode, IntegratorChoice c) {
  if (c == IntegratorChoice::Cvode) return IntegratorKind::Cvode;
  if (c == IntegratorChoice::Ida) return IntegratorKind::Ida;
  return mode == SolverMode::QuasiStatic ? IntegratorKind::Ida : IntegratorKind::Cvode;
}

RunResult runSimulation(System& sys, const std::vector<Segment>& segments, const RunSettings& s) {
  if (segments.empty()) throw InputError("protocol: no segments");
  Runner r(sys, segments, s);
  return r.run();
}

}  // namespace ibond
