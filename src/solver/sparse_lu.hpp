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

/// solver.sparse_lu = "auto" takes UMFPACK for a factorised matrix of this many equations or more (and when the
/// ordering is one UMFPACK has), KLU below. The factorised matrices are the Schur complements of the integrators'
/// Newton matrices and the event relaxation's fast block (schur_lu.hpp, relaxation.hpp): the particle
/// coordinates (and velocities), denser than the whole system (the default case: 900 equations, 54 entries per
/// column). Measured on 2026-12-23 with the same binary (per factorisation and per solve, from solver_stats.json):
/// the default case (900 equations) KLU 7.4 ms / 0.157 ms, UMFPACK 4.0 ms / 0.126 ms (its event relaxation
/// 7.4 / 3.7 ms); cases/explicit_comparison.toml (inertial, 360 equations) KLU 1.74 ms / 0.048 ms, UMFPACK 1.20 ms
/// / 0.032 ms (L+U 53 640 against 28 035). Earlier, on the whole systems (kernel benchmark, one core): 3 456
/// equations KLU 7.5 ms, UMFPACK 6.3 ms; 23 820 (N = 1000) KLU 0.62 s, UMFPACK 0.12 s; at 240 288 (N = 10^4)
/// UMFPACK 12.4 s, where one KLU factorisation did not end within 6 minutes. Below 300 equations (a few dozen
/// particles) a factorisation costs well under a millisecond with either, and KLU, SUNDIALS' own, stays.
constexpr long kUmfpackAutoEquations = 300;
/// klu_ordering = "auto" takes METIS nested dissection for a factorised matrix of this many equations or more, AMD
/// below. Measured (README "Linear algebra", on the whole systems): with UMFPACK at N = 1000 (23 820 equations, an
/// event-relaxation matrix) L+U 2.94e6 against AMD's 3.34e6, a numeric factorisation 0.148 s against 0.172 s and a
/// solve 2.36 ms against 2.60 ms (the symbolic analysis, once per pattern, 0.148 s against 0.065 s), at N = 10^4
/// 10.7 s and L+U 8.65e7 against 12.4 s and 1.24e8; with KLU at N = 1000, 0.41 s against 0.62 s per
/// factorisation; at the default case's 3 456 equations the two were equal (8.6 against 8.2 ms with KLU). The
/// reduced matrices of N = 1000 have 6 000 equations (above), those of the default case 900 (below).
constexpr long kMetisAutoEquations = 5000;

/// The package that `setting` (klu | umfpack | auto) and the ordering that `ordering` (amd | colamd | natural |
/// metis | auto) mean for a factorised matrix of `equations` equations (see above).
inline SparseLu chooseSparseLu(const std::string& setting, const std::string& ordering, long equations) {
  const bool umfpack =
      setting == "umfpack" || (setting == "auto" && equations >= kUmfpackAutoEquations &&
                               (ordering == "amd" || ordering == "metis" || ordering == "auto"));
  return {umfpack ? "umfpack" : "klu",
          ordering != "auto" ? ordering : equations >= kMetisAutoEquations ? "metis" : "amd"};
}

}  // namespace ibond
