// IDAS wrapper: the ODE y' = f(t, y) written as the implicit system F(t, y, y') = f(t, y) - y' = 0 and integrated
// by IDAS (variable-order BDF, Newton, KLU), one internal step per step() (IDA_ONE_STEP). See integrator.hpp.
//   iteration matrix   dF/dy + c_j dF/dy' = J - c_j I,   J = df/dy (the system's analytic Jacobian), c_j = alpha/h
//   error test         over the components with error_controlled = 1 only (IDASetId + IDASetSuppressAlg);
//                      the Newton iteration converges every component under the full error weights.
//   consistent start   y'(t0) = f(t0, y0) (exact for an ODE); the same at every re-initialisation.
//   first step         unless given: h0 = min(1e-3 s, max_step, 0.5 / ||y'||) in the WRMS norm of ALL components
//                      (IDAS' own rule, but without the mask: with the slaved components out of the norm a
//                      start from rest, y'_controlled = 0, would give 1e-3 s whatever the motion).
//   linear solver      Options::krylov false (klu): KLU factorises J - c_j I at every IDAS linear setup (c_j
//                      changed by more than IDAS' threshold, or a Newton failure);
//                      true (gmres): GMRES (SPGMR) on the exact Newton operator (IDAS' difference-quotient J v),
//                      left-preconditioned by P = J(y_f) - c_f I factorised by KLU at an earlier state y_f and
//                      c_f, kept while 1/kKeepRatio < c_j / c_f < kKeepRatio and Newton has not failed since:
//                      P^-1 (J - c_j I) has eigenvalues between 1 (stiff modes) and c_j / c_f (slow modes),
//                      so GMRES converges in a few iterations, each a sparse residual and a KLU solve.
//                      (solver.linear_solver = auto chooses between them by size: simulation.cpp.)
#include <idas/idas.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>

#include "solver/integrator.hpp"

namespace ibond {
namespace {

/// krylov: the preconditioner is kept while c_j stays within this factor of its c_f. In the quasi-static mode c_j
/// only enters the Maxwell rows (c_j + 1/tau on their diagonal) and the free modes, two clusters GMRES resolves in
/// a few iterations: measured on the N = 1000 agglomerate loaded to 0.8 um, 4 instead of 12 integrator
/// factorisations with 100 instead of 4 (the same force to 1e-5 of the peak; loaded to 2 um, 16 instead of 33).
constexpr double kKeepRatio = 100.0;
/// krylov: ... and while GMRES needs at most this many iterations per Newton iteration since the factorisation
/// (evaluated once 3 Newton iterations have been made on it); a stale preconditioner (a topology change since, many
/// contacts made) is refactored rather than paid for in KLU solves.
constexpr double kSlowKrylovPerNewton = 4.0;

class IdaIntegrator final : public Integrator {
 public:
  IdaIntegrator(const SparsePattern& pattern, Callbacks cb, Options opt, double t0, const double* y0)
      : Integrator(pattern, std::move(cb), std::move(opt)) {
    flag_name_ = IDAGetReturnFlagName;
    diag_ = pattern_.diagonalSlots();
    y_ = makeVector(n_, ctx_.get());
    yp_ = makeVector(n_, ctx_.get());
    setState(t0, y0);
    atol_ = makeVector(n_, ctx_.get());
    std::copy(opt_.atol.begin(), opt_.atol.end(), N_VGetArrayPointer(atol_.get()));
    mem_ = IDACreate(ctx_.get());
    if (!mem_) throw SolverError("IDACreate failed");
    call(IDASetErrHandlerFn(mem_, errC, this), "IDASetErrHandlerFn");
    call(IDAInit(mem_, resC, t0, y_.get(), yp_.get()), "IDAInit");
    call(IDASetUserData(mem_, this), "IDASetUserData");
    call(IDASVtolerances(mem_, opt_.rtol, atol_.get()), "IDASVtolerances");
    call(IDASetMaxOrd(mem_, opt_.max_order), "IDASetMaxOrd");
    call(IDASetMaxNumSteps(mem_, opt_.max_steps), "IDASetMaxNumSteps");
    if (opt_.max_step > 0) call(IDASetMaxStep(mem_, opt_.max_step), "IDASetMaxStep");
    mask_.assign(n_, 1.0);
    if (!opt_.error_controlled.empty()) {
      id_ = makeVector(n_, ctx_.get());
      double* id = N_VGetArrayPointer(id_.get());
      for (Index k = 0; k < n_; ++k) id[k] = mask_[k] = opt_.error_controlled[k] ? 1.0 : 0.0;
      call(IDASetId(mem_, id_.get()), "IDASetId");
      call(IDASetSuppressAlg(mem_, SUNTRUE), "IDASetSuppressAlg");
    }
    createLinearSolvers(y_.get());
    if (opt_.krylov) {
      call(IDASetLinearSolver(mem_, gmres_.get(), nullptr), "IDASetLinearSolver (SPGMR)");
      call(IDASetPreconditioner(mem_, psetupC, psolveC), "IDASetPreconditioner");
    } else {
      call(IDASetLinearSolver(mem_, ls_.get(), A_.get()), "IDASetLinearSolver");
      call(IDASetJacFn(mem_, jacC), "IDASetJacFn");
    }
    call(IDASetInitStep(mem_, firstStep()), "IDASetInitStep");
    if (opt_.max_newton_iterations > 0)
      call(IDASetMaxNonlinIters(mem_, opt_.max_newton_iterations), "IDASetMaxNonlinIters");
    applyRoots();
    if (opt_.num_quadratures > 0 && cb_.quadratures) {
      q_ = makeVector(opt_.num_quadratures, ctx_.get());
      call(IDAQuadInit(mem_, quadC, q_.get()), "IDAQuadInit");
      call(IDAQuadSStolerances(mem_, opt_.quadrature_rtol, opt_.quadrature_atol), "IDAQuadSStolerances");
      call(IDASetQuadErrCon(mem_, SUNTRUE), "IDASetQuadErrCon");
    }
  }
  ~IdaIntegrator() override {
    if (mem_) IDAFree(&mem_);
  }

