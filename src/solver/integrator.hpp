// ibond::Integrator — a thin C++ interface over the two SUNDIALS BDF integrators ibond uses, both with Newton
// iteration and SUNLinSol_KLU on a CSC SUNSparseMatrix built from the system's analytic Jacobian:
//   CVODES  y' = f(t, y)                      (cvode_integrator.cpp): the inertial mode, and the quasi-static mode
//                                               when every component is to be under error control;
//   IDAS    F(t, y, y') = f(t, y) - y' = 0    (ida_integrator.cpp): the same ODE written implicitly, so that
//           components may be excluded from the local error test (IDASetSuppressAlg): the quasi-static mode's
//           slaved particle coordinates (see simulation.hpp). The Newton iteration still converges them.
// Both: RAII for every SUNDIALS handle; callbacks are std::function; an exception thrown in a callback is caught
// before it reaches C (SUNDIALS gets -1, unrecoverable) and re-thrown from the call that returned. Every return
// flag is checked. Counters are summed over re-initialisations. Quadratures (under error control with
// quadrature_rtol / quadrature_atol) integrate the energy rates of the balance.
#pragma once
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "solver/sparse_pattern.hpp"
#include "solver/sundials_handles.hpp"
#include "solver/symmetric_preconditioner.hpp"

namespace ibond {

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, lin_setups = 0, newton_iters = 0, newton_conv_fails = 0,
       err_test_fails = 0, root_evals = 0, reinits = 0, linear_iters = 0;
  long linear_conv_fails = 0;  ///< GMRES solves that ended unconverged (IDAS' ncfl; 0 on the direct paths)
};

/// Sums counters (a run that re-creates its integrator at a neighbour-list rebuild adds them up).
IntegratorStats& operator+=(IntegratorStats& a, const IntegratorStats& b);

enum class IntegratorKind { Cvode, Ida };

class Integrator {
 public:
  struct Callbacks {
    std::function<void(double t, const double* y, double* ydot)> rhs;
    std::function<void(double t, const double* y, double* csc_values)> jacobian;  ///< df/dy
    std::function<void(double t, const double* y, double* g)> roots;  ///< may be empty (no roots)
    std::function<void(double t, const double* y, double* q)> quadratures;  ///< may be empty
    /// The symmetric preconditioner's row scaling at y (System::symmetricRowScaling; with symmetric_particles).
    std::function<void(const double* y, double* blocks)> symmetric_scaling;
  };
  struct Options {
    double rtol = 1e-6;
    std::vector<double> atol;  ///< per component
    /// Per component: 1 = in the local error test, 0 = excluded (IDAS only; empty = all in the test).
    std::vector<char> error_controlled;
    double max_step = 0;       ///< 0: no limit
    int max_order = 5;
    int max_newton_iterations = 0;  ///< per step attempt; 0: the SUNDIALS default (CVODES 3, IDAS 4)
    long max_steps = 100000;   ///< per step() call
    SparseLu sparse_lu;  ///< the direct solver of the Newton systems (and of the GMRES preconditioner)
    /// > 0: that sparse LU factorises the Schur complement of the components [schur_from, n) (the bonds'
    /// internal variables, whose block must be diagonal: schur_lu.hpp); 0: the whole Newton matrix.
    Index schur_from = 0;
    /// false = Newton systems solved by KLU at every linear setup; true = GMRES on the exact Newton operator,
    /// left-preconditioned by a KLU factorisation kept across steps (ida_integrator.cpp, cvode_integrator.cpp).
    bool krylov = false;
    /// > 0 (IDAS with krylov and schur_from > 0 only): the preconditioner factorises the symmetrised, row-scaled S
    /// of this many particles by CHOLMOD (symmetric_preconditioner.hpp, solver.preconditioner), its scaling from
    /// Callbacks::symmetric_scaling at every preconditioner setup.
    int symmetric_particles = 0;
    int num_roots = 0;
    std::vector<int> root_directions;
    int num_quadratures = 0;
    double quadrature_rtol = 1e-4;   ///< relative tolerance of the quadratures (energies)
    double quadrature_atol = 1e-18;  ///< absolute tolerance of the quadratures [J]
  };
  /// ConvergenceFailure: the Newton iteration failed repeatedly (CV_CONV_FAILURE, IDA_CONV_FAIL); t and y are the
  /// last successful point and lastFailure() holds the package's message. Other failures throw SolverError.
  enum class Status { Step, Root, StopTime, ConvergenceFailure };

