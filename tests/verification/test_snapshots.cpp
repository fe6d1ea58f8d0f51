// Particle snapshots (RunSettings::snapshots_per_segment, simulation.cpp; io/snapshots.hpp). SI units.
// 1. The cradle of loose_removal_setups.hpp (P pulls A by a bond into a cradle S, Q; the bond breaks, A is pushed
//    out and removed at the event), with 8 snapshots: the start and 8 evenly spaced times, t_k = 0.005 k s. Each
//    holds the particles present and the bonds intact at its time against the run's own records (the bond's
//    breakage time, A's particle_removed event): before the breakage P, A, S, Q and the bond, between breakage and
//    removal (none here: A leaves at the event) the four without the bond, after the removal three. The positions
//    are the state's: P, prescribed at -1e-6 m/s from the origin, is at (-1e-6 t, 0, 0) within 1e-12 of the radius
//    (the prescribed motion is exact in the state, not integrated), and S, Q stay at their input positions.
// 2. The fragments of a snapshot are the connected components over its bonds, numbered by size (0 the largest),
//    ties by the smallest particle index: particles 0-3 with bonds 2-3 give 2, 3 -> 0, then 0 -> 1, 1 -> 2.
// 3. The .vtp text declares as many points, vertices and lines as the snapshot holds, and its field data the time.
// The files themselves are read by an XML parser and checked against force_displacement.csv and
// final_particles.csv in the CTest test snapshots.titania_pin_short (tests/check_snapshots.py).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "io/snapshots.hpp"
#include "tests/verification/loose_removal_setups.hpp"

namespace ibond {
namespace {

using namespace loose_removal_test;

TEST(Snapshots, HoldTheParticlesAndBondsPresentAtTheirTimes) {
  CradleSetup setup = cradleSetup();
  prescribeCradle(setup);
  System sys(setup.agglomerate, setup.config);
  RunSettings rs = removalSettings(true);
  rs.snapshots_per_segment = 8;
  const RunResult r = runSimulation(sys, cradleProtocol(), rs);
  const double tb = r.bond_break_time[0];
  const auto removal = std::find_if(r.events.begin(), r.events.end(),
                                    [](const EventRecord& e) { return e.kind == "particle_removed"; });
  ASSERT_FALSE(std::isnan(tb));
  ASSERT_NE(removal, r.events.end());
  ASSERT_EQ(removal->id_a, 2);  // A
  ASSERT_EQ(r.snapshots.size(), 9u);
  int before = 0, after = 0;
  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const Snapshot& s = r.snapshots[k];
    EXPECT_NEAR(s.t, 0.005 * double(k), 1e-15);
    const bool removed = s.t >= removal->t;
    const std::vector<int> expected = removed ? std::vector<int>{0, 2, 3} : std::vector<int>{0, 1, 2, 3};
    EXPECT_EQ(s.particles, expected) << "t = " << s.t;
    EXPECT_EQ(s.bonds.size(), s.t < tb ? 1u : 0u) << "t = " << s.t;
    ASSERT_EQ(s.positions.size(), 3 * expected.size());
    EXPECT_NEAR(s.positions[0], -1e-6 * s.t, 1e-12 * kR);  // P
    EXPECT_NEAR(s.positions[1], 0.0, 1e-12 * kR);
    for (std::size_t m = 1; m < expected.size(); ++m) {
      const int p = expected[m];
      if (p == 1) continue;  // A moves with the pull
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(s.positions[3 * m + a], setup.agglomerate.particles[p].x[a], 1e-12 * kR) << "particle " << p;
    }
    (removed ? after : before) += 1;
  }
  EXPECT_GT(before, 0);  // both phases are sampled
  EXPECT_GT(after, 0);
}

TEST(Snapshots, NumberTheFragmentsBySize) {
  Snapshot s;
  s.particles = {0, 1, 2, 3};
  s.bonds = {{2, 3}};
  EXPECT_EQ(snapshotFragments(s, 4), (std::vector<int>{1, 2, 0, 0}));
  s.particles = {0, 2, 3};  // particle 1 removed
  EXPECT_EQ(snapshotFragments(s, 4), (std::vector<int>{1, 0, 0}));
}

TEST(Snapshots, VtpDeclaresWhatTheSnapshotHolds) {
  CradleSetup setup = cradleSetup();
  prescribeCradle(setup);
  const System sys(setup.agglomerate, setup.config);
  Snapshot s;
  s.t = 0.25;
  s.plate_displacement_m = 1.5e-6;
  s.particles = {0, 1, 3};
  s.positions.assign(9, 0.0);
  s.radii.assign(3, kR);
  s.bonds = {{0, 1}};
  const std::string x = snapshotVtp(sys, s);
  EXPECT_NE(x.find("NumberOfPoints=\"3\" NumberOfVerts=\"3\" NumberOfLines=\"1\""), std::string::npos) << x;
  EXPECT_NE(x.find("Name=\"time_s\" NumberOfTuples=\"1\" format=\"ascii\">0.25<"), std::string::npos) << x;
  EXPECT_NE(x.find("Name=\"plate_displacement_m\" NumberOfTuples=\"1\" format=\"ascii\">1.5e-06<"),
            std::string::npos) << x;
  s.bonds = {{0, 2}};  // particle 2 is not in the snapshot
  EXPECT_THROW(snapshotVtp(sys, s), std::logic_error);
}

}  // namespace
}  // namespace ibond
