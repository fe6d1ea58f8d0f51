// Principal sub-system of the event relaxation on an active set of components (see local_block.hpp).
#include "solver/local_block.hpp"

#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>

namespace ibond {

std::vector<Index> dilateComponents(const SparsePattern& p, Index ns, const std::vector<Index>& seeds, int layers) {
  std::vector<char> in(ns, 0);
  std::vector<Index> front;
  for (Index k : seeds)
    if (k < ns && !in[k]) in[k] = 1, front.push_back(k);
  const auto& cp = p.colPtr();
  const auto& ri = p.rowIdx();
  for (int layer = 0; layer < layers && !front.empty(); ++layer) {
    std::vector<Index> next;
    for (Index c : front)
      for (Index k = cp[c]; k < cp[c + 1]; ++k)
        if (const Index r = ri[k]; r < ns && !in[r]) in[r] = 1, next.push_back(r);
    front = std::move(next);
  }
  std::vector<Index> out;
  for (Index k = 0; k < ns; ++k)
    if (in[k]) out.push_back(k);
  return out;
}

LocalBlock::LocalBlock(const SparsePattern& p, std::vector<Index> comps, SUNContext ctx, Timers* timers)
    : n_(p.size()), comps_(std::move(comps)) {
  const Index m = static_cast<Index>(comps_.size());
  const SparsePattern sub = p.principal(comps_, slots_);
  for (Index a = 0; a < m; ++a)
    for (Index e = sub.colPtr()[a]; e < sub.colPtr()[a + 1]; ++e) diag_.push_back(sub.rowIdx()[e] == a);
  x_ = makeVector(m, ctx);
  b_ = makeVector(m, ctx);
  A_ = makeSparseMatrix(sub, ctx);
  // A few hundred to a few thousand equations: KLU with AMD (README "Linear algebra": the fastest there).
  ls_ = makeTimedSolver(makeKlu(x_.get(), A_.get(), "amd", ctx), timers, ctx);
  check(SUNLinSolInitialize(ls_.get()), "SUNLinSolInitialize (local relaxation)");
}

void LocalBlock::factor(const double* jac, double dtau) {
  double* a = SUNSparseMatrix_Data(A_.get());
  for (std::size_t e = 0; e < slots_.size(); ++e) a[e] = -dtau * jac[slots_[e]] + (diag_[e] ? 1.0 : 0.0);
  check(SUNLinSolSetup(ls_.get(), A_.get()), "SUNLinSolSetup (local relaxation factorisation)");
  dtau_ = dtau;
}

void LocalBlock::solve(double* x) {
  double* b = N_VGetArrayPointer(b_.get());
  for (std::size_t a = 0; a < comps_.size(); ++a) b[a] = x[comps_[a]];
  check(SUNLinSolSolve(ls_.get(), A_.get(), x_.get(), b_.get(), 0.0), "SUNLinSolSolve (local relaxation)");
  const double* r = N_VGetArrayPointer(x_.get());
  Index next = 0;  // zero the inactive components, write the active ones
  for (std::size_t a = 0; a < comps_.size(); ++a) {
    std::fill(x + next, x + comps_[a], 0.0);
    x[comps_[a]] = r[a];
    next = comps_[a] + 1;
  }
  std::fill(x + next, x + n_, 0.0);
}

}  // namespace ibond
