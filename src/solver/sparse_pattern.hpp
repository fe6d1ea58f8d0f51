// Compressed-sparse-column pattern of the system Jacobian, built once per topology from dense blocks.
// Interactions remember the slot (index into the CSC value array) of the first row of each block column, so the
// hot assembly writes values[slot + row] with no search. Diagonal entries are always present (CVODE forms
// I - gamma J in place and needs them).
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

namespace ibond {

using Index = std::int64_t;  // SUNDIALS' sunindextype on Debian (KLU runs as klu_l_*)

class SparsePattern {
 public:
  explicit SparsePattern(Index n = 0) : n_(n) {}
  /// A finalised pattern from CSC arrays (colptr of n + 1 entries; per column sorted rows, the diagonal among them).
  SparsePattern(Index n, std::vector<Index> colptr, std::vector<Index> rows)
      : n_(n), colptr_(std::move(colptr)), rows_(std::move(rows)) {}
  /// Declares a dense block rows [r0, r0 + nr) x cols [c0, c0 + nc). Call before finalize().
  void addBlock(Index r0, Index nr, Index c0, Index nc);
  /// Builds the CSC arrays (adds the diagonal, sorts, removes duplicates).
  void finalize();
  /// Slot of entry (row, col); throws if absent. Build-time only (binary search).
  Index slot(Index row, Index col) const;
  /// Whether entry (row, col) is in the finalised pattern (binary search).
  bool has(Index row, Index col) const;
  /// Slot of the diagonal entry of every column (the integrators subtract c_j or add 1 there).
  std::vector<Index> diagonalSlots() const;
  /// The principal sub-pattern on the components `comps` (sorted, distinct, each < size()): entry (a, b) for every
  /// entry (comps[a], comps[b]) of this pattern; slots[e] receives the slot here of its entry e.
  SparsePattern principal(const std::vector<Index>& comps, std::vector<Index>& slots) const;

  Index size() const { return n_; }
  Index nnz() const { return static_cast<Index>(rows_.size()); }
  const std::vector<Index>& colPtr() const { return colptr_; }
  const std::vector<Index>& rowIdx() const { return rows_; }

 private:
  Index n_;
  std::vector<std::pair<Index, Index>> entries_;  // (col, row) before finalize
  std::vector<Index> colptr_, rows_;
};

}  // namespace ibond
