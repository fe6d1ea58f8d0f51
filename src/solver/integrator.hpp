// ibond::Integrator — a thin C++ wrapper over CVODES (BDF, Newton, SUNLinSol_KLU on a CSC SUNSparseMatrix).
// RAII for every SUNDIALS handle; callbacks are std::function; exceptions thrown in a callback are caught before
// they reach C, CVODE gets -1 (unrecoverable) and the exception is re-thrown from advance(). Every return flag is
// checked. Counters are summed over re-initialisations (CVodeReInit resets CVODE's own).
// Quadratures (CVODES, under error control with rtol and quadrature_atol) integrate the energy rates of the balance.
#pragma once
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "solver/sparse_pattern.hpp"
#include "solver/sundials_handles.hpp"

namespace ibond {

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, lin_setups = 0, newton_iters = 0, newton_conv_fails = 0,
       err_test_fails = 0, root_evals = 0, reinits = 0;
};

class Integrator {
 public:
  struct Callbacks {
    std::function<void(double t, const double* y, double* ydot)> rhs;
    std::function<void(double t, const double* y, double* csc_values)> jacobian;
    std::function<void(double t, const double* y, double* g)> roots;  ///< may be empty (no roots)
    std::function<void(double t, const double* y, double* q)> quadratures;  ///< may be empty
  };
  struct Options {
    double rtol = 1e-6;
    std::vector<double> atol;  ///< per component
    double max_step = 0;       ///< 0: no limit
    int max_order = 5;
    long max_steps = 100000;   ///< per advance() call
    std::string klu_ordering = "amd";
    int num_roots = 0;
    std::vector<int> root_directions;
    int num_quadratures = 0;
    double quadrature_rtol = 1e-4;   ///< relative tolerance of the quadratures (energies)
    double quadrature_atol = 1e-18;  ///< absolute tolerance of the quadratures [J]
  };
  enum class Status { Step, Root, StopTime };

  Integrator(const SparsePattern& pattern, Callbacks cb, Options opt, double t0, const double* y0);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// One internal step (CV_ONE_STEP) towards tstop; t and y receive the reached time and state (at a root: the
  /// root time and the interpolated state).
  Status step(double& t, double* y);
  void setStopTime(double tstop);
  /// Re-initialises at (t, y) keeping the quadratures q; h0 > 0 sets the first step (0: CVODE's estimate).
  void reinit(double t, const double* y, const double* q, double h0);
  /// Interpolated state / quadratures at t within the last step.
  void interpolate(double t, double* y) const;
  void interpolateQuadratures(double t, double* q) const;
  std::vector<int> rootsFound() const;
  double lastStep() const;
  /// Local error estimate of the last step times the error weights, per component (|.| > 1 limits the step):
  /// which state components set the step size.
  const std::vector<double>& weightedLocalErrors();
  IntegratorStats stats() const;  ///< summed over re-initialisations
  Timers& timers() { return timers_; }
  const Timers& timers() const { return timers_; }
  long numEquations() const { return n_; }

 private:
  static int rhsC(double t, N_Vector y, N_Vector yd, void* self);
  static int jacC(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* self, N_Vector, N_Vector, N_Vector);
  static int rootC(double t, N_Vector y, double* g, void* self);
  static int quadC(double t, N_Vector y, N_Vector q, void* self);
  static void errC(int code, const char* module, const char* fn, char* msg, void* self);
  template <class F>
  int guard(F&& f);
  void call(int flag, const char* what);
  IntegratorStats current() const;

  const SparsePattern& pattern_;
  Callbacks cb_;
  Options opt_;
  long n_;
  ContextPtr ctx_;
  VectorPtr y_, q_, atol_;
  VectorPtr ele_, ewt_;             // local error estimate and weights (weightedLocalErrors)
  std::vector<double> weighted_;
  MatrixPtr A_;
  LinSolPtr ls_;
  void* mem_ = nullptr;
  IntegratorStats done_;  // counters of finished re-initialisation intervals
  Timers timers_;
  std::exception_ptr pending_;
  std::string last_message_;
};

}  // namespace ibond
