// SparsePattern (src/solver/sparse_pattern.hpp): the CSC arrays that finalize() builds from overlapping dense blocks
// against an independent construction, the sorted set of the declared (col, row) entries plus the diagonal; and the
// slot look-up and the principal sub-pattern on that reference.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <utility>
#include <vector>

#include "solver/sparse_pattern.hpp"

namespace ibond {
namespace {

TEST(SparsePattern, FinalizeIsTheSortedSetOfTheDeclaredEntriesAndTheDiagonal) {
  std::mt19937_64 rng(11);
  for (const Index n : {Index(1), Index(7), Index(60), Index(500)}) {
    SparsePattern pat(n);
    std::set<std::pair<Index, Index>> ref;  // (col, row)
    for (Index k = 0; k < n; ++k) ref.emplace(k, k);
    std::uniform_int_distribution<Index> at(0, n - 1), len(1, std::max<Index>(1, n / 5));
    for (int b = 0; b < 40; ++b) {  // overlapping and repeated blocks, some running to the last row or column
      const Index r0 = at(rng), c0 = at(rng), nr = std::min(len(rng), n - r0), nc = std::min(len(rng), n - c0);
      for (int rep = 0; rep < 1 + b % 2; ++rep) pat.addBlock(r0, nr, c0, nc);
      for (Index c = c0; c < c0 + nc; ++c)
        for (Index r = r0; r < r0 + nr; ++r) ref.emplace(c, r);
    }
    pat.finalize();
    std::vector<Index> colptr(n + 1, 0), rows;
    for (const auto& [c, r] : ref) ++colptr[c + 1], rows.push_back(r);
    for (Index c = 0; c < n; ++c) colptr[c + 1] += colptr[c];
    EXPECT_EQ(pat.colPtr(), colptr) << "n = " << n;
    EXPECT_EQ(pat.rowIdx(), rows) << "n = " << n;
    EXPECT_EQ(pat.nnz(), Index(ref.size()));
    for (const auto& [c, r] : ref) {
      const Index s = pat.slot(r, c);
      EXPECT_EQ(pat.rowIdx()[s], r);
      EXPECT_TRUE(s >= pat.colPtr()[c] && s < pat.colPtr()[c + 1]);
    }
    if (n > 1) {
      EXPECT_EQ(pat.has(n - 1, 0), ref.count({0, n - 1}) > 0);
    }
    // the principal sub-pattern on the even components: the reference's entries between them
    std::vector<Index> comps;
    for (Index k = 0; k < n; k += 2) comps.push_back(k);
    std::vector<Index> slots;
    const SparsePattern sub = pat.principal(comps, slots);
    std::size_t expected = 0;
    for (const auto& [c, r] : ref) expected += c % 2 == 0 && r % 2 == 0;
    EXPECT_EQ(sub.nnz(), Index(expected));
    for (Index a = 0; a < sub.size(); ++a)
      for (Index k = sub.colPtr()[a]; k < sub.colPtr()[a + 1]; ++k) {
        EXPECT_EQ(pat.rowIdx()[slots[k]], comps[sub.rowIdx()[k]]);
        EXPECT_TRUE(ref.count({comps[a], comps[sub.rowIdx()[k]]}));
      }
  }
}

}  // namespace
}  // namespace ibond
