// The plumbing shared by the CVODES and IDAS wrappers (see integrator.hpp).
#include "solver/integrator.hpp"

namespace ibond {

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
  check(flag, what, last_message_, flag_name_);
}

void Integrator::finishInterval() {
  done_ = stats();
  ++done_.reinits;
}

IntegratorStats Integrator::stats() const {
  IntegratorStats c = current(), s = done_;
  s.steps += c.steps, s.rhs_evals += c.rhs_evals, s.jac_evals += c.jac_evals, s.lin_setups += c.lin_setups;
  s.newton_iters += c.newton_iters, s.newton_conv_fails += c.newton_conv_fails, s.linear_iters += c.linear_iters;
  s.err_test_fails += c.err_test_fails, s.root_evals += c.root_evals;
  return s;
}

}  // namespace ibond
