// RAII helpers for SUNDIALS objects, KLU construction (with ibond's refactorisation policy) and a timing decorator
// for linear solvers.
#include "solver/sundials_handles.hpp"

#include "solver/fast_reductions.hpp"
#include "solver/schur_lu.hpp"
#include "solver/symmetric_preconditioner.hpp"
#include "solver/umfpack_solver.hpp"

#include <cvodes/cvodes.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include <cholmod.h>
#include <klu.h>

namespace ibond {

ContextPtr makeContext() {
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  return ContextPtr(ctx);
}

int solveWithFactor(SUNLinearSolver ls, SUNMatrix A, N_Vector z, N_Vector r) {
  const int flag = SUNLinSolSolve(ls, A, z, r, 0.0);
  return flag == 0 ? 0 : (flag < 0 ? -1 : 1);
}

VectorPtr makeVector(Index n, SUNContext ctx) {
  N_Vector v = N_VNew_Serial(n, ctx);
  if (!v) throw SolverError("N_VNew_Serial failed");
  useFastReductions(v);  // inherited by the integrators' and GMRES's clones
  N_VConst(0.0, v);
  return VectorPtr(v);
}

void copyPattern(const SparsePattern& p, SUNMatrix A) {
  std::copy(p.colPtr().begin(), p.colPtr().end(), SUNSparseMatrix_IndexPointers(A));
  std::copy(p.rowIdx().begin(), p.rowIdx().end(), SUNSparseMatrix_IndexValues(A));
}

MatrixPtr makeSparseMatrix(const SparsePattern& p, SUNContext ctx) {
  SUNMatrix A = SUNSparseMatrix(p.size(), p.size(), p.nnz(), CSC_MAT, ctx);
  if (!A) throw SolverError("SUNSparseMatrix failed");
  copyPattern(p, A);
  std::fill(SUNSparseMatrix_Data(A), SUNSparseMatrix_Data(A) + p.nnz(), 0.0);
  return MatrixPtr(A);
}

namespace {

// KLU's user ordering (klu_l_common::ordering = 3) by METIS nested dissection of the symmetrised pattern of each
// BTF block, through CHOLMOD (cholmod_l_metis, postordered): KLU passes the block's pattern C (n, Cp, Ci) and takes
// the fill-reducing permutation in Perm. Returns 0 on failure (KLU then reports KLU_INVALID), otherwise a positive
// estimate of nnz(L) that KLU only uses to size its first allocation.
SuiteSparse_long metisOrder(SuiteSparse_long n, SuiteSparse_long* Cp, SuiteSparse_long* Ci, SuiteSparse_long* Perm,
                            klu_l_common*) {
  // upper triangle of C + C' without the diagonal, column by column (sorted, duplicates removed)
  std::vector<std::vector<SuiteSparse_long>> cols(n);
  for (SuiteSparse_long j = 0; j < n; ++j)
    for (SuiteSparse_long k = Cp[j]; k < Cp[j + 1]; ++k)
      if (Ci[k] != j) cols[std::max(Ci[k], j)].push_back(std::min(Ci[k], j));
  SuiteSparse_long nz = 0;
  for (auto& c : cols) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    nz += SuiteSparse_long(c.size());
  }
  cholmod_common cc;
  cholmod_l_start(&cc);
  cc.print = 0;
  cholmod_sparse* S = cholmod_l_allocate_sparse(n, n, nz, /*sorted=*/1, /*packed=*/1, /*stype=*/1, CHOLMOD_PATTERN, &cc);
  bool ok = S != nullptr;
  if (ok) {
    auto* p = static_cast<SuiteSparse_long*>(S->p);
    auto* i = static_cast<SuiteSparse_long*>(S->i);
    p[0] = 0;
    for (SuiteSparse_long j = 0; j < n; ++j) {
      std::copy(cols[j].begin(), cols[j].end(), i + p[j]);
      p[j + 1] = p[j] + SuiteSparse_long(cols[j].size());
    }
    ok = cholmod_l_metis(S, nullptr, 0, /*postorder=*/1, Perm, &cc) != 0;
    cholmod_l_free_sparse(&S, &cc);
  }
  cholmod_l_finish(&cc);
  return ok ? std::max<SuiteSparse_long>(1, n + 2 * nz) : 0;
}

// KLU's setup with its own refactorisation policy. SUNDIALS' SUNLinSolSetup_KLU refactorises with the kept pivots,
// then, when KLU's cheap reciprocal condition estimate (min |u_ii| / max |u_ii|) is below eps^(2/3) = 3.7e-11 and
// klu_condest confirms a condition number above 1 / eps^(2/3), throws the factorisation away and factorises afresh
// with new pivots. The Newton matrices of the inertial mode are badly scaled (position, velocity and Maxwell
// columns in their own units; KLU's row scaling cannot undo a column scaling), so that test holds at almost every
// setup whatever the pivots: on
// cases/explicit_comparison.toml KLU's full factorisation (klu_kernel) took 36 % of the run and the
// refactorisations 27 %. A condition number that comes from the scaling is not improved by new pivots; what new
// pivots fix is pivot growth. So ibond refactorises with the kept pivots and factorises afresh only when the
// refactorisation fails (a zero pivot) or its reciprocal pivot growth (klu_rgrowth: min over columns of
// max |A_ij| / max |U_ij|, on KLU's scaled matrix) falls below kMinReciprocalPivotGrowth, i.e. when the LU's
// backward error, of order n * growth * eps, may exceed ~1e-8 of |A| (Wilkinson). First setups (after every
// SUNLinSolInitialize, i.e. every integrator re-initialisation) are SUNDIALS' own: analysis and factorisation.
constexpr double kMinReciprocalPivotGrowth = 1e-8;

struct KluCounts {
  long fresh = 0;  // factorisations with new pivots (first setups included)
};

KluCounts& kluCounts(SUNLinearSolver S) {
  return *static_cast<KluCounts*>(static_cast<SUNLinearSolverContent_KLU>(S->content)->common.user_data);
}

int kluSetup(SUNLinearSolver S, SUNMatrix A) {
  auto* c = static_cast<SUNLinearSolverContent_KLU>(S->content);
  KluCounts& n = kluCounts(S);
  if (c->first_factorize || !c->symbolic || !c->numeric || SUNSparseMatrix_SparseType(A) != CSC_MAT) {
    if (!c->symbolic || !c->numeric) c->first_factorize = 1;  // e.g. after a failed fresh factorisation
    ++n.fresh;
    return SUNLinSolSetup_KLU(S, A);
  }
  auto* cp = reinterpret_cast<SuiteSparse_long*>(SUNSparseMatrix_IndexPointers(A));
  auto* ri = reinterpret_cast<SuiteSparse_long*>(SUNSparseMatrix_IndexValues(A));
  double* x = SUNSparseMatrix_Data(A);
  if (klu_l_refactor(cp, ri, x, c->symbolic, c->numeric, &c->common) &&
      klu_l_rgrowth(cp, ri, x, c->symbolic, c->numeric, &c->common) &&
      c->common.rgrowth >= kMinReciprocalPivotGrowth)
    return c->last_flag = SUNLS_SUCCESS;
  klu_l_free_numeric(&c->numeric, &c->common);
  c->numeric = klu_l_factor(cp, ri, x, c->symbolic, &c->common);
  ++n.fresh;
  return c->last_flag = c->numeric ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_REC;  // recoverable, as SUNDIALS' setup
}

int kluFree(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  if (S->content) delete static_cast<KluCounts*>(static_cast<SUNLinearSolverContent_KLU>(S->content)->common.user_data);
  return SUNLinSolFree_KLU(S);
}

}  // namespace

