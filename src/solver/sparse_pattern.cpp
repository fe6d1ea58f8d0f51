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
  // Bucket the entries by column (counting sort, O(nnz)), then sort and deduplicate each column's rows: the CSC of
  // the sorted, unique (col, row) pairs. A global sort of the pairs took 9 % of an explicit peer_yade/n250 run,
  // which rebuilds the pattern at every neighbour-list rebuild with friction (perf, 2026-12-24).
  for (Index k = 0; k < n_; ++k) entries_.emplace_back(k, k);
  std::vector<Index> start(n_ + 1, 0);
  for (const auto& [c, r] : entries_) ++start[c + 1];
  for (Index c = 0; c < n_; ++c) start[c + 1] += start[c];
  rows_.resize(entries_.size());
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (const auto& [c, r] : entries_) rows_[fill[c]++] = r;
  }
  entries_.clear();
  entries_.shrink_to_fit();
  colptr_.assign(n_ + 1, 0);
  Index out = 0;
  for (Index c = 0; c < n_; ++c) {
    const auto b = rows_.begin() + start[c], e = rows_.begin() + start[c + 1];
    std::sort(b, e);
    const auto u = std::unique(b, e);
    for (auto it = b; it != u; ++it) rows_[out++] = *it;  // moves down: out <= start[c] + (it - b)
    colptr_[c + 1] = out;
  }
  rows_.resize(out);
  rows_.shrink_to_fit();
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
