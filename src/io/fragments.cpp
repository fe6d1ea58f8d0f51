// Fragments at the end of a run (fragments.hpp): union-find over the intact bonds; the contacts between fragments
// by a backward sweep over the events, which puts each bond broken after a contact's time back before the contact
// is looked at (bonds only break, so the fragments at time t are the components over the bonds intact at t).
#include "io/fragments.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "core/union_find.hpp"
#include "solver/system.hpp"

namespace ibond {

FragmentSummary fragmentSummary(const System& sys, const std::vector<EventRecord>& events) {
  const int np = sys.numParticles();
  UnionFind uf(np);
  for (int b = 0; b < sys.numBonds(); ++b)
    if (sys.bondIntact(b)) {  // alive, or retired with a removed fragment
      const auto [i, j] = sys.bondEnds(b);
      uf.join(i, j);
    }
  std::vector<int> size(np, 0);
  for (int p = 0; p < np; ++p) ++size[uf.find(p)];
  FragmentSummary f;
  for (int p = 0; p < np; ++p)
    if (size[p] > 0) {
      ++f.count;
      f.largest_particles = std::max(f.largest_particles, size[p]);
      f.single_particles += size[p] == 1;
    }
  std::unordered_map<long, int> index;
  const std::vector<long>& ids = sys.particleIds();
  for (int p = 0; p < np; ++p) index[ids[p]] = p;
  // Backward in time; at equal times the contacts first (a contact logged with a breakage came after it).
  std::vector<std::size_t> order(events.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (events[a].t != events[b].t) return events[a].t > events[b].t;
    return !events[a].isBondBreakage() && events[b].isBondBreakage();
  });
  for (const std::size_t k : order) {
    const EventRecord& e = events[k];
    if (e.isBondBreakage() && e.id_a >= 0 && e.id_a < sys.numBonds()) {
      const auto [i, j] = sys.bondEnds(int(e.id_a));
      uf.join(i, j);  // intact before its breakage
    } else if (e.kind == "contact_on" && e.target == "particle") {
      const auto a = index.find(e.id_a), b = index.find(e.id_b);
      if (a != index.end() && b != index.end() && uf.find(a->second) != uf.find(b->second))
        ++f.contacts_between_fragments;
    }
  }
  return f;
}

}  // namespace ibond
