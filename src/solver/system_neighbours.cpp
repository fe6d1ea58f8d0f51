// Neighbour list of the sphere–sphere contact candidates and its rebuild (a root-found event).
//
// Candidates = every bonded pair (candidate index k = bond index; a contact once the bond breaks)
//            + every unbonded pair with surface gap |x_j - x_i| - r_i - r_j < s at the last build (cell list,
//              core/neighbour_list.hpp), s = neighbour_skin_ratio x mean particle radius
//            + every earlier candidate whose contact state would be lost (touching, jkr attached, bridged,
//              thornton_ning plastic history).
// Verlet's criterion: a pair's gap shrinks by at most |dx_i| + |dx_j| since the build, so no pair outside the
// list can come within the range rho of a new contact (0; the dmt tail: vdw_range_m) while m1 + m2 < s - rho,
// m1 >= m2 the two largest displacements of distinct particles since the build. The root
//     g = 1 - ((m1 + m2) / (s - rho))^2
// (one root, decreasing) stops the integrator there and the run rebuilds. (The common form 2 m1 < s - rho is
// the same bound with m2 replaced by m1: it rebuilds when a single particle, a sphere squeezed out of a cascade,
// has moved (s - rho) / 2 while the others stayed; the two-largest form lets it move up to s - rho.) When the
// new list holds the same pairs, only the reference positions move (no layout change; the run still
// re-initialises, simulation.cpp). Otherwise
// pairs that stay candidates keep their touching flags, ContactState, and with hertz_mindlin their slip states,
// stick flags and tangential references; a new candidate starts untouched with u = w = 0.
// Pattern kept (NeighbourChange::Candidates). A new candidate is, by the criterion above, farther apart than its
// contact range at the rebuild, so it exerts no force and has no Jacobian entries until it touches. Without slip
// states (no hertz_mindlin: the layout is the same) and without a range beyond contact (no dmt tail), the rebuild
// keeps the pattern: candidates that left stay in it as explicit zeros, new ones get slots -1 (their blocks are
// left out of the Jacobian), and only the roots and slots are rebuilt. The run then keeps its integrator and event
// relaxer with their symbolic analyses and factorisations (simulation.cpp). Once a candidate without blocks
// touches (its contact root, or within range in an event relaxation: hasUnpatternedContact), the next rebuild
// builds the pattern of the current candidates (NeighbourChange::Pattern). With hertz_mindlin the state layout
// changes (2 slip states per candidate): the old state is mapped into the new one, pattern, slots and roots are
// rebuilt, and the run re-creates the integrator (simulation.cpp).
#include <algorithm>
#include <cmath>

#include "core/neighbour_list.hpp"
#include "solver/system.hpp"
#include "solver/system_slots.hpp"

