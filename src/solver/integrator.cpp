// The plumbing shared by the CVODES and IDAS wrappers (see integrator.hpp).
#include "solver/integrator.hpp"

#include <sunlinsol/sunlinsol_spgmr.h>

#include "solver/schur_lu.hpp"

namespace ibond {
namespace {
constexpr int kKrylovDim = 20;  ///< krylov: GMRES Krylov subspace dimension (both packages)
}  // namespace

Integrator::Integrator(const SparsePattern& pattern, Callbacks cb, Options opt)
    : pattern_(pattern), cb_(std::move(cb)), opt_(std::move(opt)), n_(pattern.size()), ctx_(makeContext()) {
  if (Index(opt_.atol.size()) != n_) throw SolverError("integrator: atol has the wrong size");
  if (!opt_.error_controlled.empty() && Index(opt_.error_controlled.size()) != n_)
    throw SolverError("integrator: error_controlled has the wrong size");
}

void Integrator::call(int flag, const char* what) const {
  if (flag >= 0) return;
  if (pending_) {
    auto e = pending_;
    pending_ = nullptr;
    std::rethrow_exception(e);
  }
  // SUNDIALS says only that the linear solver's setup failed; the timed solver says how (lastSetupFailure)
  const std::string lu = lastSetupFailure(ls_.get());
  std::string detail = last_message_;
  if (!lu.empty()) {
    if (!detail.empty() && detail.back() == '.') detail.pop_back();
    detail += (detail.empty() ? "" : "; ") + lu;
  }
  check(flag, what, detail, flag_name_);
}

void Integrator::createLinearSolvers(N_Vector y) {
  A_ = makeSparseMatrix(pattern_, ctx_.get());
  if (opt_.symmetric_particles > 0) {
    if (!opt_.krylov || !cb_.symmetric_scaling)
      throw SolverError("the symmetric preconditioner needs the krylov path and the system's row scaling");
    symmetric_.particles = opt_.symmetric_particles;
    symmetric_.blocks.assign(36 * std::size_t(opt_.symmetric_particles), 0.0);
  }
  ls_ = makeTimedSolver(makeNewtonLu(y, A_.get(), opt_.schur_from, opt_.sparse_lu, ctx_.get(),
                                     opt_.symmetric_particles > 0 ? &symmetric_ : nullptr),
                        &timers_, ctx_.get());
  if (!opt_.krylov) return;
  call(SUNLinSolInitialize(ls_.get()), "SUNLinSolInitialize (KLU preconditioner)");
  gmres_.reset(SUNLinSol_SPGMR(y, SUN_PREC_LEFT, kKrylovDim, ctx_.get()));
  if (!gmres_) throw SolverError("SUNLinSol_SPGMR failed");
}

void Integrator::finishInterval() {
  done_ = stats();
  ++done_.reinits;
}

void Integrator::interpolateWith(DkyFn fn, const char* what, void* mem, double t, double* out, long n) const {
  N_Vector v = N_VMake_Serial(n, out, ctx_.get());
  const int flag = fn(mem, t, 0, v);
  N_VDestroy(v);
  call(flag, what);
}

const std::vector<double>& Integrator::weightedErrorsWith(VectorGetFn errors, VectorGetFn weights, void* mem,
                                                          const std::vector<double>& mask) {
  if (!ele_) ele_ = makeVector(n_, ctx_.get()), ewt_ = makeVector(n_, ctx_.get()), weighted_.resize(n_);
  call(errors(mem, ele_.get()), "GetEstLocalErrors");
  call(weights(mem, ewt_.get()), "GetErrWeights");
  const double *e = N_VGetArrayPointer(ele_.get()), *w = N_VGetArrayPointer(ewt_.get());
  for (long k = 0; k < n_; ++k) weighted_[k] = e[k] * w[k] * (mask.empty() ? 1.0 : mask[k]);
  return weighted_;
}

IntegratorStats& operator+=(IntegratorStats& s, const IntegratorStats& c) {
  s.steps += c.steps, s.rhs_evals += c.rhs_evals, s.jac_evals += c.jac_evals, s.lin_setups += c.lin_setups;
  s.newton_iters += c.newton_iters, s.newton_conv_fails += c.newton_conv_fails, s.linear_iters += c.linear_iters;
  s.err_test_fails += c.err_test_fails, s.root_evals += c.root_evals, s.reinits += c.reinits;
  s.linear_conv_fails += c.linear_conv_fails;
  return s;
}

IntegratorStats Integrator::stats() const {
  IntegratorStats s = done_;
  s += current();  // current() counts no re-initialisations
  return s;
}

}  // namespace ibond