LinSolPtr makeKlu(N_Vector y, SUNMatrix A, const std::string& ordering, SUNContext ctx) {
  SUNLinearSolver LS = SUNLinSol_KLU(y, A, ctx);
  if (!LS) throw SolverError("SUNLinSol_KLU failed");
  static_cast<SUNLinearSolverContent_KLU>(LS->content)->common.user_data = new KluCounts;  // KLU leaves it alone
  LS->ops->setup = kluSetup;
  LS->ops->free = kluFree;
  LinSolPtr owner(LS);
  if (ordering == "metis") {  // KLU's user-function ordering; SUNLinSol_KLUSetOrdering accepts only 0-2
    sun_klu_common* common = SUNLinSol_KLUGetCommon(LS);
    common->ordering = 3;
    common->user_order = metisOrder;
    return owner;
  }
  const int ord = ordering == "amd" ? 0 : ordering == "colamd" ? 1 : 2;  // KLU: 0 AMD, 1 COLAMD, 2 natural
  check(SUNLinSol_KLUSetOrdering(LS, ord), "SUNLinSol_KLUSetOrdering");
  return owner;
}

long kluFreshFactorizations(SUNLinearSolver S) {
  return SUNLinSolGetID(S) == SUNLINEARSOLVER_KLU ? kluCounts(S).fresh : -1;
}