  virtual ~Integrator() = default;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// One internal step towards the stop time; t and y receive the reached time and state (at a root: the root
  /// time and the interpolated state).
  virtual Status step(double& t, double* y) = 0;
  virtual void setStopTime(double tstop) = 0;
  /// Re-initialises at (t, y) keeping the quadratures q; h0 > 0 sets the first step (0: the integrator's estimate).
  virtual void reinit(double t, const double* y, const double* q, double h0) = 0;
  /// Interpolated state / quadratures at t within the last step.
  virtual void interpolate(double t, double* y) const = 0;
  virtual void interpolateQuadratures(double t, double* q) const = 0;
  virtual std::vector<int> rootsFound() const = 0;
  virtual double lastStep() const = 0;
  /// Replaces the root functions by num_roots new ones with these directions (a neighbour-list rebuild that kept
  /// the pattern and layout; the callback then returns the new set). Call before reinit().
  void setRoots(int num_roots, const std::vector<int>& directions) {
    opt_.num_roots = num_roots;
    opt_.root_directions = directions;
    applyRoots();
  }
  /// The message of the last failure the package reported (ConvergenceFailure).
  const std::string& lastFailure() const { return last_message_; }
  /// Local error estimate of the last step times the error weights, per component (|.| > 1 limits the step;
  /// components outside the error test give 0): which state components set the step size.
  virtual const std::vector<double>& weightedLocalErrors() = 0;
  IntegratorStats stats() const;  ///< summed over re-initialisations
  Timers& timers() { return timers_; }
  const Timers& timers() const { return timers_; }
  long numEquations() const { return n_; }

 protected:
  Integrator(const SparsePattern& pattern, Callbacks cb, Options opt);
  virtual IntegratorStats current() const = 0;  ///< counters since the last re-initialisation
  /// (Re-)registers opt_.num_roots / root_directions with the package (setRoots, and the construction).
  virtual void applyRoots() = 0;
  /// Runs f inside a C callback: 0 on success, -1 (unrecoverable) with the exception kept for call().
  template <class F>
  int guard(F&& f) {
    try {
      f();
      return 0;
    } catch (...) {
      pending_ = std::current_exception();
      return -1;
    }
  }
  /// Checks a SUNDIALS flag: re-throws a pending callback exception, or throws SolverError with the message.
  void call(int flag, const char* what) const;
  /// A_ on the pattern and ls_, the timed direct solver of it (Options sparse_lu, schur_from); with
  /// Options::krylov also gmres_ (SPGMR, left-preconditioned, vectors like y) and ls_ initialised as its
  /// preconditioner. The package attaches them (its own SetLinearSolver calls).
  void createLinearSolvers(N_Vector y);
  void finishInterval();  ///< before a re-initialisation: books the counters of the interval
  /// The packages' getters share their signatures: CVodeGetDky / IDAGetDky (and the Quad variants), and
  /// CVodeGetEstLocalErrors / IDAGetEstLocalErrors, CVodeGetErrWeights / IDAGetErrWeights.
  using DkyFn = int (*)(void*, double, int, N_Vector);
  using VectorGetFn = int (*)(void*, N_Vector);
  /// The interpolant at t (derivative order 0) into out[0..n), checked.
  void interpolateWith(DkyFn fn, const char* what, void* mem, double t, double* out, long n) const;
  /// weighted_ = local error estimate x error weight (x mask, if not empty), per component.
  const std::vector<double>& weightedErrorsWith(VectorGetFn errors, VectorGetFn weights, void* mem,
                                                const std::vector<double>& mask);

  const SparsePattern& pattern_;
  Callbacks cb_;
  Options opt_;
  long n_;
  ContextPtr ctx_;
  Timers timers_;
  std::string last_message_;
  FlagNameFn flag_name_ = nullptr;
  std::vector<double> weighted_;
  VectorPtr ele_, ewt_;  // local error estimates and error weights (weightedErrorsWith)
  // the Newton matrix and its solvers (createLinearSolvers; after ctx_ and timers_, which outlive them)
  MatrixPtr A_;
  LinSolPtr ls_, gmres_;
  SymmetricScaling symmetric_;  // the symmetric preconditioner's row scaling (Options::symmetric_particles > 0)

 private:
  IntegratorStats done_;  // counters of finished re-initialisation intervals
  mutable std::exception_ptr pending_;
};

std::unique_ptr<Integrator> makeCvodeIntegrator(const SparsePattern& pattern, Integrator::Callbacks cb,
                                                Integrator::Options opt, double t0, const double* y0);
std::unique_ptr<Integrator> makeIdaIntegrator(const SparsePattern& pattern, Integrator::Callbacks cb,
                                              Integrator::Options opt, double t0, const double* y0);
inline std::unique_ptr<Integrator> makeIntegrator(IntegratorKind kind, const SparsePattern& pattern,
                                                  Integrator::Callbacks cb, Integrator::Options opt, double t0,
                                                  const double* y0) {
  return kind == IntegratorKind::Ida ? makeIdaIntegrator(pattern, std::move(cb), std::move(opt), t0, y0)
                                     : makeCvodeIntegrator(pattern, std::move(cb), std::move(opt), t0, y0);
}

}  // namespace ibond
