// Newton systems through the Schur complement of the internal variables (see schur_lu.hpp). The ops are C
// callbacks: they neither allocate nor throw (every workspace is made by makeSchurLu), and pass the inner sparse
// LU's flags on.
#include "solver/schur_lu.hpp"

#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace ibond {
namespace {

struct Schur {
  Index n = 0, ns = 0, nnz = 0;  // M's size and entries
  std::vector<Index> w_slot;     // per internal variable k: the slot of W_kk in M (the trailing block is diagonal)
  std::vector<Index> s_from;     // per entry of S: its slot in M (the A block), or -1 for a product-only entry
  // B by columns and C by rows, compact (gathered at every setup): the solve streams through them, and so does
  // the forming of S, which visits C by columns through c_by_col
  std::vector<Index> b_ptr, c_ptr;          // per internal variable k: its entries [ptr[k], ptr[k + 1])
  std::vector<std::int32_t> b_row, c_col;   // row of B(:, k) / column of C(k, :) (< ns)
  std::vector<Index> b_slot, c_slot;        // their slots in M
  std::vector<double> b_val, c_val;
  std::vector<Index> c_col_ptr;             // per column c < ns: its entries of C [ptr[c], ptr[c + 1]) in c_by_col
  std::vector<Index> c_by_col;              // ... each an index into c_val, in the order of their rows k
  std::vector<std::int32_t> c_row;          // ... and its row k
  std::vector<Index> pos;        // per row < ns: the entry of S in the column being formed (setup workspace)
  std::vector<double> winv;      // 1 / W_kk at the last setup (the solve uses B, C and W of that setup)
  std::vector<double> rhs;       // solve workspace (length n)
  MatrixPtr S;
  VectorPtr xs, bs;
  LinSolPtr lu;
};
Schur* content(SUNLinearSolver L) { return static_cast<Schur*>(L->content); }

int sInit(SUNLinearSolver L) { return SUNLinSolInitialize(content(L)->lu.get()); }

int sSetup(SUNLinearSolver L, SUNMatrix M) {
  Schur& s = *content(L);
  if (SUNSparseMatrix_NNZ(M) < s.nnz || SUNSparseMatrix_Columns(M) != s.n) return SUNLS_ILL_INPUT;
  const double* mv = SUNSparseMatrix_Data(M);
  const Index nw = s.n - s.ns;
  for (std::size_t e = 0; e < s.b_slot.size(); ++e) s.b_val[e] = mv[s.b_slot[e]];
  for (std::size_t e = 0; e < s.c_slot.size(); ++e) s.c_val[e] = mv[s.c_slot[e]];
  for (Index k = 0; k < nw; ++k) {
    const double w = mv[s.w_slot[k]];
    if (w == 0.0) return SUNLS_LUFACT_FAIL;  // recoverable, as a zero pivot of the LU
    s.winv[k] = 1.0 / w;
  }
  const sunindextype* scp = SUNSparseMatrix_IndexPointers(s.S.get());
  const sunindextype* sri = SUNSparseMatrix_IndexValues(s.S.get());
  double* sv = SUNSparseMatrix_Data(s.S.get());
  for (Index c = 0; c < s.ns; ++c) {  // column c of S = A(:, c) - sum_k B(:, k) C(k, c) / W_kk
    for (Index e = scp[c]; e < scp[c + 1]; ++e) {
      sv[e] = s.s_from[e] >= 0 ? mv[s.s_from[e]] : 0.0;
      s.pos[sri[e]] = e;
    }
    for (Index q = s.c_col_ptr[c]; q < s.c_col_ptr[c + 1]; ++q) {
      const Index k = s.c_row[q];
      const double f = s.c_val[s.c_by_col[q]] * s.winv[k];
      for (Index e = s.b_ptr[k]; e < s.b_ptr[k + 1]; ++e) sv[s.pos[s.b_row[e]]] -= s.b_val[e] * f;
    }
  }
  return SUNLinSolSetup(s.lu.get(), s.S.get());
}

int sSolve(SUNLinearSolver L, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  Schur& s = *content(L);
  const Index nw = s.n - s.ns;
  const double* bb = N_VGetArrayPointer(b);
  std::copy(bb, bb + s.n, s.rhs.begin());  // x and b may be the same vector
  double* bs = N_VGetArrayPointer(s.bs.get());
  std::copy(s.rhs.begin(), s.rhs.begin() + s.ns, bs);
  for (Index k = 0; k < nw; ++k) {  // b_f - B W^-1 b_w
    const double g = s.rhs[s.ns + k] * s.winv[k];
    for (Index e = s.b_ptr[k]; e < s.b_ptr[k + 1]; ++e) bs[s.b_row[e]] -= s.b_val[e] * g;
  }
  if (const int r = SUNLinSolSolve(s.lu.get(), s.S.get(), s.xs.get(), s.bs.get(), 0.0); r != 0) return r;
  const double* xf = N_VGetArrayPointer(s.xs.get());
  double* xx = N_VGetArrayPointer(x);
  std::copy(xf, xf + s.ns, xx);
  for (Index k = 0; k < nw; ++k) {  // W^-1 (b_w - C x_f)
    double a = s.rhs[s.ns + k];
    for (Index e = s.c_ptr[k]; e < s.c_ptr[k + 1]; ++e) a -= s.c_val[e] * xf[s.c_col[e]];
    xx[s.ns + k] = a * s.winv[k];
  }
  return SUNLS_SUCCESS;
}

sunindextype sLastFlag(SUNLinearSolver L) { return SUNLinSolLastFlag(content(L)->lu.get()); }

}  // namespace

