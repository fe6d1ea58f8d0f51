// CSC pattern assembly from dense blocks (see sparse_pattern.hpp).
#include "solver/sparse_pattern.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ibond {

void SparsePattern::addBlock(Index r0, Index nr, Index c0, Index nc) {
  for (Index c = c0; c < c0 + nc; ++c)
    for (Index r = r0; r < r0 + nr; ++r) entries_.emplace_back(c, r);
}

void SparsePattern::finalize() {
  for (Index k = 0; k < n_; ++k) entries_.emplace_back(k, k);
  std::sort(entries_.begin(), entries_.end());
  entries_.erase(std::unique(entries_.begin(), entries_.end()), entries_.end());
  colptr_.assign(n_ + 1, 0);
  rows_.resize(entries_.size());
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    ++colptr_[entries_[k].first + 1];
    rows_[k] = entries_[k].second;
  }
  for (Index c = 0; c < n_; ++c) colptr_[c + 1] += colptr_[c];
  entries_.clear();
  entries_.shrink_to_fit();
}

bool SparsePattern::has(Index row, Index col) const {
  const auto b = rows_.begin() + colptr_[col], e = rows_.begin() + colptr_[col + 1];
  return std::binary_search(b, e, row);
}

SparsePattern SparsePattern::principal(const std::vector<Index>& comps, std::vector<Index>& slots) const {
  const Index m = static_cast<Index>(comps.size());
  std::vector<Index> local(n_, -1);
  for (Index a = 0; a < m; ++a) local[comps[a]] = a;
  std::vector<Index> colptr(m + 1, 0), rows;
  slots.clear();
  for (Index a = 0; a < m; ++a) {  // rows here are sorted and `local` is monotone: so are the sub-pattern's
    const Index c = comps[a];
    for (Index k = colptr_[c]; k < colptr_[c + 1]; ++k)
      if (const Index r = local[rows_[k]]; r >= 0) rows.push_back(r), slots.push_back(k);
    colptr[a + 1] = static_cast<Index>(rows.size());
  }
  return SparsePattern(m, std::move(colptr), std::move(rows));
}

std::vector<Index> SparsePattern::diagonalSlots() const {
  std::vector<Index> d(n_);
  for (Index c = 0; c < n_; ++c) d[c] = slot(c, c);
  return d;
}

Index SparsePattern::slot(Index row, Index col) const {
  const auto b = rows_.begin() + colptr_[col], e = rows_.begin() + colptr_[col + 1];
  const auto it = std::lower_bound(b, e, row);
  if (it == e || *it != row)
    throw std::logic_error("SparsePattern: entry (" + std::to_string(row) + ", " + std::to_string(col) +
                           ") not in the pattern");
  return it - rows_.begin();
}

}  // namespace ibond
