// UMFPACK behind the SUNLinearSolver interface (see umfpack_solver.hpp). The ops are C callbacks: nothing here
// lets an exception through (allocation failures become SUNLS_MEM_FAIL).
#include "solver/umfpack_solver.hpp"

#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <dlfcn.h>
#include <malloc.h>
#include <umfpack.h>

namespace ibond {
namespace {

struct Umfpack {
  double control[UMFPACK_CONTROL];
  double info[UMFPACK_INFO];
  void* symbolic = nullptr;
  void* numeric = nullptr;
  std::vector<SuiteSparse_long> colptr, rowidx;  // the pattern the symbolic analysis was made for
  std::vector<SuiteSparse_long> wi;              // umfpack_dl_wsolve workspaces (no allocation per solve)
  std::vector<double> w, rhs;
  long last_flag = 0;

  void freeNumeric() {
    if (numeric) umfpack_dl_free_numeric(&numeric);
    numeric = nullptr;
  }
  void freeSymbolic() {
    freeNumeric();
    if (symbolic) umfpack_dl_free_symbolic(&symbolic);
    symbolic = nullptr;
  }
  Umfpack() = default;
  Umfpack(const Umfpack&) = delete;
  Umfpack& operator=(const Umfpack&) = delete;
  ~Umfpack() { freeSymbolic(); }
};

Umfpack* content(SUNLinearSolver S) { return static_cast<Umfpack*>(S->content); }


// CVODES and IDAS initialise their linear solver at the first step after every re-initialisation (every event):
// the symbolic analysis is kept, since setup compares the pattern and redoes it only when that changed.
int uInit(SUNLinearSolver S) {
  content(S)->freeNumeric();
  content(S)->last_flag = 0;
  return SUNLS_SUCCESS;
}

bool samePattern(const Umfpack& u, SuiteSparse_long n, const sunindextype* cp, const sunindextype* ri) {
  if (u.colptr.size() != size_t(n + 1) || !std::equal(u.colptr.begin(), u.colptr.end(), cp)) return false;
  return std::equal(u.rowidx.begin(), u.rowidx.end(), ri);
}

int uSetup(SUNLinearSolver S, SUNMatrix A) {
  Umfpack& u = *content(S);
  const auto n = SuiteSparse_long(SUNSparseMatrix_Columns(A));
  const sunindextype* cp = SUNSparseMatrix_IndexPointers(A);
  const sunindextype* ri = SUNSparseMatrix_IndexValues(A);
  const double* ax = SUNSparseMatrix_Data(A);
  static_assert(sizeof(sunindextype) == sizeof(SuiteSparse_long), "UMFPACK's dl interface needs 64-bit indices");
  const auto* Ap = reinterpret_cast<const SuiteSparse_long*>(cp);
  const auto* Ai = reinterpret_cast<const SuiteSparse_long*>(ri);
  try {
    if (!u.symbolic || !samePattern(u, n, cp, ri)) {
      u.freeSymbolic();
      u.colptr.assign(Ap, Ap + n + 1);
      u.rowidx.assign(Ai, Ai + Ap[n]);
      u.wi.resize(size_t(n));
      u.w.resize(size_t(5 * n));
      u.rhs.resize(size_t(n));
      u.last_flag = umfpack_dl_symbolic(n, n, Ap, Ai, ax, &u.symbolic, u.control, u.info);
      if (u.last_flag != UMFPACK_OK) {
        u.freeSymbolic();
        return u.last_flag == UMFPACK_ERROR_out_of_memory ? SUNLS_MEM_FAIL : SUNLS_PACKAGE_FAIL_UNREC;
      }
    }
  } catch (...) {
    u.freeSymbolic();
    return SUNLS_MEM_FAIL;
  }
  u.freeNumeric();
  u.last_flag = umfpack_dl_numeric(Ap, Ai, ax, u.symbolic, &u.numeric, u.control, u.info);
  if (u.last_flag == UMFPACK_WARNING_singular_matrix) {  // a recoverable failure, as KLU's singular pivot
    u.freeNumeric();
    return SUNLS_LUFACT_FAIL;
  }
  if (u.last_flag != UMFPACK_OK) {
    u.freeNumeric();
    return u.last_flag == UMFPACK_ERROR_out_of_memory ? SUNLS_MEM_FAIL : SUNLS_PACKAGE_FAIL_UNREC;
  }
  return SUNLS_SUCCESS;
}

int uSolve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype) {
  Umfpack& u = *content(S);
  if (!u.numeric) return SUNLS_PACKAGE_FAIL_UNREC;
  const auto n = SuiteSparse_long(SUNSparseMatrix_Columns(A));
  double* xx = N_VGetArrayPointer(x);
  const double* bb = N_VGetArrayPointer(b);
  std::copy(bb, bb + n, u.rhs.begin());  // x and b may be the same vector; UMFPACK needs them apart
  u.last_flag = umfpack_dl_wsolve(UMFPACK_A, reinterpret_cast<const SuiteSparse_long*>(SUNSparseMatrix_IndexPointers(A)),
                                  reinterpret_cast<const SuiteSparse_long*>(SUNSparseMatrix_IndexValues(A)),
                                  SUNSparseMatrix_Data(A), xx, u.rhs.data(), u.numeric, u.control, u.info, u.wi.data(),
                                  u.w.data());
  return u.last_flag == UMFPACK_OK ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_REC;
}

sunindextype uLastFlag(SUNLinearSolver S) { return sunindextype(content(S)->last_flag); }

}  // namespace

