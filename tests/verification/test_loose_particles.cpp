// Loose-particle removal (solver.remove_loose_particles; System::removeParticle, system_loose.cpp; the run's
// decisions in simulation.cpp). SI units.
// 1. A rattler (a sphere without bonds, touching only the pin: unloaded) beside a bonded column between pin and
//    plate is removed at the start: the run equals the run of the same column without the rattler (an independent
//    system), plate force within 1e-6 of its peak at every sample (the integration tolerance, rtol 1e-9), and the
//    removal and the end of its pin contact are logged at t = 0. Kept (the option off), the rattler is in the run:
//    it stays in contact with the pin. The same holds in the inertial mode.
// 2. A sphere A bonded to a sphere P that pulls it (P prescribed, -x at constant speed) into a cradle of two fixed
//    spheres S, Q at -70 and +60 deg from the pull direction, no walls: the bond stretches until it breaks in
//    tension. The event relaxation pushes A, now loose, out of the cradle at the event time: its contacts release
//    there and it leaves unloaded, at rest where it was (removed energy < 1e-9 of the contact energy it had, which
//    is the event loss within 1e-2, the sampling lag). The energy balance, which misses only the work of P's
//    prescribed motion before the breakage, stays constant after it within 1e-3 of that contact energy.
//    With hertz_mindlin at mu = 0.2 the same holds.
// 2b. With friction A can be jammed. A body held by two contacts is a two-force body: each contact force lies
//    along the chord between the contact points, here 25 deg off the contact normals (which are 130 deg apart), so
//    it is inside the friction cone iff mu >= tan 25 deg = 0.4663. At mu = 0.47 A, loaded by two contacts, stays,
//    and the run is that without removal (contact energy equal at every sample); at mu = 0.46 it slides out and
//    leaves at the breakage.
// 1b. Test 1 with hertz_mindlin (mu = 0.5): the same, in both modes.
// 3. A loose sphere wedged between pin and plate (two loaded contacts) is kept while pressed (the curve equals the
//    run without removal to 1e-9 of its peak) and leaves once the plate has let go of it in the unload.
// 3b. The same sphere, unloaded to a plate position where both overlaps end between 0 and 1e-6 R and held there:
//    no contact reaches its release root, so it leaves after an ordinary step (the check after every step). The
//    restart there must take the quadratures (plate work, losses) at that time: the energy balance then changes
//    from the first sample to the last as in the run without the removal, within 1e-6 of the largest plate work
//    (the removal takes the contact energy of two 5e-7 R overlaps, ~1e-10 of the peak's). In both runs that change
//    is 1.0e-2 of the work, measured (bounded at 2e-2; the plate work, ~1e-13 J, is only 1e5 times the energy
//    quadratures' absolute tolerance of 1e-18 J). Until 2026-12-24 that restart took the quadratures of the last
//    root or re-initialisation (here the start of the unload), and the balance of the run with the removal changed
//    by 1.01 of the work (measured by this test before the fix).
// 4. Bad set-ups are refused: a particle with an intact bond, a prescribed one (std::logic_error).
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

/// Two bonded spheres stacked on the pin face (z = -R) under the plate (z = 3R); optionally a rattler beside them
/// on the pin face, overlapping it by 0.01 R (id 3).
Agglomerate column(bool rattler) {
  Agglomerate a;
  a.particles = {{1, Vec3(0, 0, 0), kR}, {2, Vec3(0, 0, 2 * kR), kR}};
  a.bonds = {{0, 1, 0.5 * kR}};
  if (rattler) a.particles.push_back({3, Vec3(2.5 * kR, 0, -0.01 * kR), kR});
  return a;
}

RunResult runColumn(bool rattler, bool remove, SolverMode mode = SolverMode::QuasiStatic, bool friction = false) {
  SystemConfig c = wallConfig();
  if (friction) makeFrictional(c);
  c.mode = mode;
  c.pin.top_z_m = -kR;
  c.plate_z0_m = 3 * kR;
  System sys(column(rattler), c);
  const double v = 1e-5, d = 0.01 * kR;
  return runSimulation(sys, {{"load", 0.0, d / v, 0.0, v}}, removalSettings(remove));
}

