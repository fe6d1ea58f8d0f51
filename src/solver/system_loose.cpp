// Loose-particle removal (solver.remove_loose_particles; the run decides when, simulation.cpp).
//
// A loose particle is one without an intact bond: a rattler of the generated packing (no neighbour within the bond
// gap) or a primary particle whose last bond has broken. With frictionless contacts it is a mechanism: held only
// by normal contact forces, it is squeezed out between the pin and the fragments, and in the quasi-static mode
// (dx/dt = F / c, system.hpp) it moves on the drag time scale, so each of its contact changes is a kink that the
// Newton iteration has to converge across. Measured on the N = 1000 agglomerate of the scaling benchmark (README,
// "Loose particles"): four free particles on the pin took part in 666 of the 867 contact events of the first 0.58 s.
// The run takes a loose particle out once it is also unloaded: at most one contact overlapping by more than
// kLoadedOverlap = 1e-6 of its length scale, since a frictionless contact alone holds no force in equilibrium
// (looseUnloadedParticles; checked at the start, after every breakage, contact release, re-initialisation and
// step). It counts overlaps, not the touching flags, because an event relaxation leaves a pushed-out sphere grazing
// its neighbours at delta ~ 0+, still flagged as touching. A loose particle wedged between two or more bodies stays
// until it is squeezed out: removed while loaded, it would take the load it carries (measured on the default case
// with removal at the breakage itself: 7.7 % of the plate work left with the removed particles, and the force at
// the end of the reload was 0.32 mN against 5.3 mN). removeParticle takes such a particle out of the mechanics:
//   - its state rows become those of a prescribed particle at rest: dx/dt = 0, dg/dt = 0 (Jacobian rows zero),
//     so the layout, pattern and symbolic analysis are unchanged;
//   - its pin, plate and sphere–sphere contacts end: touching flags apart, ContactState cleared; the loads,
//     Jacobian, roots (constant +1), contact-state syncs and the neighbour list (no new pair) skip it.
// The stored energy it takes is the caller's to book (Sample::removed_energy).
// Friction (hertz_mindlin, or linear_spring_dashpot with friction_coefficient > 0): the rule is the same, since a
// single contact force, frictional or not, holds no body in equilibrium either (with rolling resistance a single
// contact moment neither); a body held by two contacts is a two-force body, which friction can jam (both forces
// along the chord between the contact points, inside both cones), and it stays as any twice-loaded body does. The
// removed particle's contacts are inactive in system_friction.cpp (System::pairInteracts, and !isRemoved for its
// pin and plate contacts): no tangential load, and out of contact their slip states follow u as any other's.
// Loose fragments (solver.loose_fragment_max_particles = K > 1): after the cascades, small bonded fragments (2-5
// particles) are the same mechanism as a loose particle, rocking and sliding on their frictionless contacts (on the
// N = 1000 scaling template the contacts that switched most often after the peak, up to 106 times in 0.7 s, were of
// such fragments; README "Loose particles"). A fragment of 2 to K particles joined by intact bonds, smaller than the
// largest fragment (the specimen), leaves by the same rule: once at most one of its contacts with anything outside
// it is loaded (a single frictionless contact force holds no rigid body in equilibrium either; contacts between
// its own members are internal). retireBondsWithin takes its bonds out with it: dead to the mechanics like broken
// ones (no load, Jacobian block, root or Maxwell rate), but not broken (no breakage event or time; counted intact
// in Measures::intact_bonds and in the fragment summary), their stored energy booked with the removal.
#include <algorithm>
#include <stdexcept>

#include "core/union_find.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {
using Map3 = Eigen::Map<const Vec3>;
}  // namespace

int System::intactBonds(int p) const {
  int n = 0;
  for (int b = 0; b < numBonds(); ++b) n += alive_[b] && (bi_[b] == p || bj_[b] == p);
  return n;
}

