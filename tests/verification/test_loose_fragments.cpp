// Loose-fragment removal (solver.loose_fragment_max_particles with solver.remove_loose_particles;
// System::looseUnloadedParticles and retireBondsWithin, system_loose.cpp; the run's bookkeeping in simulation.cpp).
// A loose fragment is a set of at most that many particles joined by intact bonds and bonded to nothing else; it
// leaves, with the bonds inside it, once at most one of its contacts with the rest is loaded, as a loose particle
// does. SI units.
// 1. Which fragments are loose, at fixed states (no run): a vertical bonded dimer standing on the pin face beside
//    a bonded column (4 particles), the plate above the dimer apart, is loose for a limit of 2 and not for 1 (a
//    bonded particle is not loose on its own); with the plate pressing it too (two loaded contacts, wedged) it is
//    not loose; a bonded trimer is not loose for a limit of 2 and loose for 3; its members come back together.
//    The largest fragment (the specimen) is never loose: the dimer alone stays for any limit.
// 2. A rattling dimer (bonded, standing on the pin face beside a bonded 3-sphere column between pin and plate:
//    one loaded contact) is removed at the start with a limit of 2. The run equals the run of the column alone:
//    plate force within 1e-5 of its peak at every sample (measured 2.0e-6 at rtol 1e-9; the removed particles stay
//    in the state vector at rest, so the WRMS norms of the Newton and error tests differ from the run without
//    them). Both members are logged as removed with target "fragment" at t = 0. The dimer's bond is not broken (no
//    break time, no breakage event) and is still counted intact (intact_bonds = 3 at the end: the column's two and
//    the dimer's). With the limit at 1 (the default) nothing is removed.
// 3. A dimer A-B freed by a breakage: a prescribed sphere P pulls A (bonded to P, -x at constant speed) into a
//    cradle of two fixed spheres (test_loose_particles.cpp, test 2), with B bonded to A on its far side, and a
//    bonded trimer at rest far away as the largest fragment (the specimen, which never leaves). P-A breaks in
//    tension; the event relaxation pushes the dimer, now a loose fragment, out of the cradle at the event time,
//    where it leaves unloaded with its bond A-B (removed energy < 1e-9 of the contact energy the dimer had: the
//    bond carried no load). The energy balance, which misses only P's prescribed work before the breakage, stays
//    constant after it within 1e-3 of that contact energy. With the limit at 1 the dimer stays.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "solver/simulation.hpp"
#include "solver/system.hpp"
#include "tests/verification/loose_removal_setups.hpp"