  Status step(double& t, double* y) override {
    double tret = 0;
    const int flag = IDASolve(mem_, t + 1.0, &tret, y_.get(), yp_.get(), IDA_ONE_STEP);  // tout: direction only
    if (flag != IDA_CONV_FAIL) call(flag, "IDASolve");
    t = tret;
    const double* src = N_VGetArrayPointer(y_.get());
    std::copy(src, src + n_, y);
    if (flag == IDA_CONV_FAIL) return Status::ConvergenceFailure;
    if (flag == IDA_ROOT_RETURN) return Status::Root;
    if (flag == IDA_TSTOP_RETURN) return Status::StopTime;
    return Status::Step;
  }

  void setStopTime(double tstop) override { call(IDASetStopTime(mem_, tstop), "IDASetStopTime"); }

  void reinit(double t, const double* y, const double* q, double h0) override {
    finishInterval();
    setState(t, y);
    call(IDAReInit(mem_, t, y_.get(), yp_.get()), "IDAReInit");
    // The pattern of an integrator never changes (broken bonds stay as explicit zeros; a neighbour-list rebuild
    // with new candidates re-creates the integrator): the kept preconditioner stays valid across a
    // re-initialisation, and a topology change shows up as slow GMRES or a Newton failure and refactors it.
    kept_.restartCounters();
    nli_at_factor_ = 0;
    nni_at_factor_ = 0;
    if (q_) {
      std::copy(q, q + opt_.num_quadratures, N_VGetArrayPointer(q_.get()));
      call(IDAQuadReInit(mem_, q_.get()), "IDAQuadReInit");
    }
    call(IDASetInitStep(mem_, h0 > 0 ? h0 : firstStep()), "IDASetInitStep");
  }

  void interpolate(double t, double* y) const override {
    interpolateWith(IDAGetDky, "IDAGetDky", mem_, t, y, n_);
  }

  void interpolateQuadratures(double t, double* q) const override {
    if (q_) interpolateWith(IDAGetQuadDky, "IDAGetQuadDky", mem_, t, q, opt_.num_quadratures);
  }

