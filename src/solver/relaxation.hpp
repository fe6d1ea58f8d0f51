// Event relaxation of the quasi-static mode: after a bond breaks, the released energy is dissipated at once and
// the new topology is brought to equilibrium at the event time, with the plate and the Maxwell variables frozen.
//
// Pseudo-transient continuation (Kelley & Keyes 1998) on the overdamped right-hand side f_s = F / c (particle
// rows; without the background flow of drag_frame = affine, so that f_s = 0 is the equilibrium F = 0):
//   (I - dtau J_ss) delta = dtau f_s(y),  y <- y + delta,   dtau follows the residual ratio (switched evolution
// relaxation, at most x10 per step; Newton as dtau -> inf). A step that raises the residual more than x10 is
// backtracked to 1/2, 1/4, 1/8 of itself before dtau is cut x10. It is robust to free fragments (singular
// stiffness). The factorisation of I - dtau J is kept for chord (modified-Newton) steps while each contracts the
// residual x4 or better, and renewed at the SER dtau when one does not (that chord step is discarded): measured
// on the default case (scripts/bench), 148 instead of 430 factorisations, 0.25 s instead of 1.38 s per
// breakage event. With krylov (solver.linear_solver = "gmres"), a step that would need a fresh
// factorisation is first tried by GMRES on the current matrix I - dtau J(y), right-preconditioned by the kept
// factorisation: in the Newton regime (dtau |lambda| >> 1 for the loaded modes) P^-1 M is close to a multiple of
// I whatever the two dtau, so GMRES converges in a few iterations; only when it does not is the matrix
// factorised again. Converged when || h_ref f_s ||_WRMS < tol, i.e. the residual velocity moves no component by
// more than tol of its error weight within the first restart step h_ref (a contact slip state: within its slip
// time tau_s, all it can move). Not converged after max_iter iterations: the caller decides (at an event,
// simulation.cpp keeps the state as far as it relaxed and lets the integrator resolve the rest; settle.hpp accepts
// a residual below 1 and throws above).
// Merit (solver.relaxation_merit, default energy). With the Maxwell variables, contact states and plate held, the
// particle loads of a system without friction and external torques derive from a potential U (bond, contact and
// rig energy minus the work of constant external forces; System::hasPotential, rhsWithPotential), and every step
// of the iteration at a small enough dtau goes down it (dU/dtau = -sum |F|^2 / c). The energy merit accepts a fresh
// step that lowers U or the residual (a residual above x10 of the last one is a blow-up in either case) and grows
// dtau at least x2 after a step that lowered U. The residual merit (below, and where U does not exist) follows
// the residual ratio alone, and a soft mode starves it: the N = 1 000 scaling template with seed 9 settled
// in 290 iterations, ~150 of them at a residual near 250 that fell by 0.5 % per iteration while dtau grew by the
// same 0.5 %; with the energy merit it settled in 19 (README "Two formulations"). The convergence test stays the
// residual's.
// Neighbour list: the relaxation sees only the pairs of the list, which is valid while the two largest particle
// displacements since the build add up to less than the skin (System::neighbourRoot >= 0). A step that would
// leave that region is cut back to its boundary (bisection along the step) and the relaxation returns
// needs_rebuild; the caller rebuilds the list there and relaxes on (the same after a step that brings a
// candidate the pattern does not hold yet within range: System::hasUnpatternedContact), at the pseudo-time step
// the stopped relaxation had reached (RelaxationStats::dtau). Restarted at h_ref instead, a relaxation stopped
// while it followed a mechanism at a small dtau cut dtau x10 per rejected fresh step to get back there: on the
// N = 1 000 scaling template, a quarter of 33 stops came at dtau <= 1e-2 h_ref, and 11 restarts rejected 26
// fresh steps (1-4 each; README "Status", 2026-12-24). Without this, a fragment
// freed by a breakage could be relaxed through an unlisted neighbour: measured on the default case with
// relaxation_time_s = 1e-6, an overlap of ~6 um found at the next rebuild, whose Hertz energy (2.4e-6 J, 70 times
// the plate work) the drag then dissipated.
// Local relaxation (solver.relaxation_local_layers = L > 0; off by default). After one bond breaks, the residual
// is large only at its two particles. The relaxation then starts with a local phase: the components whose
// residual exceeds the tolerance, and those within L steps of the matrix graph of them (local_block.hpp), are
// relaxed by the same iteration on their own KLU factorisation, the others held; it is skipped when they are more
// than a quarter of the fast components. The global iteration follows from there. With it comes a second
// convergence test: a contracting step, at a pseudo-time step of at least h_ref, that moves every fast component
// by less than tol of its error weight (WRMS) ends the iteration. The residual test alone weighs the residual
// velocity over h_ref, i.e. the stiff far-field displacements of the load the broken bond leaves behind at
// h_ref / t_relax (~10^3) times below the error weights, which no local phase can reach; with the step-size test
// the state is within tol of the error weights of its equilibrium and the integrator's Newton iteration takes the
// rest. Measured on the N = 1000 scaling template with L = 2 (150 s runs, README "Status"): 14.6 global + 3.6
// local iterations per broken bond against 18.4 global (per converged relaxation 6.9 + 3.6 against 12.4, in runs
// beside another job); the local phase without the step-size test saved 10 % of the global iterations. The
// simulated time reached stayed within the run-to-run spread, so the option is off by default.
// Linear algebra on the fast block: the Maxwell variables are frozen (their rows of J are zero, their residual is
// zero), so the Newton matrix is block upper triangular, [[I - dtau J_ff, -dtau J_fw], [0, I]], and every step has
// delta_w = 0 and delta_f = (I - dtau J_ff)^-1 dtau f_f. The relaxer factorises, solves and runs GMRES on the
// ns x ns block J_ff alone (6 000 of the 23 820 equations at N = 1 000, a third of the Jacobian's entries) instead
// of on the whole system, whose factorisation treated the frozen rows' structural entries as nonzeros.
// Slow-manifold start: at equilibrium f_s = 0, but the loaded solution drifts, ydot_s = -J_ss^-1 (df_s/dt + J_sw
// w'). The state is shifted by J_ss^-1 (ydot_s - v_bg - f_s) so that the rate v_bg + f_s(y0) equals that drift: the
// BDF first predictor is then right and BDF restarts at a large step instead of climbing back from ~t_relax.
#pragma once
#include <cmath>
#include <vector>

