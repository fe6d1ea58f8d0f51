// Fragments at the end of a run (fragments.hpp): union-find over the intact bonds.
#include "io/fragments.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "solver/system.hpp"

namespace ibond {

FragmentSummary fragmentSummary(const System& sys, const std::vector<EventRecord>& events) {
  const int np = sys.numParticles();
  std::vector<int> root(np);
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](int p) {
    while (root[p] != p) p = root[p] = root[root[p]];  // path halving
    return p;
  };
  for (int b = 0; b < sys.numBonds(); ++b)
    if (sys.bondAlive(b)) {
      const auto [i, j] = sys.bondEnds(b);
      root[find(i)] = find(j);
    }
  std::vector<int> size(np, 0);
  for (int p = 0; p < np; ++p) ++size[find(p)];
  FragmentSummary f;
  for (int p = 0; p < np; ++p)
    if (size[p] > 0) ++f.count, f.largest_particles = std::max(f.largest_particles, size[p]), f.single_particles += size[p] == 1;
  std::unordered_map<long, int> index;
  const std::vector<long>& ids = sys.particleIds();
  for (int p = 0; p < np; ++p) index[ids[p]] = p;
  for (const EventRecord& e : events) {
    if (e.kind != "contact_on" || e.target != "particle") continue;
    const auto a = index.find(e.id_a), b = index.find(e.id_b);
    if (a != index.end() && b != index.end() && find(a->second) != find(b->second)) ++f.contacts_between_fragments;
  }
  return f;
}

}  // namespace ibond