void keepLargeBlocksInTheHeap(bool keep) {
  const bool ok = mallopt(M_MMAP_MAX, keep ? 0 : 65536) == 1 &&
                  mallopt(M_TRIM_THRESHOLD, keep ? -1 : 128 * 1024) == 1;  // -1: never trim (mallopt(3))
  if (!ok) throw SolverError("mallopt refused the allocator settings for UMFPACK");
}

const char* umfpackStatusName(long status) {
  switch (status) {
    case UMFPACK_OK: return "ok";
    case UMFPACK_WARNING_singular_matrix: return "singular matrix";
    case UMFPACK_ERROR_out_of_memory: return "out of memory";
    case UMFPACK_ERROR_invalid_Numeric_object: return "invalid Numeric object";
    case UMFPACK_ERROR_invalid_Symbolic_object: return "invalid Symbolic object";
    case UMFPACK_ERROR_argument_missing: return "argument missing";
    case UMFPACK_ERROR_n_nonpositive: return "n not positive";
    case UMFPACK_ERROR_invalid_matrix: return "invalid matrix";
    case UMFPACK_ERROR_different_pattern: return "different pattern";
    case UMFPACK_ERROR_ordering_failed: return "ordering failed";
    case UMFPACK_ERROR_internal_error: return "internal error";
    default: return "unknown status";
  }
}

bool oneBlasThreadUnlessAsked() {
  if (std::getenv("OPENBLAS_NUM_THREADS")) return false;
  using SetThreads = void (*)(int);
  auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set) set(1);
  return set != nullptr;
}

LinSolPtr makeUmfpack(SUNMatrix A, const std::string& ordering, SUNContext ctx) {
  if (SUNMatGetID(A) != SUNMATRIX_SPARSE || SUNSparseMatrix_SparseType(A) != CSC_MAT)
    throw SolverError("UMFPACK needs a CSC SUNSparseMatrix");
  if (ordering != "amd" && ordering != "metis")
    throw SolverError("UMFPACK ordering '" + ordering + "' is not one of amd, metis");
  keepLargeBlocksInTheHeap();
  oneBlasThreadUnlessAsked();
  auto u = std::make_unique<Umfpack>();
  umfpack_dl_defaults(u->control);
  u->control[UMFPACK_IRSTEP] = 0;
  u->control[UMFPACK_ORDERING] = ordering == "metis" ? UMFPACK_ORDERING_METIS : UMFPACK_ORDERING_AMD;
  return makeCustomSolver(std::move(u),
                          {.initialize = uInit, .setup = uSetup, .solve = uSolve, .lastflag = uLastFlag},
                          ctx, "UMFPACK");
}

bool isUmfpack(SUNLinearSolver S) { return S && S->ops->setup == uSetup; }

long umfpackFactorNonzeros(SUNLinearSolver S) {
  if (!isUmfpack(S) || !content(S)->numeric) return -1;
  SuiteSparse_long lnz = 0, unz = 0, nr = 0, nc = 0, nzud = 0;
  if (umfpack_dl_get_lunz(&lnz, &unz, &nr, &nc, &nzud, content(S)->numeric) != UMFPACK_OK) return -1;
  return long(lnz + unz);  // both with their diagonal, as KLU's lnz + unz (Timers)
}

}  // namespace ibond