namespace ibond {
namespace {

using namespace loose_removal_test;

/// A vertical dimer on the pin face (z = -R: its lower sphere overlaps it by 0.01 R) and, when trimer, a third
/// sphere bonded on top; the plate at plate_z; with column, a bonded column of 4 spheres at x = 10 R beside it
/// (resting on the pin face, apart from a plate above z = 6 R).
System standingChain(bool trimer, double plate_z, bool column = true) {
  SystemConfig c = wallConfig();
  c.pin.top_z_m = -kR;
  c.plate_z0_m = plate_z;
  Agglomerate a;
  a.particles = {{1, Vec3(0, 0, -0.01 * kR), kR}, {2, Vec3(0, 0, 1.99 * kR), kR}};
  a.bonds = {{0, 1, 0.5 * kR}};
  if (trimer) {
    a.particles.push_back({3, Vec3(0, 0, 3.99 * kR), kR});
    a.bonds.push_back({1, 2, 0.5 * kR});
  }
  if (column) {
    const int first = static_cast<int>(a.particles.size());
    for (int k = 0; k < 4; ++k) a.particles.push_back({10 + k, Vec3(10 * kR, 0, 2 * k * kR), kR});
    for (int k = 0; k < 3; ++k) a.bonds.push_back({first + k, first + k + 1, 0.5 * kR});
  }
  return System(a, c);
}

std::vector<int> looseAt(const System& sys, int max_fragment) {
  std::vector<double> y(sys.size());
  sys.initialState(y.data());
  return sys.looseUnloadedParticles(0.0, y.data(), max_fragment);
}

TEST(LooseFragments, AFragmentIsLooseWhenSmallEnoughAndAtMostOnceLoaded) {
  const System apart = standingChain(false, 10 * kR);
  EXPECT_EQ(looseAt(apart, 2), (std::vector<int>{0, 1}));
  EXPECT_TRUE(looseAt(apart, 1).empty());
  const System wedged = standingChain(false, 2.98 * kR);  // the plate overlaps the upper sphere by 0.01 R
  EXPECT_TRUE(looseAt(wedged, 2).empty());
  const System trimer = standingChain(true, 10 * kR);
  EXPECT_TRUE(looseAt(trimer, 2).empty());
  EXPECT_EQ(looseAt(trimer, 3), (std::vector<int>{0, 1, 2}));
  const System alone = standingChain(false, 10 * kR, /*column=*/false);
  EXPECT_TRUE(looseAt(alone, 2).empty());
  EXPECT_TRUE(looseAt(alone, 1000).empty());
}

/// Three bonded spheres stacked on the pin face (z = -R) under the plate (z = 5R), the largest fragment; optionally
/// a bonded vertical dimer beside them on the pin face, its lower sphere overlapping it by 0.01 R, its upper one
/// apart from the plate.
Agglomerate columnWithDimer(bool dimer) {
  Agglomerate a;
  a.particles = {{1, Vec3(0, 0, 0), kR}, {2, Vec3(0, 0, 2 * kR), kR}, {5, Vec3(0, 0, 4 * kR), kR}};
  a.bonds = {{0, 1, 0.5 * kR}, {1, 2, 0.5 * kR}};
  if (dimer) {
    a.particles.push_back({3, Vec3(2.5 * kR, 0, -0.01 * kR), kR});
    a.particles.push_back({4, Vec3(2.5 * kR, 0, 1.9 * kR), kR});
    a.bonds.push_back({3, 4, 0.5 * kR});
  }
  return a;
}

RunResult runColumn(bool dimer, int max_fragment) {
  SystemConfig c = wallConfig();
  c.pin.top_z_m = -kR;
  c.plate_z0_m = 5 * kR;
  System sys(columnWithDimer(dimer), c);
  const double v = 1e-5, d = 0.01 * kR;
  return runSimulation(sys, {{"load", 0.0, d / v, 0.0, v}}, removalSettings(true, max_fragment));
}

TEST(LooseFragments, ARattlingDimerRemovedAtTheStartIsAsIfItWereNeverThere) {
  const RunResult with = runColumn(true, 2), without = runColumn(false, 2), kept = runColumn(true, 1);
  ASSERT_EQ(with.samples.size(), without.samples.size());
  const auto [peak, worst] = plateForceDifference(with, without);
  std::cout << "[fragments] dimer removed vs never there: peak plate force " << peak << " N, largest difference "
            << worst / peak << " of it\n";
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(worst, 1e-5 * peak);
  EXPECT_EQ(with.removed_particles, 2);
  EXPECT_EQ(kept.removed_particles, 0);
  for (long id : {3, 4})
    EXPECT_EQ(std::count_if(with.events.begin(), with.events.end(),
                            [&](const EventRecord& e) {
                              return e.kind == "particle_removed" && e.id_a == id && e.target == "fragment" &&
                                     e.t == 0.0;
                            }),
              1);
  EXPECT_TRUE(std::isnan(with.bond_break_time[2]));
  EXPECT_EQ(std::count_if(with.events.begin(), with.events.end(),
                          [](const EventRecord& e) { return e.isBondBreakage(); }),
            0);
  EXPECT_EQ(with.samples.back().m.intact_bonds, 3);
  EXPECT_EQ(kept.samples.back().m.intact_bonds, 3);
}

struct FreedDimer {
  RunResult r;
  double tb = 0, e_freed = 0, balance_drift = 0;
  std::vector<double> removed_at;  // of A and B
  bool a_removed = false, b_removed = false, ab_intact = false;
};

/// Test 3's run with the given limit: the cradle of loose_removal_setups.hpp, B (index 4) bonded to A (bond 1) on
/// its far side, and a free bonded trimer (indices 5-7) far away.
FreedDimer freedDimer(int max_fragment) {
  CradleSetup setup = cradleSetup();
  Agglomerate& a = setup.agglomerate;
  a.particles.push_back({5, a.particles[1].x + Vec3(2 * kR, 0, 0), kR});
  a.bonds.push_back({1, 4, 0.5 * kR});
  for (int k = 0; k < 3; ++k) a.particles.push_back({6 + k, Vec3(40 * kR + 2 * k * kR, 0, 0), kR});
  a.bonds.push_back({5, 6, 0.5 * kR});
  a.bonds.push_back({6, 7, 0.5 * kR});
  prescribeCradle(setup);
  System sys(a, setup.config);
  FreedDimer out;
  out.r = runSimulation(sys, cradleProtocol(), removalSettings(true, max_fragment));
  const RunResult& r = out.r;
  EXPECT_EQ(r.bond_break_mode[0], "tensile");
  out.tb = r.bond_break_time[0];
  for (const EventRecord& e : r.events)
    if (e.kind == "particle_removed") out.removed_at.push_back(e.t);
  out.a_removed = sys.isRemoved(1);
  out.b_removed = sys.isRemoved(4);
  out.ab_intact = sys.bondIntact(1) && std::isnan(r.bond_break_time[1]);
  const BalanceAfterBreakage b = balanceAfterBreakage(r, out.tb);
  out.e_freed = b.e_freed;
  out.balance_drift = b.drift;
  EXPECT_TRUE(b.any_after);
  return out;
}

TEST(LooseFragments, ADimerFreedByABreakageLeavesWithItsBond) {
  const FreedDimer f = freedDimer(2);
  ASSERT_FALSE(std::isnan(f.tb));
  const double removed = f.r.samples.back().removed_energy;
  std::cout << "[fragments] P-A broke at t = " << f.tb << " s; removals at";
  for (double t : f.removed_at) std::cout << " " << t;
  std::cout << " s; removed energy " << removed << " J against " << f.e_freed
            << " J of contact energy before the breakage; balance drift after it " << f.balance_drift << " J\n";
  ASSERT_EQ(f.removed_at.size(), 2u);
  EXPECT_EQ(f.removed_at[0], f.tb);
  EXPECT_EQ(f.removed_at[1], f.tb);
  EXPECT_TRUE(f.a_removed);
  EXPECT_TRUE(f.b_removed);
  EXPECT_TRUE(f.ab_intact);
  EXPECT_EQ(f.r.samples.back().m.intact_bonds, 3);  // A-B and the trimer's two
  EXPECT_GT(f.e_freed, 0.0);
  EXPECT_LT(removed, 1e-9 * f.e_freed);
  EXPECT_LT(f.balance_drift, 1e-3 * f.e_freed);
  EXPECT_EQ(f.r.samples.back().m.contacts, 0);
  // With the limit at 1 the dimer is bonded, so it stays.
  const FreedDimer kept = freedDimer(1);
  EXPECT_TRUE(kept.removed_at.empty());
  EXPECT_FALSE(kept.a_removed);
}

}  // namespace
}  // namespace ibond