LinSolPtr makeSparseLu(N_Vector y, SUNMatrix A, const SparseLu& lu, SUNContext ctx) {
  if (lu.package == "umfpack") return makeUmfpack(A, lu.ordering, ctx);
  if (lu.package != "klu") throw SolverError("sparse LU package '" + lu.package + "' is not one of klu, umfpack");
  return makeKlu(y, A, lu.ordering, ctx);
}

namespace {
/// The SUNLinearSolver return codes (sundials_linearsolver.h) that the packages' flag-name functions do not know.
const char* linearSolverFlagName(int flag) {
  switch (flag) {
    case SUNLS_MEM_NULL: return "SUNLS_MEM_NULL";
    case SUNLS_ILL_INPUT: return "SUNLS_ILL_INPUT";
    case SUNLS_MEM_FAIL: return "SUNLS_MEM_FAIL (out of memory)";
    case SUNLS_PSET_FAIL_UNREC: return "SUNLS_PSET_FAIL_UNREC";
    case SUNLS_PSOLVE_FAIL_UNREC: return "SUNLS_PSOLVE_FAIL_UNREC";
    case SUNLS_PACKAGE_FAIL_UNREC: return "SUNLS_PACKAGE_FAIL_UNREC (the sparse LU failed)";
    default: return nullptr;
  }
}
}  // namespace

void check(int flag, const char* what, const std::string& detail, FlagNameFn names) {
  if (flag >= 0) return;
  std::string msg = std::string(what) + " failed: ";
  if (const char* ls = linearSolverFlagName(flag)) {
    msg += ls;
  } else {
    const char* name = (names ? names : CVodeGetReturnFlagName)(flag);
    msg += name ? name : "flag";
    free(const_cast<char*>(name));
  }
  msg += " (" + std::to_string(flag) + ")";
  if (!detail.empty()) msg += ": " + detail;
  throw SolverError(msg);
}

