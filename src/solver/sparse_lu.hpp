// The sparse direct solver of the Newton systems (solver.sparse_lu, solver.klu_ordering): KLU (left-looking sparse
// LU, SUNDIALS' SUNLinSol_KLU; the default) or UMFPACK (multifrontal LU on BLAS-3, solver/umfpack_solver.hpp), each
// with a fill-reducing ordering. Every factorisation in ibond goes through one of these: the integrators' direct
// solves, the GMRES preconditioner and the event relaxation.
#pragma once
#include <string>

namespace ibond {

struct SparseLu {
  std::string package = "klu";  ///< klu | umfpack
  std::string ordering = "amd";  ///< klu: amd | colamd | natural | metis; umfpack: amd | metis
};

/// solver.sparse_lu = "auto" takes UMFPACK from this many equations on (and when the ordering is one UMFPACK has),
/// KLU below. Measured by tests/benchmarks/kernels.cpp (one run, one core, AMD, README "Linear algebra"): one
/// refactorisation at 3 456 equations (the default case's agglomerate) KLU 7.5 ms, UMFPACK 6.3 ms; at 23 820
/// (N = 1000) KLU 0.62 s, UMFPACK 0.12 s; at 240 288 (N = 10^4) UMFPACK 12.4 s, where one KLU factorisation did not
/// end within 6 minutes. Below 10^4 equations the gain is small (0.84x at the default case's size) and the cases'
/// stored answers were made with KLU, so KLU stays there.
constexpr long kUmfpackAutoEquations = 10000;

/// The package that `setting` (klu | umfpack | auto) means for a system of `equations` equations.
inline SparseLu chooseSparseLu(const std::string& setting, const std::string& ordering, long equations) {
  if (setting != "auto") return {setting, ordering};
  const bool umfpack = equations >= kUmfpackAutoEquations && (ordering == "amd" || ordering == "metis");
  return {umfpack ? "umfpack" : "klu", ordering};
}

}  // namespace ibond
