// CVODES wrapper (see integrator.hpp).
#include "solver/integrator.hpp"

#include <cvodes/cvodes.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <chrono>

namespace ibond {
namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
Integrator* self(void* p) { return static_cast<Integrator*>(p); }
}  // namespace

Integrator::Integrator(const SparsePattern& pattern, Callbacks cb, Options opt, double t0, const double* y0)
    : pattern_(pattern), cb_(std::move(cb)), opt_(std::move(opt)), n_(pattern.size()), ctx_(makeContext()) {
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
  A_ = makeSparseMatrix(pattern_, ctx_.get());
  ls_ = makeTimedSolver(makeKlu(y_.get(), A_.get(), opt_.klu_ordering, ctx_.get()), &timers_, ctx_.get());
  call(CVodeSetLinearSolver(mem_, ls_.get(), A_.get()), "CVodeSetLinearSolver");
  call(CVodeSetJacFn(mem_, jacC), "CVodeSetJacFn");
  if (opt_.num_roots > 0 && cb_.roots) {
    call(CVodeRootInit(mem_, opt_.num_roots, rootC), "CVodeRootInit");
    if (!opt_.root_directions.empty()) call(CVodeSetRootDirection(mem_, opt_.root_directions.data()), "CVodeSetRootDirection");
  }
  if (opt_.num_quadratures > 0 && cb_.quadratures) {
    q_ = makeVector(opt_.num_quadratures, ctx_.get());
    call(CVodeQuadInit(mem_, quadC, q_.get()), "CVodeQuadInit");
    call(CVodeQuadSStolerances(mem_, opt_.quadrature_rtol, opt_.quadrature_atol), "CVodeQuadSStolerances");
    call(CVodeSetQuadErrCon(mem_, SUNTRUE), "CVodeSetQuadErrCon");
  }
}

Integrator::~Integrator() {
  if (mem_) CVodeFree(&mem_);
}

void Integrator::call(int flag, const char* what) {
  if (flag < 0) {
    if (pending_) {
      auto e = pending_;
      pending_ = nullptr;
      std::rethrow_exception(e);
    }
    check(flag, what, last_message_);
  }
}

template <class F>
int Integrator::guard(F&& f) {
  try {
    f();
    return 0;
  } catch (...) {
    pending_ = std::current_exception();
    return -1;
  }
}

int Integrator::rhsC(double t, N_Vector y, N_Vector yd, void* p) {
  Integrator* s = self(p);
  const double t0 = now();
  const int r = s->guard([&] { s->cb_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yd)); });
  s->timers_.rhs += now() - t0;
  return r;
}

int Integrator::jacC(double t, N_Vector y, N_Vector, SUNMatrix J, void* p, N_Vector, N_Vector, N_Vector) {
  Integrator* s = self(p);
  const double t0 = now();
  const int r = s->guard([&] {
    copyPattern(s->pattern_, J);  // SUNMatZero cleared the index arrays
    s->cb_.jacobian(t, N_VGetArrayPointer(y), SUNSparseMatrix_Data(J));
  });
  s->timers_.jacobian += now() - t0;
  return r;
}

int Integrator::rootC(double t, N_Vector y, double* g, void* p) {
  Integrator* s = self(p);
  const double t0 = now();
  const int r = s->guard([&] { s->cb_.roots(t, N_VGetArrayPointer(y), g); });
  s->timers_.roots += now() - t0;
  return r;
}

int Integrator::quadC(double t, N_Vector y, N_Vector q, void* p) {
  Integrator* s = self(p);
  return s->guard([&] { s->cb_.quadratures(t, N_VGetArrayPointer(y), N_VGetArrayPointer(q)); });
}

void Integrator::errC(int code, const char* module, const char* fn, char* msg, void* p) {
  if (code < 0) self(p)->last_message_ = std::string(module) + "::" + fn + ": " + msg;
}

