// Disjoint sets over 0 .. n-1 (union-find with path halving): the bonded fragments of an agglomerate
// (io/fragments.cpp at the end of a run, solver/system_loose.cpp for the loose fragments during it).
#pragma once
#include <numeric>
#include <vector>

namespace ibond {

struct UnionFind {
  std::vector<int> root;
  explicit UnionFind(int n) : root(n) { std::iota(root.begin(), root.end(), 0); }
  int find(int p) {
    while (root[p] != p) p = root[p] = root[root[p]];  // path halving
    return p;
  }
  void join(int a, int b) { root[find(a)] = find(b); }
};

}  // namespace ibond
