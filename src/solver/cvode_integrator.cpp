// CVODES wrapper: y' = f(t, y), BDF + Newton + KLU, one internal step per step() (CV_ONE_STEP). See integrator.hpp.
//   iteration matrix   M = I - gamma J,   J = df/dy (the system's analytic Jacobian), gamma = h / l1
//   linear solver      Options::krylov false (klu): KLU factorises M at every CVODES linear setup (gamma changed by
//                      more than dgmax = 30 %, every msbp = 20 steps, a Newton failure);
//                      true (gmres): GMRES (SPGMR) on the exact operator (CVODES' difference-quotient J v),
//                      left-preconditioned by P = I - gamma_f J(y_f) factorised by KLU at an earlier state y_f and
//                      gamma_f, kept while 1/kKeepRatio < gamma / gamma_f < kKeepRatio and Newton has not failed
//                      since. Measured on cases/explicit_comparison.toml (inertial, 936 equations; README "Linear
//                      algebra"): the KLU setups were ~2/3 of the run, one per 3.8 steps.
#include <cvodes/cvodes.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "solver/integrator.hpp"

namespace ibond {
namespace {

/// krylov: the preconditioner is kept while gamma stays within this factor of its gamma_f.
constexpr double kKeepRatio = 10.0;

class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(const SparsePattern& pattern, Callbacks cb, Options opt, double t0, const double* y0)
      : Integrator(pattern, std::move(cb), std::move(opt)) {
    flag_name_ = CVodeGetReturnFlagName;
    if (!opt_.error_controlled.empty())
      for (char c : opt_.error_controlled)
        if (!c) throw SolverError("CVODES integrator: every component must be under error control (use IDAS)");
    y_ = makeVector(n_, ctx_.get());
    std::copy(y0, y0 + n_, N_VGetArrayPointer(y_.get()));
    atol_ = makeVector(n_, ctx_.get());
    std::copy(opt_.atol.begin(), opt_.atol.end(), N_VGetArrayPointer(atol_.get()));
    mem_ = CVodeCreate(CV_BDF, ctx_.get());
    if (!mem_) throw SolverError("CVodeCreate failed");
    call(CVodeSetErrHandlerFn(mem_, errC, this), "CVodeSetErrHandlerFn");
    call(CVodeInit(mem_, rhsC, t0, y_.get()), "CVodeInit");
    call(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    call(CVodeSVtolerances(mem_, opt_.rtol, atol_.get()), "CVodeSVtolerances");
    call(CVodeSetMaxOrd(mem_, opt_.max_order), "CVodeSetMaxOrd");
    call(CVodeSetMaxNumSteps(mem_, opt_.max_steps), "CVodeSetMaxNumSteps");
    if (opt_.max_step > 0) call(CVodeSetMaxStep(mem_, opt_.max_step), "CVodeSetMaxStep");
    createLinearSolvers(y_.get());
    if (opt_.krylov) {
      diag_ = pattern_.diagonalSlots();
      call(CVodeSetLinearSolver(mem_, gmres_.get(), nullptr), "CVodeSetLinearSolver (SPGMR)");
      call(CVodeSetPreconditioner(mem_, psetupC, psolveC), "CVodeSetPreconditioner");
    } else {
      call(CVodeSetLinearSolver(mem_, ls_.get(), A_.get()), "CVodeSetLinearSolver");
      call(CVodeSetJacFn(mem_, jacC), "CVodeSetJacFn");
    }
    if (opt_.max_newton_iterations > 0)
      call(CVodeSetMaxNonlinIters(mem_, opt_.max_newton_iterations), "CVodeSetMaxNonlinIters");
    applyRoots();
    if (opt_.num_quadratures > 0 && cb_.quadratures) {
      q_ = makeVector(opt_.num_quadratures, ctx_.get());
      call(CVodeQuadInit(mem_, quadC, q_.get()), "CVodeQuadInit");
      call(CVodeQuadSStolerances(mem_, opt_.quadrature_rtol, opt_.quadrature_atol), "CVodeQuadSStolerances");
      call(CVodeSetQuadErrCon(mem_, SUNTRUE), "CVodeSetQuadErrCon");
    }
  }
  ~CvodeIntegrator() override {
    if (mem_) CVodeFree(&mem_);
  }

  Status step(double& t, double* y) override {
    double tret = 0;
    const int flag = CVode(mem_, t + 1.0, y_.get(), &tret, CV_ONE_STEP);  // tout only gives the direction
    if (flag != CV_CONV_FAILURE) call(flag, "CVode");
    t = tret;
    const double* src = N_VGetArrayPointer(y_.get());
    std::copy(src, src + n_, y);
    if (flag == CV_CONV_FAILURE) return Status::ConvergenceFailure;
    if (flag == CV_ROOT_RETURN) return Status::Root;
    if (flag == CV_TSTOP_RETURN) return Status::StopTime;
    return Status::Step;
  }

  void setStopTime(double tstop) override { call(CVodeSetStopTime(mem_, tstop), "CVodeSetStopTime"); }

  void reinit(double t, const double* y, const double* q, double h0) override {
    finishInterval();
    // CVodeReInit zeroes CVODES' counters: the per-interval counters here start again with them. The kept
    // preconditioner stays (the pattern never changes); a topology change shows up as a Newton failure.
    kept_.restartCounters();
    std::copy(y, y + n_, N_VGetArrayPointer(y_.get()));
    call(CVodeReInit(mem_, t, y_.get()), "CVodeReInit");
    if (q_) {
      std::copy(q, q + opt_.num_quadratures, N_VGetArrayPointer(q_.get()));
      call(CVodeQuadReInit(mem_, q_.get()), "CVodeQuadReInit");
    }
    call(CVodeSetInitStep(mem_, h0), "CVodeSetInitStep");
  }

  void interpolate(double t, double* y) const override {
    interpolateWith(CVodeGetDky, "CVodeGetDky", mem_, t, y, n_);
  }

  void interpolateQuadratures(double t, double* q) const override {
    if (q_) interpolateWith(CVodeGetQuadDky, "CVodeGetQuadDky", mem_, t, q, opt_.num_quadratures);
  }

  std::vector<int> rootsFound() const override {
    std::vector<int> r(opt_.num_roots, 0);
    if (opt_.num_roots > 0) call(CVodeGetRootInfo(mem_, r.data()), "CVodeGetRootInfo");
    return r;
  }

  double lastStep() const override {
    double h = 0;
    CVodeGetLastStep(mem_, &h);
    return h;
  }

  const std::vector<double>& weightedLocalErrors() override {
    return weightedErrorsWith(CVodeGetEstLocalErrors, CVodeGetErrWeights, mem_, {});
  }

 private:
  /// CVodeRootInit with the options' roots (0 roots: root finding off).
  void applyRoots() override {
    if (!cb_.roots) return;
    call(CVodeRootInit(mem_, opt_.num_roots, opt_.num_roots > 0 ? rootC : nullptr), "CVodeRootInit");
    if (opt_.num_roots > 0 && !opt_.root_directions.empty())
      call(CVodeSetRootDirection(mem_, opt_.root_directions.data()), "CVodeSetRootDirection");
  }

  IntegratorStats current() const override {
    IntegratorStats s;
    long nge = 0;
    CVodeGetNumSteps(mem_, &s.steps);
    CVodeGetNumRhsEvals(mem_, &s.rhs_evals);
    CVodeGetNumJacEvals(mem_, &s.jac_evals);
    CVodeGetNumLinSolvSetups(mem_, &s.lin_setups);
    CVodeGetNumNonlinSolvIters(mem_, &s.newton_iters);
    CVodeGetNumNonlinSolvConvFails(mem_, &s.newton_conv_fails);
    CVodeGetNumErrTestFails(mem_, &s.err_test_fails);
    if (opt_.krylov) {
      CVodeGetNumLinIters(mem_, &s.linear_iters);
      CVodeGetNumLinConvFails(mem_, &s.linear_conv_fails);
      s.jac_evals = kept_.factorizations;
    }
    if (opt_.num_roots > 0) CVodeGetNumGEvals(mem_, &nge);
    s.root_evals = nge;
    return s;
  }

  static CvodeIntegrator* self(void* p) { return static_cast<CvodeIntegrator*>(p); }
  static int rhsC(double t, N_Vector y, N_Vector yd, void* p) {
    CvodeIntegrator* s = self(p);
    const double t0 = wallClock();
    const int r = s->guard([&] { s->cb_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yd)); });
    s->timers_.rhs += wallClock() - t0;
    return r;
  }
  static int jacC(double t, N_Vector y, N_Vector, SUNMatrix J, void* p, N_Vector, N_Vector, N_Vector) {
    CvodeIntegrator* s = self(p);
    const double t0 = wallClock();
    const int r = s->guard([&] {
      copyPattern(s->pattern_, J);  // SUNMatZero cleared the index arrays
      s->cb_.jacobian(t, N_VGetArrayPointer(y), SUNSparseMatrix_Data(J));
    });
    s->timers_.jacobian += wallClock() - t0;
    return r;
  }
  /// krylov: refactor the preconditioner only when it is missing, gamma left [gamma_f / kKeepRatio, gamma_f
  /// kKeepRatio] or Newton failed since the last factorisation; otherwise keep it (GMRES absorbs the difference).
  /// CVODES' own advice (jok: its Jacobian-age and gamma-change rules for a stored matrix) is not used.
  static int psetupC(double t, N_Vector y, N_Vector, booleantype, booleantype* jcur, double gamma, void* p) {
    CvodeIntegrator* s = self(p);
    long ncf = 0;
    CVodeGetNumNonlinSolvConvFails(s->mem_, &ncf);
    *jcur = SUNFALSE;
    if (s->kept_.fits(gamma, ncf, kKeepRatio)) return 0;
    const double t0 = wallClock();
    const int r = s->guard([&] {
      double* v = SUNSparseMatrix_Data(s->A_.get());
      s->cb_.jacobian(t, N_VGetArrayPointer(y), v);
      for (Index k = 0; k < s->pattern_.nnz(); ++k) v[k] *= -gamma;
      for (Index c = 0; c < s->n_; ++c) v[s->diag_[c]] += 1.0;
    });
    s->timers_.jacobian += wallClock() - t0;
    if (r != 0) return r;
    const int flag = SUNLinSolSetup(s->ls_.get(), s->A_.get());
    if (flag != 0) return flag < 0 ? -1 : 1;  // recoverable: CVODES retries with a smaller step
    s->kept_.record(gamma, ncf);
    *jcur = SUNTRUE;
    return 0;
  }
  static int psolveC(double, N_Vector, N_Vector, N_Vector r, N_Vector z, double, double, int, void* p) {
    CvodeIntegrator* s = self(p);
    return solveWithFactor(s->ls_.get(), s->A_.get(), z, r);
  }
  static int rootC(double t, N_Vector y, double* g, void* p) {
    CvodeIntegrator* s = self(p);
    const double t0 = wallClock();
    const int r = s->guard([&] { s->cb_.roots(t, N_VGetArrayPointer(y), g); });
    s->timers_.roots += wallClock() - t0;
    return r;
  }
  static int quadC(double t, N_Vector y, N_Vector q, void* p) {
    CvodeIntegrator* s = self(p);
    return s->guard([&] { s->cb_.quadratures(t, N_VGetArrayPointer(y), N_VGetArrayPointer(q)); });
  }
  static void errC(int code, const char* module, const char* fn, char* msg, void* p) {
    if (code < 0) self(p)->last_message_ = std::string(module) + "::" + fn + ": " + msg;
  }

  VectorPtr y_, q_, atol_;
  void* mem_ = nullptr;
  // krylov: the kept preconditioner (KLU factorisation of A_ = I - gamma_f J)
  std::vector<Index> diag_;  // CSC position of the diagonal entry of each column
  KeptPreconditioner kept_;
};

}  // namespace

std::unique_ptr<Integrator> makeCvodeIntegrator(const SparsePattern& pattern, Integrator::Callbacks cb,
                                                Integrator::Options opt, double t0, const double* y0) {
  return std::make_unique<CvodeIntegrator>(pattern, std::move(cb), std::move(opt), t0, y0);
}

}  // namespace ibond
