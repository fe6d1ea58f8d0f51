// RAII owners of SUNDIALS objects and the checked-call helper. Every SUNDIALS return flag goes through check(),
// which throws SolverError with the function name, the flag and the last message CVODE reported.
#pragma once
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <algorithm>
#include <memory>
#include <string>

#include "core/errors.hpp"
#include "solver/sparse_lu.hpp"
#include "solver/sparse_pattern.hpp"

namespace ibond {

struct ContextDeleter { void operator()(SUNContext c) const { SUNContext_Free(&c); } };
struct VectorDeleter { void operator()(N_Vector v) const { N_VDestroy(v); } };
struct MatrixDeleter { void operator()(SUNMatrix m) const { SUNMatDestroy(m); } };
struct LinSolDeleter { void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); } };

using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinSolPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinSolDeleter>;

ContextPtr makeContext();
/// A serial N_Vector of length n, zeroed, with the vectorised reductions of fast_reductions.hpp.
VectorPtr makeVector(Index n, SUNContext ctx);
/// A CSC SUNSparseMatrix with the pattern copied in.
MatrixPtr makeSparseMatrix(const SparsePattern& p, SUNContext ctx);
/// Copies the pattern's index arrays into A (SUNMatZero clears them).
void copyPattern(const SparsePattern& p, SUNMatrix A);
/// KLU on A with the given ordering ("amd", "colamd", "natural", "metis"). Its setup refactorises with the kept
/// pivots and factorises afresh only at a first setup, a zero pivot or a large pivot growth (sundials_handles.cpp).
LinSolPtr makeKlu(N_Vector y, SUNMatrix A, const std::string& ordering, SUNContext ctx);
/// Factorisations with new pivots made by a makeKlu solver so far (first setups included); -1 for another solver.
long kluFreshFactorizations(SUNLinearSolver S);
/// The chosen sparse direct solver on A: KLU (makeKlu) or UMFPACK (makeUmfpack).
LinSolPtr makeSparseLu(N_Vector y, SUNMatrix A, const SparseLu& lu, SUNContext ctx);

/// The package's flag-name function (CVodeGetReturnFlagName, IDAGetReturnFlagName): a malloc'ed string.
using FlagNameFn = char* (*)(long int);

/// Throws SolverError("<what> failed: <flag name> (<flag>) <detail>") when flag < 0; names come from `names`
/// (CVODES' when null).
void check(int flag, const char* what, const std::string& detail = "", FlagNameFn names = nullptr);

/// Wall clock [s] (steady clock) for the time split.
double wallClock();

/// Wall-clock time accumulated per category [s] (used for the time split in solver_stats.json).
/// Also the size of the largest KLU factorisation of the timed solver (KLU's numeric object after a setup): lnz + unz
/// (KLU's counts of L and U of the diagonal blocks, each including the diagonal) and nzoff (the entries of the
/// off-diagonal blocks of its block-triangular form), largest over the run (operator+= keeps the larger).
struct Timers {
  double rhs = 0, jacobian = 0, klu_setup = 0, klu_solve = 0, roots = 0, events = 0;
  long klu_factorizations = 0;
  long klu_lu_nnz_max = 0, klu_offdiagonal_nnz_max = 0;
  /// Size and entries of the largest matrix the sparse LU factorised (the Schur complement with schur_lu.hpp).
  long lu_matrix_size_max = 0, lu_matrix_nnz_max = 0;
  /// Setups of the symmetric preconditioner (symmetric_preconditioner.hpp): by Cholesky, and fallen back to the LU.
  long cholesky_factorizations = 0, cholesky_fallbacks = 0;
  Timers& operator+=(const Timers& o) {
    rhs += o.rhs, jacobian += o.jacobian, klu_setup += o.klu_setup, klu_solve += o.klu_solve, roots += o.roots;
    events += o.events, klu_factorizations += o.klu_factorizations;
    klu_lu_nnz_max = std::max(klu_lu_nnz_max, o.klu_lu_nnz_max);
    klu_offdiagonal_nnz_max = std::max(klu_offdiagonal_nnz_max, o.klu_offdiagonal_nnz_max);
    lu_matrix_size_max = std::max(lu_matrix_size_max, o.lu_matrix_size_max);
    lu_matrix_nnz_max = std::max(lu_matrix_nnz_max, o.lu_matrix_nnz_max);
    cholesky_factorizations += o.cholesky_factorizations, cholesky_fallbacks += o.cholesky_fallbacks;
    return *this;
  }
};