  std::vector<int> rootsFound() const override {
    std::vector<int> r(opt_.num_roots, 0);
    if (opt_.num_roots > 0) call(IDAGetRootInfo(mem_, r.data()), "IDAGetRootInfo");
    return r;
  }

  double lastStep() const override {
    double h = 0;
    IDAGetLastStep(mem_, &h);
    return h;
  }

  const std::vector<double>& weightedLocalErrors() override {
    return weightedErrorsWith(IDAGetEstLocalErrors, IDAGetErrWeights, mem_, mask_);
  }

 private:
  /// y <- y0, y' <- f(t, y0).
  void setState(double t, const double* y0) {
    std::copy(y0, y0 + n_, N_VGetArrayPointer(y_.get()));
    cb_.rhs(t, y0, N_VGetArrayPointer(yp_.get()));
  }

  double firstStep() const {
    const double *y = N_VGetArrayPointer(y_.get()), *yp = N_VGetArrayPointer(yp_.get());
    double s = 0;
    for (Index k = 0; k < n_; ++k) {
      const double e = yp[k] / (opt_.atol[k] + opt_.rtol * std::abs(y[k]));
      s += e * e;
    }
    const double norm = std::sqrt(s / double(n_));
    double h = 1e-3;
    if (opt_.max_step > 0) h = std::min(h, opt_.max_step);
    return norm * h > 0.5 ? 0.5 / norm : h;
  }

  /// IDARootInit with the options' roots (0 roots: root finding off).
  void applyRoots() override {
    if (!cb_.roots) return;
    call(IDARootInit(mem_, opt_.num_roots, opt_.num_roots > 0 ? rootC : nullptr), "IDARootInit");
    if (opt_.num_roots > 0 && !opt_.root_directions.empty())
      call(IDASetRootDirection(mem_, opt_.root_directions.data()), "IDASetRootDirection");
  }

  IntegratorStats current() const override {
    IntegratorStats s;
    long nge = 0;
    IDAGetNumSteps(mem_, &s.steps);
    IDAGetNumResEvals(mem_, &s.rhs_evals);
    IDAGetNumJacEvals(mem_, &s.jac_evals);
    IDAGetNumLinSolvSetups(mem_, &s.lin_setups);
    IDAGetNumNonlinSolvIters(mem_, &s.newton_iters);
    IDAGetNumNonlinSolvConvFails(mem_, &s.newton_conv_fails);
    IDAGetNumErrTestFails(mem_, &s.err_test_fails);
    if (opt_.krylov) {
      IDAGetNumLinIters(mem_, &s.linear_iters);
      IDAGetNumLinConvFails(mem_, &s.linear_conv_fails);
      s.jac_evals = kept_.factorizations;
    }
    if (opt_.num_roots > 0) IDAGetNumGEvals(mem_, &nge);
    s.root_evals = nge;
    return s;
  }