#include "solver/sundials_handles.hpp"
#include "solver/system.hpp"

namespace ibond {

class LocalBlock;

/// The convergence tolerance of relax(): || h_ref f_s ||_WRMS below it (see above).
constexpr double kRelaxationTolerance = 1e-2;

struct RelaxationStats {
  int iterations = 0;
  int factorizations = 0;
  long krylov_iterations = 0;  ///< GMRES iterations (each one KLU solve)
  bool converged = false;
  /// Stopped where the particles reached the neighbour list's validity bound (System::neighbourRoot = 0; the last
  /// step was shortened to end there, so that no particle passes through a pair the list does not hold), or
  /// after a step that brought a candidate without pattern blocks within range (System::hasUnpatternedContact):
  /// the caller rebuilds the list and relaxes on.
  bool needs_rebuild = false;
  /// Stopped because the wall clock passed the relaxer's deadline (setDeadline; the run's wall-time budget).
  bool interrupted = false;
  double residual = 0;  ///< final || h_ref f_s ||_WRMS
  /// The pseudo-time step [s] the next fresh step of the global iteration would take (0 when it did not run): a
  /// relaxation continued after needs_rebuild passes it back as relax()'s dtau0.
  double dtau = 0;
  int local_iterations = 0;      ///< iterations of the local phase (not in `iterations`)
  int local_factorizations = 0;  ///< factorisations of its sub-system (not in `factorizations`)
  long local_components = 0;     ///< size of its active set (0: no local phase)
};

class Relaxer {
 public:
  /// chord_steps: keep the factorisation while it converges fast (false: one factorisation per iteration).
  /// krylov: fresh steps by preconditioned GMRES before refactorising (see above).
  /// local_layers > 0 (solver.relaxation_local_layers): the local phase and the step-size test (see above).
  /// merit (solver.relaxation_merit): energy applies where sys.hasPotential(), else the residual merit.
  Relaxer(System& sys, double rtol, std::vector<double> atol, const SparseLu& sparse_lu,
          bool chord_steps = true, bool krylov = false, int local_layers = 0,
          RelaxationMerit merit = RelaxationMerit::Energy);
  /// With the case's settings (solver: rtol, the sparse LU for this size, chord steps, merit), a direct LU and no
  /// local phase: the settling under the preload and the reference-load relaxations.
  Relaxer(System& sys, const SolverInput& solver, std::vector<double> atol);
  Relaxer(const Relaxer&) = delete;  // the timed linear solver points at timers_
  Relaxer& operator=(const Relaxer&) = delete;
  /// From the wall-clock time `wall_s` (wallClock()) on, relax() stops before its next iteration (interrupted).
  void setDeadline(double wall_s) { deadline_ = wall_s; }
  /// Relaxes y in place to equilibrium at time t (plate at its position at t).
  /// At most max_iter iterations (solver.relaxation_max_iterations at events; not converged after them).
  /// dtau0: the first pseudo-time step [s] of the global iteration; 0 means h_ref (a new relaxation), the
  /// RelaxationStats::dtau of the stopped one continues it after a neighbour-list rebuild (see above).
  RelaxationStats relax(double t, double* y, double h_ref, double tol = kRelaxationTolerance, int max_iter = 200,
                        double dtau0 = 0);
  /// Shifts the (relaxed) y onto the slow manifold of the running plate (see header comment). Returns false and
  /// leaves y unchanged when the computed shift is not small against the error weights.
  bool startOnSlowManifold(double t, double* y, double h_ref);
  /// Wall time of this relaxer's sparse LU: factorisations (klu_setup) and solves (klu_solve: the direct steps and
  /// every GMRES preconditioner application), since construction.
  const Timers& timers() const { return timers_; }