void expectRattlerAsIfNeverThere(bool friction) {
  const auto Q = SolverMode::QuasiStatic;
  const RunResult with = runColumn(true, true, Q, friction), without = runColumn(false, false, Q, friction),
                  kept = runColumn(true, false, Q, friction);
  ASSERT_EQ(with.samples.size(), without.samples.size());
  const auto [peak, worst] = plateForceDifference(with, without);
  std::cout << "[loose] rattler removed vs never there: peak plate force " << peak << " N, largest difference "
            << worst / peak << " of it\n";
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(worst, 1e-6 * peak);
  EXPECT_EQ(with.removed_particles, 1);
  EXPECT_EQ(kept.removed_particles, 0);
  const auto at = [](const RunResult& r, const std::string& kind, long id) {
    return std::count_if(r.events.begin(), r.events.end(),
                         [&](const EventRecord& e) { return e.kind == kind && e.id_a == id && e.t == 0.0; });
  };
  EXPECT_EQ(at(with, "particle_removed", 3), 1);
  EXPECT_EQ(at(with, "contact_off", 3), 1);  // its pin contact
  // Kept, the rattler stays on the pin: its contact is counted at the end (pin + plate of the column, + its own).
  EXPECT_EQ(kept.samples.back().m.contacts, without.samples.back().m.contacts + 1);
  EXPECT_EQ(with.samples.back().m.contacts, without.samples.back().m.contacts);
  // The same in the inertial mode (CVODES, masses as given): removed before the first step.
  const RunResult iw = runColumn(true, true, SolverMode::Inertial, friction),
                  io = runColumn(false, false, SolverMode::Inertial, friction);
  ASSERT_EQ(iw.samples.size(), io.samples.size());
  const auto [ipeak, iworst] = plateForceDifference(iw, io);
  std::cout << "[loose] inertial: largest difference " << iworst / ipeak << " of the peak " << ipeak << " N\n";
  EXPECT_EQ(iw.removed_particles, 1);
  EXPECT_GT(ipeak, 0.0);
  EXPECT_LT(iworst, 1e-6 * ipeak);
}

TEST(LooseParticles, ARattlerRemovedAtTheStartIsAsIfItWereNeverThere) { expectRattlerAsIfNeverThere(false); }
TEST(LooseParticles, AFrictionalRattlerRemovedAtTheStartIsAsIfItWereNeverThere) { expectRattlerAsIfNeverThere(true); }

struct Cradle {
  RunResult r;
  double tb = 0, removed_at = 0, e_freed = 0, balance_drift = 0;
  long releases_at_removal = 0;
};

/// Test 2's run (the cradle of loose_removal_setups.hpp), frictionless (mu = 0) or with hertz_mindlin (mu > 0).
Cradle cradle(double mu) {
  CradleSetup setup = cradleSetup(mu);
  prescribeCradle(setup);
  System sys(setup.agglomerate, setup.config);
  Cradle out;
  out.r = runSimulation(sys, cradleProtocol(), removalSettings(true));
  const RunResult& r = out.r;
  EXPECT_EQ(r.bond_break_mode[0], "tensile");
  out.tb = r.bond_break_time[0];
  const auto removal = std::find_if(r.events.begin(), r.events.end(),
                                    [](const EventRecord& e) { return e.kind == "particle_removed"; });
  if (std::isnan(out.tb) || removal == r.events.end() || removal->id_a != 2 || !sys.isRemoved(1)) {
    ADD_FAILURE() << "no breakage, or particle 2 not removed";
    return out;
  }
  out.removed_at = removal->t;
  out.releases_at_removal = std::count_if(r.events.begin(), removal, [&](const EventRecord& e) {
    return e.kind == "contact_off" && e.t == removal->t && (e.id_a == 2 || e.id_b == 2);
  });
  // The energy balance misses the work of P's prescribed motion until the bond breaks, nothing after it: its error
  // must stay constant from the breakage on (drag or event loss + removed energy = the contact energy A had).
  const BalanceAfterBreakage b = balanceAfterBreakage(r, out.tb);
  out.e_freed = b.e_freed;
  out.balance_drift = b.drift;
  EXPECT_TRUE(b.any_after);
  EXPECT_EQ(r.samples.back().m.contact_energy_J, 0.0);
  EXPECT_EQ(r.samples.back().m.contacts, 0);
  return out;
}

