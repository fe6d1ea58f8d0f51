// A direct SUNLinearSolver on a CSC SUNSparseMatrix by SuiteSparse UMFPACK (unsymmetric multifrontal LU: dense
// frontal matrices factorised by BLAS-3, i.e. supernodal, where KLU is a left-looking sparse LU without BLAS).
// It stands where SUNLinSol_KLU stands (solver.sparse_lu = "umfpack"): setup(A) = numeric factorisation
// P A Q = L U (UMFPACK threshold partial pivoting), solve(A, x, b) = x = A^-1 b by the factors, no iterative
// refinement (KLU does none either). The symbolic analysis (ordering, frontal tree) is kept while A's pattern is
// the one it was made for (compared entry by entry at every setup) and redone when the pattern changes;
// initialising the solver (CVODES and IDAS do at the first step after every re-initialisation, i.e. after every
// event, when it is their linear solver) keeps it. Ordering: "amd"
// (UMFPACK's AMD on A + A' under its symmetric strategy, COLAMD under the unsymmetric one) or "metis" (METIS
// nested dissection). The BLAS is the system's libblas.so.3 (Debian: OpenBLAS when libopenblas0 is installed,
// which scripts/setup does; the reference BLAS otherwise, correct but slow).
// Memory: UMFPACK allocates its numeric object (tens of MB to GB) at every factorisation and frees it at the next.
// glibc serves blocks that large by mmap and returns them by munmap, so every factorisation page-faults its
// whole factor in afresh: measured at N = 1000 (tests/benchmarks/kernels.cpp), 0.45 s per factorisation with
// glibc's default against 0.12 s with large blocks kept in the heap. makeUmfpack therefore sets, for the whole
// process, mallopt(M_MMAP_MAX, 0) and M_TRIM_THRESHOLD -1: large blocks come from the heap and freed memory stays
// there for reuse, never trimmed (the process keeps its peak memory until it ends).
// Threads: OpenBLAS starts one thread per core, and its idle threads spin. Measured at N = 10^4 two threads gained
// 8 % per factorisation; on the default case's agglomerate beside other jobs they made it 1.7x slower
// (22 ms against 12.8 ms, 8x the system time). makeUmfpack therefore sets OpenBLAS to one thread
// (openblas_set_num_threads, found with dlsym) unless OPENBLAS_NUM_THREADS is set in the environment, and `ibond`
// does so first thing in main: set only there, later, the threads OpenBLAS had started kept a second core busy
// (measured 2026-12-24: cases/explicit_comparison.toml 1.9 s of CPU for a 0.9 s run, 0.93 s with the variable set
// or the call in main; the N = 1000 scaling template, 100 s runs on the same path, 78 against 74 ms per relaxation
// factorisation and 2.40 against 2.07 ms per solve, t = 0.9 s after 58 s against 53 s).
#pragma once
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <string>

#include "solver/sundials_handles.hpp"

namespace ibond {

/// UMFPACK on matrices of A's pattern, ordering "amd" or "metis" (SolverError for another name). Sets the
/// process's allocator and BLAS threads as said above (keepLargeBlocksInTheHeap, oneBlasThreadUnlessAsked).
LinSolPtr makeUmfpack(SUNMatrix A, const std::string& ordering, SUNContext ctx);

/// mallopt(M_MMAP_MAX, 0) and mallopt(M_TRIM_THRESHOLD, -1) with keep, glibc's defaults (65536 mmaps, 128 KiB)
/// without; throws SolverError when glibc refuses.
void keepLargeBlocksInTheHeap(bool keep = true);

/// UMFPACK's status code (a solver's lastflag, UMFPACK_OK = 0) in words, e.g. "out of memory" for -1.
const char* umfpackStatusName(long status);
/// Whether S is one of makeUmfpack's solvers (its lastflag is then UMFPACK's status).
bool isUmfpack(SUNLinearSolver S);

/// openblas_set_num_threads(1) when the process's BLAS is OpenBLAS and OPENBLAS_NUM_THREADS is not set; returns
/// whether it set the count.
bool oneBlasThreadUnlessAsked();

/// nnz(L) + nnz(U) of the solver's last numeric factorisation (each with its diagonal, as KLU's lnz + unz), or -1
/// when S is not an UMFPACK solver or has no factorisation.
long umfpackFactorNonzeros(SUNLinearSolver S);

}  // namespace ibond