 private:
  /// Component k of v (a residual) in units of its error weight, scaled by the time `scale` (see norm).
  double weighted(Index k, double v, const double* y, double scale) const;
  /// atol_k + rtol |y_k|: the error weight of component k, as the integrators' WRMS norm.
  double errorWeight(Index k, const double* y) const { return atol_[k] + rtol_ * std::abs(y[k]); }
  /// f(k) for each component of `comps`, or for every fast component when comps is null.
  template <class F>
  void forEachFast(const std::vector<Index>* comps, F f) const;
  /// WRMS over the fast components, normalised by their number also when summed over a subset `comps` only.
  double norm(const double* v, const double* y, double scale, const std::vector<Index>* comps = nullptr) const;
  /// The local phase's active set at the residual f_ (empty: nothing above the tolerance, or too many).
  std::vector<Index> activeComponents(const double* y, double h_ref, double tol) const;
  /// The pseudo-transient iteration from y, on the sub-system of `block` when given (the other components held);
  /// true when converged (over the block's components for a block). f_ is the residual at y on entry and on exit.
  /// dtau0: its first pseudo-time step (h_ref when 0); the global iteration leaves its next one in st.dtau.
  bool iterate(double t, double* y, double h_ref, double tol, int max_iter, RelaxationStats& st, LocalBlock* block,
               double dtau0 = 0);
  /// Factorises I - dtau J(t, y); jacobian_current: jac_ already holds J(t, y) (krylovSolve assembled it).
  void factor(double t, const double* y, double dtau, bool jacobian_current = false);
  void solve(double* x);  // in place: x <- M^-1 x
  /// x <- (I - dtau J(t, y))^-1 x by GMRES preconditioned with the kept factorisation; false if not converged.
  bool krylovSolve(double t, const double* y, double dtau, double* x);
  /// f_s (w rows zero): F / c, the residual of the equilibrium; with_flow: the rate v_bg + F / c (system.hpp).
  /// Returns the potential U at y from the same pass with the energy merit on (see above), else 0.
  double particleRhs(double t, const double* y, double* f, bool with_flow = false);
  /// jac_ <- the Jacobian of particleRhs (w rows frozen, no background flow); jfast_ <- its fast block.
  void assembleJacobian(double t, const double* y);

  System& sys_;
  double rtol_;
  std::vector<double> atol_;
  Index ns_;  // number of fast components: particles and contact slip states (the Maxwell w follow)
  std::vector<double> tmax_;  // per fast component: largest time scale of its residual (System::fastTimeScales)
  ContextPtr ctx_;
  Timers timers_;
  VectorPtr x_, b_;
  MatrixPtr A_;
  LinSolPtr ls_;
  std::vector<double> jac_, f_, ytry_, ftry_;
  // The fast block J_ff (rows and columns < ns_) that the linear algebra works on (see the header comment).
  SparsePattern fast_pattern_;
  std::vector<Index> fast_slots_;  // per entry of fast_pattern_: its slot in sys_.pattern()
  std::vector<Index> fast_diag_;   // per column of fast_pattern_: the entry of its diagonal
  std::vector<double> jfast_;      // J_ff's values (assembleJacobian)
  bool energy_merit_ = false;  // solver.relaxation_merit = energy and the loads have a potential
  double u_ = 0;               // with it: the potential at the iterate (as f_ is its residual)
  double dtau_ = 0;
  double deadline_ = HUGE_VAL;
  bool chord_steps_ = true;
  bool krylov_ = false;
  int local_layers_ = 0;
  bool have_factor_ = false;
  bool stale_factor_ = false;  // the last GMRES solve on the kept factorisation was slow: refactor next
  double dtau_krylov_ = 0;
  long krylov_iterations_ = 0;  // dtau of the matrix GMRES applies
  LinSolPtr gmres_;
  VectorPtr gx_, gb_;
};

}  // namespace ibond