Integrator::Status Integrator::step(double& t, double* y) {
  double tret = 0;
  const int flag = CVode(mem_, t + 1.0, y_.get(), &tret, CV_ONE_STEP);  // tout unused beyond direction in ONE_STEP
  call(flag, "CVode");
  t = tret;
  const double* src = N_VGetArrayPointer(y_.get());
  std::copy(src, src + n_, y);
  if (flag == CV_ROOT_RETURN) return Status::Root;
  if (flag == CV_TSTOP_RETURN) return Status::StopTime;
  return Status::Step;
}

void Integrator::setStopTime(double tstop) { call(CVodeSetStopTime(mem_, tstop), "CVodeSetStopTime"); }

IntegratorStats Integrator::current() const {
  IntegratorStats s;
  long nje = 0, nge = 0;
  CVodeGetNumSteps(mem_, &s.steps);
  CVodeGetNumRhsEvals(mem_, &s.rhs_evals);
  CVodeGetNumJacEvals(mem_, &nje);
  s.jac_evals = nje;
  CVodeGetNumLinSolvSetups(mem_, &s.lin_setups);
  CVodeGetNumNonlinSolvIters(mem_, &s.newton_iters);
  CVodeGetNumNonlinSolvConvFails(mem_, &s.newton_conv_fails);
  CVodeGetNumErrTestFails(mem_, &s.err_test_fails);
  if (opt_.num_roots > 0) CVodeGetNumGEvals(mem_, &nge);
  s.root_evals = nge;
  return s;
}

IntegratorStats Integrator::stats() const {
  IntegratorStats c = current(), s = done_;
  s.steps += c.steps, s.rhs_evals += c.rhs_evals, s.jac_evals += c.jac_evals, s.lin_setups += c.lin_setups;
  s.newton_iters += c.newton_iters, s.newton_conv_fails += c.newton_conv_fails;
  s.err_test_fails += c.err_test_fails, s.root_evals += c.root_evals;
  return s;
}

void Integrator::reinit(double t, const double* y, const double* q, double h0) {
  done_ = stats();
  ++done_.reinits;
  std::copy(y, y + n_, N_VGetArrayPointer(y_.get()));
  call(CVodeReInit(mem_, t, y_.get()), "CVodeReInit");
  if (q_) {
    std::copy(q, q + opt_.num_quadratures, N_VGetArrayPointer(q_.get()));
    call(CVodeQuadReInit(mem_, q_.get()), "CVodeQuadReInit");
  }
  call(CVodeSetInitStep(mem_, h0), "CVodeSetInitStep");
}

void Integrator::interpolate(double t, double* y) const {
  N_Vector v = N_VMake_Serial(n_, y, ctx_.get());
  const int flag = CVodeGetDky(mem_, t, 0, v);
  N_VDestroy(v);
  check(flag, "CVodeGetDky", last_message_);
}

void Integrator::interpolateQuadratures(double t, double* q) const {
  if (!q_) return;
  N_Vector v = N_VMake_Serial(opt_.num_quadratures, q, ctx_.get());
  const int flag = CVodeGetQuadDky(mem_, t, 0, v);
  N_VDestroy(v);
  check(flag, "CVodeGetQuadDky", last_message_);
}

std::vector<int> Integrator::rootsFound() const {
  std::vector<int> r(opt_.num_roots, 0);
  if (opt_.num_roots > 0) check(CVodeGetRootInfo(mem_, r.data()), "CVodeGetRootInfo");
  return r;
}

const std::vector<double>& Integrator::weightedLocalErrors() {
  if (!ele_) ele_ = makeVector(n_, ctx_.get()), ewt_ = makeVector(n_, ctx_.get()), weighted_.resize(n_);
  check(CVodeGetEstLocalErrors(mem_, ele_.get()), "CVodeGetEstLocalErrors", last_message_);
  check(CVodeGetErrWeights(mem_, ewt_.get()), "CVodeGetErrWeights", last_message_);
  const double *e = N_VGetArrayPointer(ele_.get()), *w = N_VGetArrayPointer(ewt_.get());
  for (long k = 0; k < n_; ++k) weighted_[k] = e[k] * w[k];
  return weighted_;
}

double Integrator::lastStep() const {
  double h = 0;
  CVodeGetLastStep(mem_, &h);
  return h;
}

}  // namespace ibond