std::vector<int> System::looseUnloadedParticles(double t, const double* y, int max_fragment) const {
  // Called after every step: the fragments over the intact bonds first, and the contact geometry only when one is
  // small enough (most steps of a run have none).
  const int np = numParticles();
  if (np == 0) return {};
  UnionFind uf(np);
  for (int b = 0; b < numBonds(); ++b)
    if (alive_[b]) uf.join(bi_[b], bj_[b]);
  std::vector<int> root(np), size(np, 0);
  for (int p = 0; p < np; ++p) ++size[root[p] = uf.find(p)];
  // Per fragment root: a candidate. A single particle always is (the rule of max_fragment = 1, even where every
  // fragment is a single particle); a larger fragment when it has at most max_fragment particles and is smaller
  // than the largest fragment (the specimen never leaves).
  const int largest = *std::max_element(size.begin(), size.end());
  std::vector<char> loose(np, 0);
  for (int p = 0; p < np; ++p) {
    const int s = size[root[p]];
    loose[root[p]] = s == 1 || (s <= max_fragment && s < largest);
  }
  for (int p = 0; p < np; ++p)
    if (isPrescribed(p)) loose[root[p]] = 0;  // removed already, or driven: not a free fragment
  bool any = false;
  for (int p = 0; p < np; ++p) any = any || loose[root[p]];
  if (!any) return {};
  std::vector<int> loaded(np, 0);  // per fragment root: contacts with the rest overlapping by more than kLoadedOverlap
  for (int k = 0; k < numPairCandidates(); ++k) {
    const int i = ci_[k], j = cj_[k], ri = root[i], rj = root[j];
    if (!(loose[ri] || loose[rj]) || ri == rj || !pairInteracts(k)) continue;  // a pair within a fragment: internal
    const double L = r_[i] + r_[j];
    const double overlap = (L - (Map3(y + Index(j) * D_) - Map3(y + Index(i) * D_)).norm()) / L;
    if (overlap > kLoadedOverlap) ++loaded[ri], ++loaded[rj];
  }
  if (!pin_law_.empty() && !clump_)
    for (int p = 0; p < np; ++p) {
      if (!loose[root[p]]) continue;
      const Map3 x(y + Index(p) * D_);
      const auto pin = pinContact<double>(x, r_[p], pin_.center_x_m, pin_.center_y_m, pin_.radius_m, pinTopZ(y));
      loaded[root[p]] += pin.delta / r_[p] > kLoadedOverlap;
      loaded[root[p]] += plateContact<double>(x, r_[p], plateZ(t)).delta / r_[p] > kLoadedOverlap;
    }
  std::vector<int> out;
  for (int p = 0; p < np; ++p)
    if (loose[root[p]] && loaded[root[p]] <= 1) out.push_back(p);
  return out;
}

int System::retireBondsWithin(const std::vector<int>& ps) {
  std::vector<char> in(numParticles(), 0);
  for (int p : ps) in[p] = 1;
  int n = 0;
  for (int b = 0; b < numBonds(); ++b) {
    if (!alive_[b] || !in[bi_[b]] || !in[bj_[b]]) continue;
    if (retired_.empty()) retired_.assign(numBonds(), 0);
    alive_[b] = 0;  // from here on a dead bond to loads, Jacobian, roots and Maxwell rates
    retired_[b] = 1;
    ++n;
  }
  return n;
}

std::vector<RootId> System::removeParticle(int p) {
  if (clump_) throw std::logic_error("removeParticle: a clump is one rigid body without bonds");
  if (p < 0 || p >= numParticles()) throw std::logic_error("removeParticle: no particle " + std::to_string(p));
  if (intactBonds(p) > 0) throw std::logic_error("removeParticle: particle " + std::to_string(p) + " has intact bonds");
  if (isPrescribed(p)) throw std::logic_error("removeParticle: particle " + std::to_string(p) + " is prescribed");
  const int np = numParticles(), nwc = numWallContacts();
  if (removed_.empty()) removed_.assign(np, 0);
  if (prescribed_.empty()) prescribed_.assign(np, 0), pv_.assign(np, Vec3::Zero()), pw_.assign(np, Vec3::Zero());
  removed_[p] = 1;
  prescribed_[p] = 1;
  pv_[p].setZero();
  pw_[p].setZero();
  std::vector<RootId> ended;
  auto end = [&](int slot, RootId id, ContactState& cs) {
    if (touching_[slot]) ended.push_back(id);
    touching_[slot] = 0;
    cs = ContactState{};
  };
  if (!pin_law_.empty()) {
    end(p, {RootKind::PinContact, p}, pin_cs_[p]);
    end(nwc + p, {RootKind::PlateContact, p}, plate_cs_[p]);
  }
  for (int k = 0; k < numPairCandidates(); ++k)
    if (ci_[k] == p || cj_[k] == p) end(2 * nwc + k, {RootKind::PairContact, k}, pair_cs_[k]);
  return ended;
}

std::vector<int> removeLooseParticles(System& sys, double t, const double* y, int max_fragment) {
  const std::vector<int> loose = sys.looseUnloadedParticles(t, y, max_fragment);
  sys.retireBondsWithin(loose);
  for (int p : loose) sys.removeParticle(p);
  return loose;
}

}  // namespace ibond