namespace ibond {
namespace {

using Map3 = Eigen::Map<const Vec3>;
using Key = std::pair<int, int>;

Key key(int i, int j) { return {std::min(i, j), std::max(i, j)}; }

/// new[k] for k in [0, from.size()) from old[from[k]], or fresh(k) when from[k] < 0.
template <class V, class F>
void remap(V& v, const std::vector<int>& from, F&& fresh) {
  V out;
  out.reserve(from.size());
  for (std::size_t k = 0; k < from.size(); ++k) out.push_back(from[k] >= 0 ? v[from[k]] : fresh(int(k)));
  v.swap(out);
}

}  // namespace

double System::twoLargestDisplacementsSinceBuild(const double* y) const {
  double a = 0, b = 0;  // the largest and second largest |x_p - x_p(build)|^2
  for (int p = 0; p < numParticles(); ++p) {
    const double d2 = (Map3(y + Index(p) * D_) - x_built_[p]).squaredNorm();
    if (d2 > a) b = a, a = d2;
    else if (d2 > b) b = d2;
  }
  return std::sqrt(a) + std::sqrt(b);
}

double System::newContactRange() const {
  return ncm_.model == NormalModel::Dmt && ncm_.D0 > 0 && std::isfinite(ncm_.Dmax) ? ncm_.Dmax : 0.0;
}

double System::neighbourRoot(const double* y) const {
  const double m = twoLargestDisplacementsSinceBuild(y) / (skin_ - newContactRange());
  return 1.0 - m * m;
}

bool System::candidateHasState(int k) const {
  const ContactState& s = pair_cs_[k];
  return touching_[2 * numWallContacts() + k] || s.attached || s.bridged || s.unloading ||
         s.delta_max > 0;
}

bool System::pairPatterned(int k) const { return slots_[(bi_.size() + k) * kSlotStride + slotPair(0, 1, 0)] >= 0; }

bool System::hasUnpatternedContact(const double* y) const {
  const int pair0 = 2 * numWallContacts();
  for (int k = 0; k < numPairCandidates(); ++k) {
    if (pairPatterned(k) || !pairInteracts(k)) continue;
    if (touching_[pair0 + k]) return true;
    const double delta = contactDeltaRate({RootKind::PairSwitch, k}, 0.0, y, nullptr).first;  // the pair's overlap
    if (delta > -contactReach(ncm_, pair_law_[k], pair_cs_[k])) return true;
  }
  return false;
}

System::NeighbourChange System::rebuildNeighbours(const double* y, std::vector<double>& y_new) {
  const int np = numParticles(), nb = numBonds(), nc = numPairCandidates();
  std::vector<Vec3> x(np);
  for (int p = 0; p < np; ++p) x[p] = Map3(y + Index(p) * D_);

  // The new unbonded candidates: the fresh list and the old candidates with state, sorted, unique.
  std::vector<Key> want;
  if (!clump_)  // no clump–clump contacts
    for (const Key& ij : pairsWithGapBelowDistance(x, r_, skin_))
      if (!std::binary_search(bonded_pairs_.begin(), bonded_pairs_.end(), ij) && !isRemoved(ij.first) &&
          !isRemoved(ij.second))
        want.push_back(ij);
  std::vector<std::pair<Key, int>> old;  // unbonded old candidates by key
  for (int k = nb; k < nc; ++k) {
    old.emplace_back(key(ci_[k], cj_[k]), k);
    if (candidateHasState(k)) want.push_back(old.back().first);
  }
  std::sort(want.begin(), want.end());
  want.erase(std::unique(want.begin(), want.end()), want.end());
  std::sort(old.begin(), old.end());
  if (want.size() == old.size() &&
      std::equal(want.begin(), want.end(), old.begin(), [](const Key& a, const auto& b) { return a == b.first; })) {
    x_built_ = x;  // the same candidates: only the reference positions of the root move
    if (!hasUnpatternedContact(y)) return NeighbourChange::Same;
    y_new.assign(y, y + n_);
    buildPattern();  // a candidate without blocks touches: complete the pattern
    return NeighbourChange::PatternCompleted;
  }
  std::vector<int> from(nb);  // old index of every new candidate, -1: new
  for (int b = 0; b < nb; ++b) from[b] = b;
  for (const Key& ij : want) {
    const auto it = std::lower_bound(old.begin(), old.end(), std::make_pair(ij, -1));
    from.push_back(it != old.end() && it->first == ij ? it->second : -1);
  }

  // Per-candidate data; the friction references of new candidates from the current state.
  const int pair0 = 2 * numWallContacts();
  std::vector<char> touching(touching_.begin(), touching_.begin() + pair0);
  for (std::size_t k = 0; k < from.size(); ++k) touching.push_back(from[k] >= 0 ? touching_[pair0 + from[k]] : 0);
  touching_.swap(touching);
  remap(ci_, from, [&](int k) { return want[k - nb].first; });
  remap(cj_, from, [&](int k) { return want[k - nb].second; });
  remap(cbond_, from, [](int) { return -1; });
  remap(pair_law_, from, [&](int k) { return pairLaw(ci_[k], cj_[k]); });
  remap(pair_cs_, from, [](int) { return ContactState{}; });
  if (friction_) {
    remap(pair_mindlin_, from, [&](int k) { return pairMindlin(pair_law_[k]); });
    remap(pair_tref_, from, [&](int k) { return freshPairReference(ci_[k], cj_[k], y); });
    remap(pair_stick_, from, [](int) { return char(0); });
    if (rolling_) {
      remap(pair_roll_, from, [&](int k) { return pairRollLaw(ci_[k], cj_[k], pair_mindlin_[k]); });
      remap(pair_hold_, from, [](int) { return char(0); });
    }
  }

  // The state in the new layout (the same layout without slip states).
  const Index old_pair_soff = pair_soff_, old_wall_soff = wall_soff_, old_rig = rig_, old_n = n_;
  const std::vector<Index> old_woff = woff_;
  buildLayout();
  const bool keep_pattern = canKeepPattern() && n_ == old_n;
  std::vector<double>& yn = y_new;
  yn.assign(n_, 0.0);
  std::copy(y, y + Index(np) * D_, yn.begin());
  if (friction_) {
    for (std::size_t k = 0; k < from.size(); ++k)
      if (from[k] >= 0)
        for (int l = 0; l < fs_; ++l) yn[pair_soff_ + fs_ * Index(k) + l] = y[old_pair_soff + fs_ * Index(from[k]) + l];
    if (!pin_law_.empty())
      std::copy(y + old_wall_soff, y + old_wall_soff + 2 * fs_ * Index(np), yn.begin() + wall_soff_);
  }
  if (rig_ >= 0) yn[rig_] = y[old_rig];
  for (int b = 0; b < nb; ++b)
    if (woff_[b] >= 0) std::copy(y + old_woff[b], y + old_woff[b] + law_[b].nw, yn.begin() + woff_[b]);

  buildRoots();
  x_built_ = x;
  if (keep_pattern) {  // the new candidates are not within range (the list was valid), nor in the pattern yet
    buildSlots();
    if (!hasUnpatternedContact(y_new.data())) return NeighbourChange::Candidates;
  }
  buildPattern();
  return NeighbourChange::Pattern;
}

}  // namespace ibond