void expectFreedParticleLeavesAtTheEvent(double mu) {
  const Cradle e = cradle(mu);
  const double removed = e.r.samples.back().removed_energy, loss = e.r.samples.back().event_loss;
  std::cout << "[loose] " << (mu > 0 ? "friction: " : "") << "freed at t = " << e.tb << " s, removed at "
            << e.removed_at << " s: removed energy " << removed
            << " J, event relaxation loss " << loss << " J against " << e.e_freed
            << " J of contact energy at the last sample before the breakage; balance drift after it "
            << e.balance_drift << " J\n";
  EXPECT_EQ(e.removed_at, e.tb);
  EXPECT_EQ(e.releases_at_removal, 2);
  EXPECT_GT(e.e_freed, 0.0);
  EXPECT_LT(removed, 1e-9 * e.e_freed);
  EXPECT_NEAR(loss, e.e_freed, 1e-2 * e.e_freed);  // the last sample is 1/50 of the run before the breakage
  EXPECT_LT(e.balance_drift, 1e-3 * e.e_freed);
}

TEST(LooseParticles, AFreedParticleLeavesAtTheEventItIsPushedOutAt) {
  // The relaxation at the breakage pushes A out of the cradle at once: both contacts release at the event, A leaves
  // unloaded there, and the contact energy it had is the event's relaxation loss.
  expectFreedParticleLeavesAtTheEvent(0.0);
}
TEST(LooseParticles, AFreedParticleLeavesAtTheEventWithFriction) {
  // The same with hertz_mindlin, mu = 0.2: below the cradle's jamming limit tan 25 deg = 0.4663 (test 2b), so A
  // slides out and leaves, its contacts' tangential springs with it.
  expectFreedParticleLeavesAtTheEvent(0.2);
}

TEST(LooseParticles, AParticleJammedByFrictionStays) {
  // mu = 0.47, just above tan 25 deg = 0.4663: after the breakage A is held by its two contacts (a two-force body, each
  // contact force along the chord between the contact points, 25 deg off its normal, inside the cone), so it is
  // loaded twice and stays: no removal, both contacts touching at the end, and the run equals the run without
  // the option.
  CradleSetup setup = cradleSetup(0.47);
  prescribeCradle(setup);
  System with_sys(setup.agglomerate, setup.config), without_sys(setup.agglomerate, setup.config);
  const RunResult with = runSimulation(with_sys, cradleProtocol(), removalSettings(true));
  const RunResult without = runSimulation(without_sys, cradleProtocol(), removalSettings(false));
  ASSERT_FALSE(std::isnan(with.bond_break_time[0]));
  EXPECT_EQ(with.removed_particles, 0);
  EXPECT_FALSE(with_sys.isRemoved(1));
  EXPECT_EQ(with.samples.back().m.contacts, 2);
  EXPECT_GT(with.samples.back().m.contact_energy_J, 0.0);
  ASSERT_EQ(with.samples.size(), without.samples.size());
  for (std::size_t k = 0; k < with.samples.size(); ++k)
    EXPECT_EQ(with.samples[k].m.contact_energy_J, without.samples[k].m.contact_energy_J) << "sample " << k;
  // Just below the limit, mu = 0.46, A slides out at the breakage and leaves there.
  const Cradle below = cradle(0.46);
  EXPECT_EQ(below.removed_at, below.tb);
  EXPECT_EQ(below.r.removed_particles, 1);
  std::cout << "[loose] jammed by friction (mu = 0.47): broken at t = " << with.bond_break_time[0]
            << " s, contact energy at the end " << with.samples.back().m.contact_energy_J
            << " J; at mu = 0.46 removed at the breakage, t = " << below.removed_at << " s\n";
}

/// One sphere without bonds between pin and plate, both overlapping it by 1e-3 R at t = 0, under `protocol`.
RunResult runWedgedSphere(const std::vector<Segment>& protocol, bool remove) {
  SystemConfig c = wallConfig();
  c.pin.top_z_m = -0.999 * kR;
  c.plate_z0_m = 0.999 * kR;
  Agglomerate a;
  a.particles = {{1, Vec3(0, 0, 0), kR}};
  System sys(a, c);
  return runSimulation(sys, protocol, removalSettings(remove));
}

