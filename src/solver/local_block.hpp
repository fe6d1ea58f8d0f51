// A principal sub-system of the event relaxation's Newton matrix, for its local phase (relaxation.hpp).
//
// After one bond breaks, the residual of the equilibrium is large only at the bond's two particles; the far field
// is in equilibrium to far below the tolerance. The local phase relaxes the active components A (those seeds and
// the components within `layers` steps of the matrix graph, one step crossing one bond or contact) with the
// others held:
//   (I - dtau J)_AA delta_A = dtau f_A,   delta_I = 0,
// a system of a few hundred equations instead of the whole agglomerate's. Its nonlinear work (the contact onsets,
// the new load path around the broken bond) is then done on a cheap factorisation; the global phase after it
// converges the far-field response (relaxation.hpp: with the step-size test that comes with this phase).
#pragma once
#include <vector>

#include "solver/sparse_pattern.hpp"
#include "solver/sundials_handles.hpp"

namespace ibond {

/// The components k < ns reachable from `seeds` in at most `layers` steps of the graph of the pattern (entries
/// (r, c) with r, c < ns; the Maxwell rows k >= ns are not crossed), sorted.
std::vector<Index> dilateComponents(const SparsePattern& p, Index ns, const std::vector<Index>& seeds, int layers);

class LocalBlock {
 public:
  /// comps: sorted, distinct, each < p.size(). The factorisation and solve times are booked in `timers`.
  LocalBlock(const SparsePattern& p, std::vector<Index> comps, SUNContext ctx, Timers* timers);
  LocalBlock(const LocalBlock&) = delete;
  LocalBlock& operator=(const LocalBlock&) = delete;

  const std::vector<Index>& components() const { return comps_; }
  /// dtau of the kept factorisation (0 before the first).
  double dtau() const { return dtau_; }
  /// Factorises (I - dtau J)_AA; jac: the CSC values of the full Jacobian on the pattern p.
  void factor(const double* jac, double dtau);
  /// x (full length) <- (I - dtau J)_AA^-1 x_A on the active components, 0 on the others.
  void solve(double* x);

 private:
  Index n_;  // full system size
  std::vector<Index> comps_;
  std::vector<Index> slots_;  // per entry of the sub-matrix: its slot in the full pattern
  std::vector<char> diag_;    // per entry: on the diagonal
  VectorPtr x_, b_;
  MatrixPtr A_;
  LinSolPtr ls_;
  double dtau_ = 0;
};

}  // namespace ibond
