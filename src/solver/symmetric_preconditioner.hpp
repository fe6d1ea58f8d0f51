// A preconditioner for the quasi-static Newton systems by a sparse Cholesky factorisation (CHOLMOD, supernodal on
// the BLAS) of their symmetrised, row-scaled particle block (solver.preconditioner = "symmetric"; issue 5: "CHOLMOD
// ... reducing the Newton system to the position/rotation block ... which makes it symmetric where the laws allow").
//
// The quasi-static rates are a scaled gradient flow, dy/dt = -P grad U (System::symmetricRowScaling), so with the
// block-diagonal L = P^-1 the Schur complement S of IDAS' Newton matrix J - c_j I (schur_lu.hpp) satisfies
// L S = (L S)^T wherever the loads balance, and -L S = Hess U + c_j L is positive definite where the Hessian is
// positive semi-definite. The solver factorises
//   A = -(L S + (L S)^T) / 2 = R^T R   (CHOLMOD supernodal, AMD or METIS ordering by size as the sparse LU's)
// and applies  z = P_S^-1 r = -A^-1 (L r). It is exact at equilibrium and an approximation away from it (the
// loads out of balance make L S unsymmetric by O(grad U)), so it stands only where GMRES runs on the exact operator
// (the IDAS krylov path: ida_integrator.cpp), never as a direct solver. A factorisation that finds A not positive
// definite (a compressed contact's negative geometric stiffness beyond c_j L, a mechanism) falls back to the
// sparse LU of S itself for that setup (exact), counted in fallbacks().
// Measured (README "Linear algebra"): the kernels Factorise|Solve/symmetric_reduced at the scaling templates' start
// states, N = 1 000: 54 against 69 ms per factorisation and 1.06 against 2.48 ms per solve (UMFPACK on S); N = 10^4:
// 2.27 s against 4.59 s and 38 against 78 ms. The N = 1 000 template ran 21 % faster to t = 1.4 s on the same path.
// Tried in the event relaxation too (README): no gain there, not used.
#pragma once
#include <vector>

#include "solver/sparse_lu.hpp"
#include "solver/sundials_handles.hpp"

namespace ibond {

/// The row scaling the preconditioner reads at every setup: 36 values (a row-major 6 x 6 block) per particle, in
/// the particle order of the state (System::symmetricRowScaling); its owner refreshes it before each setup.
struct SymmetricScaling {
  int particles = 0;
  std::vector<double> blocks;
};

/// A SUNLinearSolver on the ns x ns CSC matrices of S's pattern (ns = 6 x particles, rows and columns in particle
/// blocks of 6) as described above; `fallback` is the sparse LU used when A is not positive definite. The scaling
/// is read (copied) at every setup. lastflag: 0, or the fallback's.
LinSolPtr makeSymmetricPreconditioner(SUNMatrix S, const SymmetricScaling* scaling, const SparseLu& fallback,
                                      SUNContext ctx);
/// Setups that fell back to the sparse LU, and nnz(R) of the last setup's Cholesky factor (-1: that setup fell back,
/// or none yet); both -1 for another solver.
long symmetricFallbacks(SUNLinearSolver S);
long symmetricFactorNonzeros(SUNLinearSolver S);

}  // namespace ibond