TEST(LooseParticles, AWedgedLooseParticleStaysUntilItIsReleased) {
  // One sphere without bonds pressed between pin and plate (both overlapping it by 1e-3 R at t = 0: two loaded
  // contacts): loaded from d = 0 to 0.01 R and back to -0.005 R. It stays while the plate presses it (the curve is
  // that of the run without removal, to 1e-9 of the peak), and leaves once the plate has let go of it.
  const double v = 1e-5, d = 0.01 * kR;
  const std::vector<Segment> protocol = {{"load", 0.0, d / v, 0.0, v}, {"unload", d / v, 2.5 * d / v, d, -v}};
  const RunResult with = runWedgedSphere(protocol, true), without = runWedgedSphere(protocol, false);
  ASSERT_EQ(with.removed_particles, 1);
  const auto removal = std::find_if(with.events.begin(), with.events.end(),
                                    [](const EventRecord& e) { return e.kind == "particle_removed"; });
  const auto plate_off = std::find_if(without.events.begin(), without.events.end(), [](const EventRecord& e) {
    return e.kind == "contact_off" && e.target == "plate";
  });
  ASSERT_NE(plate_off, without.events.end());
  double peak = 0, worst = 0;
  for (std::size_t k = 0; k < with.samples.size() && with.samples[k].t < plate_off->t; ++k) {
    peak = std::max(peak, without.samples[k].m.plate_force_N);
    worst = std::max(worst, std::abs(with.samples[k].m.plate_force_N - without.samples[k].m.plate_force_N));
  }
  std::cout << "[loose] wedged sphere: removed at t = " << removal->t << " s (plate contact released at "
            << plate_off->t << " s without removal); curve difference while pressed " << worst / peak
            << " of the peak " << peak << " N; removed energy " << with.samples.back().removed_energy << " J\n";
  EXPECT_GE(removal->t, plate_off->t * (1 - 1e-9));
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(worst, 1e-9 * peak);
  EXPECT_EQ(with.samples.back().m.contacts, 0);
}

TEST(LooseParticles, AParticleUnloadedWithinAStepLeavesWithTheBalanceClosed) {
  // Pin and plate overlap the sphere by 1e-3 R each at t = 0 (both steel: the two overlaps stay equal). Loaded by
  // 0.01 R, unloaded to d_end = -(2e-3 - 1e-6) R, where each overlap is 5e-7 R, and held.
  const double v = 1e-5, d = 0.01 * kR, d_end = -(2e-3 - 1e-6) * kR;
  const double t1 = d / v, t2 = t1 + (d - d_end) / v, t3 = t2 + 0.2 * t1;
  const std::vector<Segment> protocol = {
      {"load", 0.0, t1, 0.0, v}, {"unload", t1, t2, d, -v}, {"hold", t2, t3, d_end, 0.0}};
  const RunResult with = runWedgedSphere(protocol, true), without = runWedgedSphere(protocol, false);
  ASSERT_EQ(with.removed_particles, 1);
  const auto removal = std::find_if(with.events.begin(), with.events.end(),
                                    [](const EventRecord& e) { return e.kind == "particle_removed"; });
  // kept, the sphere never leaves its contacts (no release root): the removal is the after-step check's
  for (const EventRecord& e : without.events) EXPECT_NE(e.kind, "contact_off");
  double work = 0;
  for (const Sample& s : without.samples) work = std::max(work, std::abs(s.plate_work));
  const auto drift = [](const RunResult& r) {
    return energyBalance(r.samples.back()).error - energyBalance(r.samples.front()).error;
  };
  std::cout << "[loose] sphere unloaded within a step: removed at t = " << removal->t << " s (unload " << t1 << " - "
            << t2 << " s); energy balance change " << drift(with) / work << " (removed) and " << drift(without) / work
            << " (kept) of the largest plate work " << work << " J\n";
  EXPECT_GT(removal->t, t1);
  EXPECT_GT(work, 0.0);
  EXPECT_LT(std::abs(drift(without)), 2e-2 * work);
  EXPECT_LT(std::abs(drift(with) - drift(without)), 1e-6 * work);
}

TEST(LooseParticles, OnlyALooseFreeParticleCanBeRemoved) {
  SystemConfig c = wallConfig();
  c.pin.top_z_m = -kR;
  c.plate_z0_m = 3 * kR;
  System sys(column(true), c);
  EXPECT_THROW(sys.removeParticle(0), std::logic_error);  // bonded
  std::vector<double> y0(sys.size());
  sys.initialState(y0.data());
  EXPECT_EQ(removeLooseParticles(sys, 0.0, y0.data()), std::vector<int>{2});
  EXPECT_TRUE(sys.isRemoved(2));
  EXPECT_TRUE(sys.isPrescribed(2));
  SystemConfig cp = c;
  cp.prescribed = {0, 0, 1};
  System pres(column(true), cp);
  EXPECT_THROW(pres.removeParticle(2), std::logic_error);  // a prescribed particle is a boundary condition
  EXPECT_TRUE(removeLooseParticles(pres, 0.0, y0.data()).empty());
}

}  // namespace
}  // namespace ibond
