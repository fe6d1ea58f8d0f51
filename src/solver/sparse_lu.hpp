// The sparse direct solver of the Newton systems (solver.sparse_lu, solver.klu_ordering): KLU (left-looking sparse
// LU, SUNDIALS' SUNLinSol_KLU; the default) or UMFPACK (multifrontal LU on BLAS-3, solver/umfpack_solver.hpp), each
// with a fill-reducing ordering. Every factorisation in ibond goes through one of these: the integrators' direct
// solves, the GMRES preconditioner and the event relaxation.
#pragma once
#include <string>

namespace ibond {

struct SparseLu {
  std::string package = "klu";  ///< klu | umfpack
  std::string ordering = "amd";  ///< klu: amd | colamd | natural | metis; umfpack: amd | metis (never "auto")
};

/// solver.sparse_lu = "auto" takes UMFPACK from this many equations on (and when the ordering is one UMFPACK has),
/// KLU below. Measured by tests/benchmarks/kernels.cpp (one run, one core, AMD, README "Linear algebra"): one
/// refactorisation at 3 456 equations (the default case's agglomerate) KLU 7.5 ms, UMFPACK 6.3 ms; at 23 820
/// (N = 1000) KLU 0.62 s, UMFPACK 0.12 s; at 240 288 (N = 10^4) UMFPACK 12.4 s, where one KLU factorisation did not
/// end within 6 minutes. Below 10^4 equations the gain is small (0.84x at the default case's size) and the cases'
/// stored answers were made with KLU, so KLU stays there.
constexpr long kUmfpackAutoEquations = 10000;

/// The package that `setting` (klu | umfpack | auto) and the ordering that `ordering` (amd | colamd | natural |
/// metis | auto) mean for a system of `equations` equations. ordering auto: METIS nested dissection from
/// kUmfpackAutoEquations equations on, AMD below, with either package. Measured (README "Linear algebra"): with
/// UMFPACK at N = 1000 (23 820 equations, an event-relaxation matrix) L+U 2.94e6 against AMD's 3.34e6, a numeric
/// factorisation 0.148 s against 0.172 s and a solve 2.36 ms against 2.60 ms (the symbolic analysis, once per
/// pattern, 0.148 s against 0.065 s), at N = 10^4 10.7 s and L+U 8.65e7 against 12.4 s and 1.24e8; with KLU at
/// N = 1000, 0.41 s against 0.62 s per factorisation; at the default case's 3 456 equations the two are equal
/// (8.6 against 8.2 ms with KLU) and the cases' stored answers were made with AMD.
inline SparseLu chooseSparseLu(const std::string& setting, const std::string& ordering, long equations) {
  const bool large = equations >= kUmfpackAutoEquations;
  const bool umfpack =
      setting == "umfpack" ||
      (setting == "auto" && large && (ordering == "amd" || ordering == "metis" || ordering == "auto"));
  return {umfpack ? "umfpack" : "klu", ordering != "auto" ? ordering : large ? "metis" : "amd"};
}

}  // namespace ibond
