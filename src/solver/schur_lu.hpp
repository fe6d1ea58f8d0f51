// The integrators' Newton systems with the bonds' internal variables eliminated before the sparse LU (issue 5:
// "reducing the Newton system to the position/rotation block").
//
// With the state split into the fast components f (particle coordinates and velocities, slip states, rig: the
// leading ns of the layout, System::fastComponents) and the internal variables w of the Maxwell bonds, the Newton
// matrix of either integrator (IDAS c_j I - J, CVODES I - gamma J) is
//   M = [A B; C W],  W diagonal (dw_k/dt = (u_k - w_k) / tau_k depends on w_k alone),
// and M x = b is solved through its Schur complement:
//   S = A - B W^-1 C,   S x_f = b_f - B W^-1 b_w,   x_w = W^-1 (b_w - C x_f).
// S has the pattern of A (the rows of B and the columns of C of one bond's variables are its two particles',
// already coupled in A); it is formed entry by entry in the sparse LU's CSC array at every setup (per internal
// variable, |B_k| |C_k| = 12 x 12 products for a Maxwell mode) and factorised by the chosen sparse LU
// (solver.sparse_lu); B (by columns) and C (by rows) are copied compactly at the setup, so that a solve streams
// through them (with them scattered in M's array, a solve through S cost 3.04 ms against 2.47 ms for the whole
// matrix at N = 1 000; compact, 2.37 ms against 2.59 ms, README "Linear algebra"). The reduction needs a diagonal
// W: a model with coupled internal variables (Burgers) keeps the whole system (schurApplies).
#pragma once
#include "solver/sparse_lu.hpp"
#include "solver/sundials_handles.hpp"
#include "solver/symmetric_preconditioner.hpp"

namespace ibond {

/// Whether the trailing block [ns, n) of the pattern is diagonal and not empty (the reduction applies).
bool schurApplies(const SparsePattern& p, Index ns);
/// A direct SUNLinearSolver for the n x n CSC matrices of A's pattern (schurApplies(pattern, ns) must hold) that
/// factorises the Schur complement S by the sparse LU `lu` and solves M x = b through it (see above). A W entry
/// of zero at a setup is a recoverable factorisation failure, as a zero pivot. lastflag: the inner LU's.
/// With `symmetric`, S is factorised by the symmetric preconditioner instead (symmetric_preconditioner.hpp; `lu` its
/// fallback): the solve is then an approximation, for a GMRES preconditioner only.
LinSolPtr makeSchurLu(SUNMatrix A, Index ns, const SparseLu& lu, SUNContext ctx,
                      const SymmetricScaling* symmetric = nullptr);
/// The integrators' direct solver of M: makeSchurLu from schur_from > 0 on, makeSparseLu(y, A, lu) for 0.
LinSolPtr makeNewtonLu(N_Vector y, SUNMatrix A, Index schur_from, const SparseLu& lu, SUNContext ctx,
                       const SymmetricScaling* symmetric = nullptr);
/// The inner sparse LU of a makeSchurLu solver (the factor of S, for its size in Timers); null for another solver.
SUNLinearSolver schurInnerSolver(SUNLinearSolver S);
/// The matrix S that solver factorises; null for another solver.
SUNMatrix schurReducedMatrix(SUNLinearSolver S);

}  // namespace ibond