bool schurApplies(const SparsePattern& p, Index ns) {
  if (ns <= 0 || ns >= p.size()) return false;
  const auto& cp = p.colPtr();
  const auto& ri = p.rowIdx();
  for (Index c = ns; c < p.size(); ++c)
    for (Index k = cp[c]; k < cp[c + 1]; ++k)
      if (ri[k] >= ns && ri[k] != c) return false;
  return true;
}

LinSolPtr makeSchurLu(SUNMatrix A, Index ns, const SparseLu& lu, SUNContext ctx, const SymmetricScaling* symmetric) {
  if (SUNMatGetID(A) != SUNMATRIX_SPARSE || SUNSparseMatrix_SparseType(A) != CSC_MAT)
    throw SolverError("the Schur-reduced LU needs a CSC SUNSparseMatrix");
  auto s = std::make_unique<Schur>();
  s->n = SUNSparseMatrix_Columns(A);
  s->ns = ns;
  if (s->n > std::numeric_limits<std::int32_t>::max()) throw SolverError("the Schur-reduced LU: system too large");
  const sunindextype* acp = SUNSparseMatrix_IndexPointers(A);
  const sunindextype* ari = SUNSparseMatrix_IndexValues(A);
  s->nnz = acp[s->n];
  const SparsePattern mp(s->n, {acp, acp + s->n + 1}, {ari, ari + s->nnz});  // for the construction only
  if (!schurApplies(mp, ns)) throw SolverError("the Schur-reduced LU needs a diagonal internal-variable block");
  const Index nw = s->n - ns;
  const auto& cp = mp.colPtr();
  const auto& ri = mp.rowIdx();
  // B by columns (rows sorted: those of B first, then W_kk, present as the pattern's diagonal)
  s->w_slot.resize(nw);
  s->b_ptr.assign(nw + 1, 0);
  for (Index k = 0; k < nw; ++k) {
    Index p = cp[ns + k];
    for (; p < cp[ns + k + 1] && ri[p] < ns; ++p) s->b_row.push_back(static_cast<std::int32_t>(ri[p])), s->b_slot.push_back(p);
    if (p == cp[ns + k + 1] || ri[p] != ns + k) throw SolverError("the Schur-reduced LU needs every W_kk entry");
    s->w_slot[k] = p;
    s->b_ptr[k + 1] = static_cast<Index>(s->b_slot.size());
  }
  // C: per column c < ns its entries after those of A (rows >= ns), counted per row k, then placed by rows
  std::vector<Index> c_first(ns);
  s->c_ptr.assign(nw + 1, 0);
  for (Index c = 0; c < ns; ++c) {
    Index q = cp[c];
    while (q < cp[c + 1] && ri[q] < ns) ++q;
    c_first[c] = q;
    for (; q < cp[c + 1]; ++q) ++s->c_ptr[ri[q] - ns + 1];
  }
  for (Index k = 0; k < nw; ++k) s->c_ptr[k + 1] += s->c_ptr[k];
  s->c_col.resize(s->c_ptr[nw]);
  s->c_slot.resize(s->c_ptr[nw]);
  s->c_col_ptr.assign(ns + 1, 0);
  std::vector<Index> next(s->c_ptr.begin(), s->c_ptr.end() - 1);
  for (Index c = 0; c < ns; ++c) {
    for (Index q = c_first[c]; q < cp[c + 1]; ++q) {
      const Index k = ri[q] - ns, e = next[k]++;
      s->c_col[e] = static_cast<std::int32_t>(c), s->c_slot[e] = q;
      s->c_by_col.push_back(e), s->c_row.push_back(static_cast<std::int32_t>(k));
    }
    s->c_col_ptr[c + 1] = static_cast<Index>(s->c_by_col.size());
  }
  // The pattern of S: A's block and every product entry (r, c) of B(:, k) C(k, c) (in A's already for a bond).
  std::vector<Index> scp(ns + 1, 0), sri, mark(ns, -1);
  for (Index c = 0; c < ns; ++c) {
    const std::size_t first = sri.size();
    for (Index q = cp[c]; q < c_first[c]; ++q) mark[ri[q]] = c, sri.push_back(ri[q]), s->s_from.push_back(q);
    for (Index q = s->c_col_ptr[c]; q < s->c_col_ptr[c + 1]; ++q) {
      const Index k = s->c_row[q];
      for (Index e = s->b_ptr[k]; e < s->b_ptr[k + 1]; ++e)
        if (const Index r = s->b_row[e]; mark[r] != c) mark[r] = c, sri.push_back(r), s->s_from.push_back(-1);
    }
    // rows sorted within the column (the sparse LUs expect it), s_from permuted alike
    std::vector<std::pair<Index, Index>> col;
    for (std::size_t e = first; e < sri.size(); ++e) col.emplace_back(sri[e], s->s_from[e]);
    std::sort(col.begin(), col.end());
    for (std::size_t e = first; e < sri.size(); ++e) {
      sri[e] = col[e - first].first;
      s->s_from[e] = col[e - first].second;
    }
    scp[c + 1] = static_cast<Index>(sri.size());
  }
  s->S = makeSparseMatrix(SparsePattern(ns, std::move(scp), std::move(sri)), ctx);
  s->xs = makeVector(ns, ctx);
  s->bs = makeVector(ns, ctx);
  s->lu = symmetric ? makeSymmetricPreconditioner(s->S.get(), symmetric, lu, ctx)
                    : makeSparseLu(s->xs.get(), s->S.get(), lu, ctx);
  s->pos.assign(ns, 0);
  s->winv.assign(nw, 0.0);
  s->rhs.assign(s->n, 0.0);
  s->b_val.assign(s->b_slot.size(), 0.0);
  s->c_val.assign(s->c_slot.size(), 0.0);
  return makeCustomSolver(std::move(s),
                          {.initialize = sInit, .setup = sSetup, .solve = sSolve, .lastflag = sLastFlag},
                          ctx, "Schur-reduced LU");
}

LinSolPtr makeNewtonLu(N_Vector y, SUNMatrix A, Index schur_from, const SparseLu& lu, SUNContext ctx,
                       const SymmetricScaling* symmetric) {
  if (symmetric && schur_from <= 0) throw SolverError("the symmetric preconditioner needs the Schur reduction");
  return schur_from > 0 ? makeSchurLu(A, schur_from, lu, ctx, symmetric) : makeSparseLu(y, A, lu, ctx);
}

SUNLinearSolver schurInnerSolver(SUNLinearSolver L) {
  return L && L->ops && L->ops->setup == sSetup ? content(L)->lu.get() : nullptr;
}

SUNMatrix schurReducedMatrix(SUNLinearSolver L) {
  return L && L->ops && L->ops->setup == sSetup ? content(L)->S.get() : nullptr;
}

}  // namespace ibond
