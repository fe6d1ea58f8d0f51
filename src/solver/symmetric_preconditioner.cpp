// The symmetrised Cholesky preconditioner of the quasi-static Newton systems (see symmetric_preconditioner.hpp).
// The ops are C callbacks and do not throw; CHOLMOD allocates the factor at the first setup (its analysis) and the
// solve's workspace at the first solve, and reuses both.
#include "solver/symmetric_preconditioner.hpp"

#include <cholmod.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <utility>

namespace ibond {
namespace {

struct Symmetric {
  Index n = 0;
  const SymmetricScaling* scaling = nullptr;
  std::vector<double> L;  // the scaling copied at the last setup (the solve applies the same one)
  // L S on its pattern, by segments: in column j, each particle block p that S touches is one segment g, the S
  // entries [seg_ptr[g], seg_ptr[g + 1]) (p's rows, sorted), and gives the six L S entries 6 g + a (rows 6 p + a, a
  // = 0..5). The segments tile S's entries in order; s_k holds each entry's row within its block. About 10 bytes
  // per L S entry (its value included); an index per source entry, as before, took ~100 (531 MB at N = 10^4).
  std::vector<Index> seg_ptr;           // per segment, and its end: nseg + 1
  std::vector<std::int32_t> seg_block;  // its particle block p
  std::vector<std::uint8_t> s_k;        // per S entry: its row % 6
  std::vector<double> ls;               // 6 nseg values
  // A = -(L S + (L S)^T) / 2, upper triangle, CHOLMOD's CSC: per entry the L S entries (i, j) and (j, i) (-1: none)
  std::vector<Index> a_ij, a_ji;
  cholmod_common c;
  cholmod_sparse* A = nullptr;
  cholmod_factor* R = nullptr;
  cholmod_dense *B = nullptr, *X = nullptr, *Y = nullptr, *E = nullptr;
  LinSolPtr lu;         // the fallback
  bool use_lu = false;  // the last setup fell back
  long fallbacks = 0;
  long factor_nnz = -1;  // nnz(R) of the last setup; -1 when it fell back (or before the first)
  Symmetric() { cholmod_l_start(&c); }
  ~Symmetric() {
    cholmod_l_free_dense(&B, &c), cholmod_l_free_dense(&X, &c), cholmod_l_free_dense(&Y, &c);
    cholmod_l_free_dense(&E, &c);
    cholmod_l_free_factor(&R, &c);
    cholmod_l_free_sparse(&A, &c);
    cholmod_l_finish(&c);
  }
};
Symmetric* content(SUNLinearSolver S) { return static_cast<Symmetric*>(S->content); }

int yInit(SUNLinearSolver S) { return SUNLinSolInitialize(content(S)->lu.get()); }

int ySetup(SUNLinearSolver S, SUNMatrix M) {
  Symmetric& s = *content(S);
  if (SUNSparseMatrix_Columns(M) != s.n) return SUNLS_ILL_INPUT;
  const double* sv = SUNSparseMatrix_Data(M);
  s.L = s.scaling->blocks;
  const Index nseg = Index(s.seg_block.size());
  for (Index g = 0; g < nseg; ++g) {  // (L S)_ij = sum_k L_p(i, k) S_kj over the rows k of i's block p
    const double* Lp = s.L.data() + 36 * Index(s.seg_block[g]);
    for (int a = 0; a < 6; ++a) {
      double v = 0;
      for (Index q = s.seg_ptr[g]; q < s.seg_ptr[g + 1]; ++q) v += Lp[6 * a + s.s_k[q]] * sv[q];
      s.ls[6 * g + a] = v;
    }
  }
  double* ax = static_cast<double*>(s.A->x);
  for (std::size_t e = 0; e < s.a_ij.size(); ++e)
    ax[e] = -0.5 * ((s.a_ij[e] >= 0 ? s.ls[s.a_ij[e]] : 0.0) + (s.a_ji[e] >= 0 ? s.ls[s.a_ji[e]] : 0.0));
  if (!s.R) {
    s.R = cholmod_l_analyze(s.A, &s.c);
    if (!s.R) return SUNLS_PSET_FAIL_UNREC;
  }
  const int ok = cholmod_l_factorize(s.A, s.R, &s.c);
  s.use_lu = !ok || s.c.status != CHOLMOD_OK || s.R->minor < std::size_t(s.n);
  s.factor_nnz = s.use_lu ? -1 : long(s.c.lnz);
  if (!s.use_lu) return SUNLS_SUCCESS;
  ++s.fallbacks;
  return SUNLinSolSetup(s.lu.get(), M);
}

int ySolve(SUNLinearSolver S, SUNMatrix M, N_Vector x, N_Vector b, realtype tol) {
  Symmetric& s = *content(S);
  if (s.use_lu) return SUNLinSolSolve(s.lu.get(), M, x, b, tol);
  const double* bb = N_VGetArrayPointer(b);
  double* t = static_cast<double*>(s.B->x);
  for (Index p = 0; p < s.n / 6; ++p) {  // t = L b, block by block
    const double* Lp = s.L.data() + 36 * p;
    const double* bp = bb + 6 * p;
    for (int a = 0; a < 6; ++a) {
      double v = 0;
      for (int k = 0; k < 6; ++k) v += Lp[6 * a + k] * bp[k];
      t[6 * p + a] = v;
    }
  }
  if (!cholmod_l_solve2(CHOLMOD_A, s.R, s.B, nullptr, &s.X, nullptr, &s.Y, &s.E, &s.c)) return SUNLS_PSOLVE_FAIL_UNREC;
  const double* z = static_cast<const double*>(s.X->x);
  double* xx = N_VGetArrayPointer(x);
  for (Index k = 0; k < s.n; ++k) xx[k] = -z[k];  // S^-1 ~ (L S)^-1 L = -A^-1 L
  return SUNLS_SUCCESS;
}

sunindextype yLastFlag(SUNLinearSolver S) { return content(S)->use_lu ? SUNLinSolLastFlag(content(S)->lu.get()) : 0; }

}  // namespace

LinSolPtr makeSymmetricPreconditioner(SUNMatrix S, const SymmetricScaling* scaling, const SparseLu& fallback,
                                      SUNContext ctx) {
  if (SUNMatGetID(S) != SUNMATRIX_SPARSE || SUNSparseMatrix_SparseType(S) != CSC_MAT)
    throw SolverError("the symmetric preconditioner needs a CSC SUNSparseMatrix");
  const Index n = SUNSparseMatrix_Columns(S);
  if (!scaling || n != 6 * Index(scaling->particles) || scaling->blocks.size() != std::size_t(36 * n / 6))
    throw SolverError("the symmetric preconditioner needs 6 coordinates and a 6 x 6 scaling block per particle");
  const sunindextype* cp = SUNSparseMatrix_IndexPointers(S);
  const sunindextype* ri = SUNSparseMatrix_IndexValues(S);
  auto s = std::make_unique<Symmetric>();
  s->n = n;
  s->scaling = scaling;
  s->c.print = 0;  // a matrix that is not positive definite is a fallback, not a message
  s->c.supernodal = CHOLMOD_SUPERNODAL;
  s->c.nmethods = 1;
  s->c.method[0].ordering = n >= kMetisAutoEquations ? CHOLMOD_METIS : CHOLMOD_AMD;
  s->c.postorder = 1;
  // The segments of L S (see Symmetric): in every column, each particle block that S touches, whole (its 6 rows).
  const Index nnz_s = cp[n];
  std::vector<Index> col_seg(n + 1, 0);  // per column j: its segments [col_seg[j], col_seg[j + 1])
  s->s_k.resize(std::size_t(nnz_s));
  s->seg_ptr.push_back(0);
  for (Index j = 0; j < n; ++j) {
    for (Index q = cp[j]; q < cp[j + 1];) {
      const Index p = ri[q] / 6;
      for (; q < cp[j + 1] && ri[q] / 6 == p; ++q) s->s_k[q] = std::uint8_t(ri[q] % 6);  // rows sorted: contiguous
      s->seg_block.push_back(std::int32_t(p));
      s->seg_ptr.push_back(q);
    }
    col_seg[j + 1] = Index(s->seg_block.size());
  }
  s->seg_block.shrink_to_fit(), s->seg_ptr.shrink_to_fit();
  s->ls.assign(6 * s->seg_block.size(), 0.0);
  const auto find = [&](Index i, Index j) -> Index {  // the L S entry (i, j), or -1
    const auto b = s->seg_block.begin() + col_seg[j], e = s->seg_block.begin() + col_seg[j + 1];
    const auto it = std::lower_bound(b, e, std::int32_t(i / 6));
    return it != e && *it == i / 6 ? 6 * Index(it - s->seg_block.begin()) + i % 6 : -1;
  };
  // The upper triangle of A: entries (i, j), i <= j, of L S or of its transpose, bucketed by column (counted,
  // filled), then sorted and made unique per column.
  std::vector<long> ap(n + 1, 0);
  const auto forEachEntry = [&](auto&& f) {  // f(i, j) for every entry of L S
    for (Index j = 0; j < n; ++j)
      for (Index g = col_seg[j]; g < col_seg[j + 1]; ++g)
        for (Index a = 0; a < 6; ++a) f(6 * Index(s->seg_block[g]) + a, j);
  };
  forEachEntry([&](Index i, Index j) { ++ap[(i <= j ? j : i) + 1]; });
  for (Index j = 0; j < n; ++j) ap[j + 1] += ap[j];
  std::vector<long> ai(static_cast<std::size_t>(ap[n]));
  std::vector<long> fill(ap.begin(), ap.end() - 1);  // the next free slot per column
  forEachEntry([&](Index i, Index j) { ai[std::size_t(fill[i <= j ? j : i]++)] = long(i <= j ? i : j); });
  std::vector<long>().swap(fill);
  s->a_ij.reserve(ai.size()), s->a_ji.reserve(ai.size());
  long out = 0;
  for (Index j = 0; j < n; ++j) {
    const auto b = ai.begin() + ap[j], e = ai.begin() + ap[j + 1];
    std::sort(b, e);
    const auto u = std::unique(b, e);
    const long begin = out;
    for (auto it = b; it != u; ++it) {
      const Index i = Index(*it);
      ai[std::size_t(out++)] = *it;
      s->a_ij.push_back(find(i, j)), s->a_ji.push_back(find(j, i));
    }
    ap[j] = begin;
  }
  ap[n] = out;
  ai.resize(std::size_t(out));
  s->a_ij.shrink_to_fit(), s->a_ji.shrink_to_fit();
  s->A = cholmod_l_allocate_sparse(n, n, ai.size(), /*sorted=*/1, /*packed=*/1, /*stype=*/1, CHOLMOD_REAL, &s->c);
  s->B = cholmod_l_allocate_dense(n, 1, n, CHOLMOD_REAL, &s->c);
  if (!s->A || !s->B) throw SolverError("CHOLMOD could not allocate the symmetric preconditioner");
  std::copy(ap.begin(), ap.end(), static_cast<long*>(s->A->p));
  std::copy(ai.begin(), ai.end(), static_cast<long*>(s->A->i));
  // The fallback LU on S (its own vector template: the solver's x has S's length).
  VectorPtr tmpl = makeVector(n, ctx);
  s->lu = makeSparseLu(tmpl.get(), S, fallback, ctx);
  return makeCustomSolver(std::move(s),
                          {.initialize = yInit, .setup = ySetup, .solve = ySolve, .lastflag = yLastFlag},
                          ctx, "symmetric preconditioner");
}

long symmetricFallbacks(SUNLinearSolver S) {
  return S && S->ops && S->ops->setup == ySetup ? content(S)->fallbacks : -1;
}

long symmetricFactorNonzeros(SUNLinearSolver S) {
  return S && S->ops && S->ops->setup == ySetup ? content(S)->factor_nnz : -1;
}

}  // namespace ibond