  static IdaIntegrator* self(void* p) { return static_cast<IdaIntegrator*>(p); }
  static int resC(double t, N_Vector y, N_Vector yp, N_Vector r, void* p) {
    IdaIntegrator* s = self(p);
    const double t0 = wallClock();
    const int rc = s->guard([&] {
      double* rr = N_VGetArrayPointer(r);
      const double* ypp = N_VGetArrayPointer(yp);
      s->cb_.rhs(t, N_VGetArrayPointer(y), rr);
      for (Index k = 0; k < s->n_; ++k) rr[k] -= ypp[k];
    });
    s->timers_.rhs += wallClock() - t0;
    return rc;
  }
  static int jacC(double t, double cj, N_Vector y, N_Vector, N_Vector, SUNMatrix J, void* p, N_Vector, N_Vector,
                  N_Vector) {
    IdaIntegrator* s = self(p);
    copyPattern(s->pattern_, J);  // SUNMatZero cleared the index arrays
    return s->newtonMatrix(t, y, cj, SUNSparseMatrix_Data(J));
  }
  /// CSC values of the iteration matrix J - c_j I at (t, y) into v (timed; 0 or the guard's -1).
  int newtonMatrix(double t, N_Vector y, double cj, double* v) {
    const double t0 = wallClock();
    const int r = guard([&] {
      cb_.jacobian(t, N_VGetArrayPointer(y), v);
      for (Index c = 0; c < n_; ++c) v[diag_[c]] -= cj;
    });
    timers_.jacobian += wallClock() - t0;
    return r;
  }
  /// krylov: refactor the preconditioner only when it is missing, c_j left [c_f / kKeepRatio, c_f kKeepRatio] or
  /// Newton failed since the last factorisation; otherwise keep it (GMRES absorbs the difference).
  static int psetupC(double t, N_Vector y, N_Vector, N_Vector, double cj, void* p) {
    IdaIntegrator* s = self(p);
    long ncf = 0;
    IDAGetNumNonlinSolvConvFails(s->mem_, &ncf);
    long nli = 0, nni = 0;
    IDAGetNumLinIters(s->mem_, &nli);
    IDAGetNumNonlinSolvIters(s->mem_, &nni);
    const long newton_since = nni - s->nni_at_factor_;
    const bool slow = newton_since >= 3 && double(nli - s->nli_at_factor_) > kSlowKrylovPerNewton * double(newton_since);
    if (s->kept_.fits(cj, ncf, kKeepRatio) && !slow) return 0;
    if (const int r = s->newtonMatrix(t, y, cj, SUNSparseMatrix_Data(s->A_.get())); r != 0) return r;
    if (s->opt_.symmetric_particles > 0)  // the scaling at the state of this factorisation
      if (const int r = s->guard([&] { s->cb_.symmetric_scaling(N_VGetArrayPointer(y), s->symmetric_.blocks.data()); });
          r != 0)
        return r;
    const int flag = SUNLinSolSetup(s->ls_.get(), s->A_.get());
    if (flag != 0) return flag < 0 ? -1 : 1;  // recoverable: IDAS retries with a smaller step
    s->kept_.record(cj, ncf);
    s->nli_at_factor_ = nli;
    s->nni_at_factor_ = nni;
    return 0;
  }
  static int psolveC(double, N_Vector, N_Vector, N_Vector, N_Vector rvec, N_Vector z, double, double, void* p) {
    IdaIntegrator* s = self(p);
    return solveWithFactor(s->ls_.get(), s->A_.get(), z, rvec);
  }
  static int rootC(double t, N_Vector y, N_Vector, double* g, void* p) {
    IdaIntegrator* s = self(p);
    const double t0 = wallClock();
    const int r = s->guard([&] { s->cb_.roots(t, N_VGetArrayPointer(y), g); });
    s->timers_.roots += wallClock() - t0;
    return r;
  }
  static int quadC(double t, N_Vector y, N_Vector, N_Vector q, void* p) {
    IdaIntegrator* s = self(p);
    return s->guard([&] { s->cb_.quadratures(t, N_VGetArrayPointer(y), N_VGetArrayPointer(q)); });
  }
  static void errC(int code, const char* module, const char* fn, char* msg, void* p) {
    if (code < 0) self(p)->last_message_ = std::string(module) + "::" + fn + ": " + msg;
  }

  std::vector<Index> diag_;    // CSC position of the diagonal entry of each column
  std::vector<double> mask_;   // 1 = in the error test
  VectorPtr y_, yp_, q_, atol_, id_;
  void* mem_ = nullptr;
  // krylov: the kept preconditioner (KLU factorisation of A_ = J - c_f I) and the GMRES and Newton iteration
  // counts at it (the slow-GMRES rule)
  KeptPreconditioner kept_;
  long nli_at_factor_ = 0, nni_at_factor_ = 0;
};

}  // namespace

std::unique_ptr<Integrator> makeIdaIntegrator(const SparsePattern& pattern, Integrator::Callbacks cb,
                                              Integrator::Options opt, double t0, const double* y0) {
  return std::make_unique<IdaIntegrator>(pattern, std::move(cb), std::move(opt), t0, y0);
}

}  // namespace ibond