/// Solves A z = r with the factorisation `ls` holds (a GMRES preconditioner application); returns the callback
/// convention of SUNDIALS' preconditioners: 0, 1 (recoverable) or -1.
int solveWithFactor(SUNLinearSolver ls, SUNMatrix A, N_Vector z, N_Vector r);

/// The bookkeeping of a preconditioner factorisation kept across steps by an integrator on its GMRES path: the
/// iteration-matrix parameter it was made at (IDAS c_j, CVODES gamma) and the package's Newton failure count then.
struct KeptPreconditioner {
  bool made = false;
  double c = 0;
  long newton_failures = 0;
  long factorizations = 0;  ///< since the last restartCounters()
  /// Still usable at parameter c_now with newton_failures_now: c_now within (c / ratio, c ratio), no failure since.
  bool fits(double c_now, long newton_failures_now, double ratio) const {
    return made && c_now < ratio * c && c_now > c / ratio && newton_failures_now == newton_failures;
  }
  void record(double c_now, long newton_failures_now) {
    made = true, c = c_now, newton_failures = newton_failures_now, ++factorizations;
  }
  /// At a re-initialisation, which zeroes the package's counters: the factorisation stays, the counts restart.
  void restartCounters() { newton_failures = 0, factorizations = 0; }
};

/// A linear solver that forwards to `inner` and books wall time of setup (factorisation) and solve in `t`.
LinSolPtr makeTimedSolver(LinSolPtr inner, Timers* t, SUNContext ctx);
/// Why the last setup (factorisation) of the timed solver S failed, in words: the size, the SUNLinearSolver flag
/// and, for UMFPACK, its own status (e.g. "out of memory", "ordering failed"); "" after a setup that succeeded or
/// failed recoverably (a singular pivot), and for another solver. The integrators and the event relaxation append
/// it to their error messages: SUNDIALS' own says only "the linear solver setup failed unrecoverably".
std::string lastSetupFailure(SUNLinearSolver S);

/// The operations of one of ibond's own SUNLinearSolvers (UMFPACK, the Schur reduction, the symmetric
/// preconditioner, the timing wrapper); gettype and getid left null answer DIRECT and CUSTOM. There is no free:
/// makeCustomSolver supplies it.
struct LinSolOps {
  SUNLinearSolver_Type (*gettype)(SUNLinearSolver) = nullptr;
  SUNLinearSolver_ID (*getid)(SUNLinearSolver) = nullptr;
  int (*initialize)(SUNLinearSolver) = nullptr;
  int (*setup)(SUNLinearSolver, SUNMatrix) = nullptr;
  int (*solve)(SUNLinearSolver, SUNMatrix, N_Vector, N_Vector, realtype) = nullptr;
  sunindextype (*lastflag)(SUNLinearSolver) = nullptr;
};

/// An empty SUNLinearSolver with ops and a free op `free_content` (which must delete S->content); SolverError
/// naming `what` when SUNDIALS cannot allocate it. Used by makeCustomSolver.
SUNLinearSolver newCustomSolver(const LinSolOps& ops, int (*free_content)(SUNLinearSolver), SUNContext ctx,
                                const char* what);

/// A SUNLinearSolver with these operations around `content`, which it owns from here on: its free deletes the
/// content (C's destructor releases what that holds).
template <class C>
LinSolPtr makeCustomSolver(std::unique_ptr<C> content, const LinSolOps& ops, SUNContext ctx, const char* what) {
  const auto free_content = [](SUNLinearSolver S) -> int {
    if (!S) return 0;
    delete static_cast<C*>(S->content);
    S->content = nullptr;
    SUNLinSolFreeEmpty(S);
    return 0;
  };
  SUNLinearSolver S = newCustomSolver(ops, free_content, ctx, what);
  S->content = content.release();
  return LinSolPtr(S);
}

}  // namespace ibond