namespace {

struct Timed {
  SUNLinearSolver inner;
  Timers* t;
  std::string failure;  // lastSetupFailure
  Timed(SUNLinearSolver inner_solver, Timers* timers) : inner(inner_solver), t(timers) {}
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;
  ~Timed() { SUNLinSolFree(inner); }
};
Timed* timed(SUNLinearSolver S) { return static_cast<Timed*>(S->content); }

/// lastSetupFailure's text for flag r of a setup of `factor` (the sparse LU, or the preconditioner) on `matrix`.
std::string setupFailure(int r, SUNLinearSolver factor, SUNMatrix matrix) {
  std::string msg = "the factorisation";
  if (matrix && SUNMatGetID(matrix) == SUNMATRIX_SPARSE)
    msg += " of " + std::to_string(long(SUNSparseMatrix_Columns(matrix))) + " equations";
  const char* name = linearSolverFlagName(r);
  msg += std::string(" returned ") + (name ? name : "flag") + " (" + std::to_string(r) + ")";
  if (isUmfpack(factor)) {
    const long status = long(SUNLinSolLastFlag(factor));
    msg += ", UMFPACK status " + std::to_string(status) + " (" + umfpackStatusName(status) + ")";
  }
  return msg;
}

SUNLinearSolver_Type tType(SUNLinearSolver S) { return SUNLinSolGetType(timed(S)->inner); }
SUNLinearSolver_ID tId(SUNLinearSolver S) { return SUNLinSolGetID(timed(S)->inner); }
int tInit(SUNLinearSolver S) { return SUNLinSolInitialize(timed(S)->inner); }
int tSetup(SUNLinearSolver S, SUNMatrix A) {
  const double t0 = wallClock();
  SUNLinearSolver inner = timed(S)->inner;
  const SUNMatrix reduced = schurReducedMatrix(inner);
  SUNLinearSolver factor = reduced ? schurInnerSolver(inner) : inner;  // the factor's size is that of S
  const int r = SUNLinSolSetup(inner, A);
  const SUNMatrix factorised = reduced ? reduced : A;
  timed(S)->failure = r < 0 ? setupFailure(r, factor, factorised) : std::string();
  Timers& t = *timed(S)->t;
  t.klu_setup += wallClock() - t0;
  ++t.klu_factorizations;
  if (r == 0 && factorised && SUNMatGetID(factorised) == SUNMATRIX_SPARSE) {
    t.lu_matrix_size_max = std::max<long>(t.lu_matrix_size_max, long(SUNSparseMatrix_Columns(factorised)));
    const sunindextype* cp = SUNSparseMatrix_IndexPointers(factorised);
    t.lu_matrix_nnz_max = std::max<long>(t.lu_matrix_nnz_max, long(cp[SUNSparseMatrix_Columns(factorised)]));
  }
  if (r == 0 && SUNLinSolGetID(factor) == SUNLINEARSOLVER_KLU) {  // the factor's size (Timers)
    if (const sun_klu_numeric* num = SUNLinSol_KLUGetNumeric(factor)) {
      t.klu_lu_nnz_max = std::max<long>(t.klu_lu_nnz_max, long(num->lnz) + long(num->unz));
      t.klu_offdiagonal_nnz_max = std::max<long>(t.klu_offdiagonal_nnz_max, long(num->nzoff));
    }
  } else if (const long lu = r == 0 ? umfpackFactorNonzeros(factor) : -1; lu >= 0) {
    t.klu_lu_nnz_max = std::max(t.klu_lu_nnz_max, lu);
  } else if (r == 0 && symmetricFallbacks(factor) >= 0) {
    // the symmetric preconditioner: a Cholesky factor R (counted as L + U = 2 nnz(R) - n), or its LU fallback
    if (const long f = symmetricFactorNonzeros(factor); f < 0) {
      ++t.cholesky_fallbacks;
    } else {
      ++t.cholesky_factorizations;
      t.klu_lu_nnz_max = std::max(t.klu_lu_nnz_max, 2 * f - long(SUNSparseMatrix_Columns(factorised)));
    }
  }
  return r;
}
int tSolve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol) {
  const double t0 = wallClock();
  const int r = SUNLinSolSolve(timed(S)->inner, A, x, b, tol);
  timed(S)->t->klu_solve += wallClock() - t0;
  return r;
}
sunindextype tLastFlag(SUNLinearSolver S) { return SUNLinSolLastFlag(timed(S)->inner); }
}  // namespace

std::string lastSetupFailure(SUNLinearSolver S) {
  return S && S->ops->setup == tSetup ? timed(S)->failure : std::string();
}

double wallClock() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

LinSolPtr makeTimedSolver(LinSolPtr inner, Timers* t, SUNContext ctx) {
  auto timed = std::make_unique<Timed>(inner.get(), t);
  inner.release();  // owned by timed from here on
  return makeCustomSolver(std::move(timed),
                          {.gettype = tType, .getid = tId, .initialize = tInit, .setup = tSetup, .solve = tSolve,
                           .lastflag = tLastFlag},
                          ctx, "timed");
}

SUNLinearSolver newCustomSolver(const LinSolOps& ops, int (*free_content)(SUNLinearSolver), SUNContext ctx,
                                const char* what) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) throw SolverError(std::string("SUNLinSolNewEmpty (") + what + ") failed");
  S->ops->gettype = ops.gettype ? ops.gettype : [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  S->ops->getid = ops.getid ? ops.getid : [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  S->ops->initialize = ops.initialize;
  S->ops->setup = ops.setup;
  S->ops->solve = ops.solve;
  S->ops->lastflag = ops.lastflag;
  S->ops->free = free_content;
  return S;
}

}  // namespace ibond
