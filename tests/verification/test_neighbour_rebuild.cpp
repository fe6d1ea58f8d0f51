// The neighbour-list rebuild as a root-found event (solver/system_neighbours.cpp) in the run loop.
//
// 1. Root time. Particle 0 is prescribed at constant velocity v0, particle 3 at v3 (or at rest); the others (a
//    bonded pair far away) are at rest. The rebuild root g = 1 - ((m1 + m2) / s)^2 (m1 >= m2 the two largest
//    displacements since the last build, skin s = ratio x mean radius) fires when m1 + m2 = s: at
//    t_k = k s / (|v0| + |v3|) exactly (each rebuild resets the reference). Tolerance 1e-9 relative (the root
//    finder locates to ~1e-13 of t).
// 2. A contact that exists only thanks to rebuilds. Sphere A is prescribed at rest, sphere B (free, overdamped)
//    sits above it with a surface gap of 0.45 r, the plate 0.05 r above B moves down by 0.51 r. With skin 0.2 r
//    the pair A-B is no candidate at t = 0; it enters the list at the rebuild after B has moved > 0.25 r (several
//    rebuilds happen on the way). Reference: an independent run with skin 5 r, in which A-B is a candidate from
//    the start and no rebuild happens. The plate force histories must agree within the solver tolerance (measured
//    below; tolerance 1e-6 of the peak force with rtol = 1e-9), and the final force must equal the analytic value
//    of the two Hertz contacts in series (plate-B, B-A): k1 d1^1.5 = k2 d2^1.5, d1 + d2 = d - 0.5 r (tolerance
//    1e-3: the drag lag c v / F ~ 1e-5). Without the rebuild B would pass through A and the force would stay ~c v.
//    Run for the frictionless hertz and for hertz_mindlin (whose state layout changes at a rebuild that changes the
//    candidates: 2 slip states per candidate are mapped into the new layout; see the test for its set-up).
//    Frictionless, the rebuild that adds A-B keeps the Jacobian pattern (A-B has no blocks in it) and the contact
//    onset rebuilds the pattern: counted, one completion; with friction neither happens.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "models/hertz_contact.hpp"
#include "models/registry.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"
#include "tests/verification/tight_run_settings.hpp"

namespace ibond {
namespace {

constexpr double kR = 2.5e-6;
constexpr double kEp = 2e9, kNup = 0.25, kEw = 200e9, kNuw = 0.3;

SystemConfig baseConfig(const std::string& contact, double skin_ratio) {
  SystemConfig c;
  c.mode = SolverMode::QuasiStatic;
  c.material.density_kg_m3 = 3000;
  c.material.youngs_modulus_Pa = kEp;
  c.material.poisson_ratio = kNup;
  c.bond = resolveModelParams(*findModel("bond", "elastic"), {}, "test");
  c.contact = resolveModelParams(*findModel("contact", contact), {}, "test");
  c.pin.radius_m = 40e-6;
  c.pin.youngs_modulus_Pa = kEw, c.pin.poisson_ratio = kNuw;
  c.plate.youngs_modulus_Pa = kEw, c.plate.poisson_ratio = kNuw;
  c.neighbour_skin_ratio = skin_ratio;
  // Drag against rest: B's lag behind the plate is then c v / k (the estimates above). With the affine
  // background flow B, next to the plate, moves almost with it and presses on it with ~0 force, so its position
  // rests on a far softer Hertz contact (measured: onset 1.6e-5 relative apart for hertz_mindlin).
  c.drag_frame = DragFrame::Rest;
  return c;
}

RunSettings tightSettings(double max_step) {
  RunSettings rs = tightRunSettings(100);
  rs.solver.max_step_s = max_step;
  rs.solver.max_steps = 100000;  // a stalled run fails fast (the runs below take < 2000 steps)
  return rs;
}

std::vector<const EventRecord*> eventsOf(const RunResult& r, const std::string& kind) {
  std::vector<const EventRecord*> out;
  for (const EventRecord& e : r.events)
    if (e.kind == kind) out.push_back(&e);
  return out;
}

/// Particles 0 and 3 prescribed at constant velocities v0, v3 (3 at rest when v3 = 0), a bonded pair 1-2 at rest
/// far away: the rebuild root fires when |v0| t + |v3| t = s since the last build, at t_k = k s / (|v0| + |v3|).
void expectRebuildsAtTheSkin(const Vec3& v0, const Vec3& v3) {
  Agglomerate a;
  a.particles = {{0, Vec3(0, 0, 0), kR}, {1, Vec3(20 * kR, 0, 0), kR}, {2, Vec3(22 * kR, 0, 0), kR},
                 {3, Vec3(0, 20 * kR, 0), kR}};
  a.bonds = {{1, 2, 0.5 * kR}};
  SystemConfig c = baseConfig("hertz", 0.2);
  c.walls = false;
  c.prescribed = {1, 0, 0, 1};
  c.prescribed_velocity = {v0, Vec3::Zero(), Vec3::Zero(), v3};
  System sys(a, c);
  const double tk = sys.neighbourSkin() / (v0.norm() + v3.norm());
  EXPECT_DOUBLE_EQ(sys.neighbourSkin(), 0.2 * kR);
  const RunResult r = runSimulation(sys, {{"hold", 0.0, 3.5 * tk, 0.0, 0.0}}, tightSettings(0.05 * tk));
  const auto ev = eventsOf(r, "neighbour_rebuild");
  ASSERT_EQ(ev.size(), 3u);
  double worst = 0;
  for (int k = 0; k < 3; ++k) {
    worst = std::max(worst, std::abs(ev[k]->t - (k + 1) * tk) / tk);
    EXPECT_EQ(ev[k]->id_a, 1);  // the bonded pair is the only candidate
  }
  std::cout << "[neighbour rebuild] root times vs k s / (|v0| + |v3|): max relative error " << worst << "\n";
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(r.neighbour_rebuilds, 3);
}

TEST(NeighbourRebuild, RootFiresWhenAPrescribedParticleHasMovedTheSkin) {
  expectRebuildsAtTheSkin(Vec3(3e-7, -4e-7, 0), Vec3::Zero());  // m1 = |v0| t, m2 = 0
}

TEST(NeighbourRebuild, RootFiresWhenTheTwoLargestDisplacementsAddUpToTheSkin) {
  expectRebuildsAtTheSkin(Vec3(3e-7, -4e-7, 0), Vec3(0, 0, 2e-7));  // m1 = |v0| t, m2 = |v3| t
}

struct Column {
  RunResult r;
  int rebuilds_before_contact = 0;
  double contact_on_t = -1;
};

/// offset: lateral offset of B [m] (0: the column is aligned and the analytic series solution holds).
Column crushColumn(const std::string& contact, double skin_ratio, double offset, double& F_analytic) {
  Agglomerate a;
  const double gap_ab = 0.45 * kR, gap_plate = 0.05 * kR, d_end = 0.51 * kR, v = 1e-6;
  a.particles = {{10, Vec3(0, 0, 0), kR}, {11, Vec3(offset, 0, 2 * kR + gap_ab), kR}};
  SystemConfig c = baseConfig(contact, skin_ratio);
  c.pin.top_z_m = -10 * kR;  // far below: A is held by its prescription
  c.plate_z0_m = 3 * kR + gap_ab + gap_plate;
  c.prescribed = {1, 0};
  c.prescribed_velocity = {Vec3::Zero(), Vec3::Zero()};
  System sys(a, c);
  Column out;
  out.r = runSimulation(sys, {{"load", 0.0, d_end / v, 0.0, v}}, tightSettings(1e-2));
  for (const EventRecord& e : out.r.events) {
    if (e.kind == "contact_on" && e.target == "particle") {
      out.contact_on_t = e.t;
      break;
    }
    out.rebuilds_before_contact += e.kind == "neighbour_rebuild";
  }
  const double Ew = effectiveModulus(kEp, kNup, kEw, kNuw), Epp = effectiveModulus(kEp, kNup, kEp, kNup);
  const double k1 = 4.0 / 3.0 * Ew * std::sqrt(kR), k2 = 4.0 / 3.0 * Epp * std::sqrt(0.5 * kR);
  const double s = d_end - gap_ab - gap_plate, d2 = s / (1 + std::pow(k2 / k1, 2.0 / 3.0));
  F_analytic = k2 * std::pow(d2, 1.5);
  return out;
}

/// The column with skin `skin_ratio` r against the reference (skin 5 r); tol: on the force histories (of the peak).
void compareWithReference(const std::string& contact, double skin_ratio, double offset, double tol) {
  double F = 0;
  const Column small = crushColumn(contact, skin_ratio, offset, F), ref = crushColumn(contact, 5.0, offset, F);
  ASSERT_EQ(small.r.samples.size(), ref.r.samples.size());
  double peak = 0, diff = 0;
  for (std::size_t k = 0; k < ref.r.samples.size(); ++k) {
    EXPECT_EQ(small.r.samples[k].t, ref.r.samples[k].t);
    peak = std::max(peak, std::abs(ref.r.samples[k].m.plate_force_N));
    diff = std::max(diff, std::abs(small.r.samples[k].m.plate_force_N - ref.r.samples[k].m.plate_force_N));
  }
  const double F_end = small.r.samples.back().m.plate_force_N;
  std::cout << "[neighbour rebuild] " << contact << ", skin " << skin_ratio << " r: " << small.r.neighbour_rebuilds
            << " rebuilds (" << small.rebuilds_before_contact << " before the A-B contact; reference "
            << ref.r.neighbour_rebuilds << "), candidates " << small.r.pair_candidates_initial << " -> "
            << small.r.pair_candidates_final << "; max plate-force difference from the reference " << diff / peak
            << " of the peak " << peak << " N; contact onset " << small.contact_on_t << " s vs " << ref.contact_on_t
            << " s; final force vs analytic (aligned column) " << std::abs(F_end - F) / F << "\n";
  EXPECT_EQ(small.r.pair_candidates_initial, 0);
  EXPECT_EQ(ref.r.pair_candidates_initial, 1);
  EXPECT_EQ(ref.r.neighbour_rebuilds, 0);
  EXPECT_GE(small.rebuilds_before_contact, 2);
  EXPECT_EQ(small.r.pair_candidates_final, 1);
  ASSERT_GT(small.contact_on_t, 0);
  // The onset time is set by B's position, which IDAS converges by Newton only (out of the error test): measured
  // 2.1e-6 s apart at 1.25 s (2e-12 m of B's 8e-12 m lag behind the plate), tolerance 1e-5 relative.
  EXPECT_NEAR(small.contact_on_t, ref.contact_on_t, 1e-5 * ref.contact_on_t);
  EXPECT_LT(diff, tol * peak);
  if (offset == 0) {
    EXPECT_NEAR(F_end, F, 1e-3 * F);
  }
  // Frictionless: A-B joins the list at a rebuild that keeps the pattern (no blocks for it), and its contact
  // onset then rebuilds the pattern (system_neighbours.cpp, "Pattern kept"). With friction the layout changes at
  // every rebuild with new candidates: nothing is kept.
  std::cout << "[neighbour rebuild] " << contact << ": " << small.r.neighbour_patterns_kept
            << " rebuilds kept the pattern, " << small.r.neighbour_pattern_completions << " pattern completions\n";
  if (contact == "hertz") {
    EXPECT_EQ(small.r.neighbour_patterns_kept, small.r.neighbour_restarts);
    EXPECT_GE(small.r.neighbour_patterns_kept, 1);
    EXPECT_EQ(small.r.neighbour_pattern_completions, 1);
  } else {
    EXPECT_EQ(small.r.neighbour_patterns_kept, 0);
    EXPECT_EQ(small.r.neighbour_pattern_completions, 0);
  }
}

TEST(NeighbourRebuild, ContactFoundOnlyByRebuildsEqualsAnIndependentRunHertz) {
  compareWithReference("hertz", 0.2, 0.0, 1e-6);
}
// hertz_mindlin: the slip states are mapped into a new layout at the rebuild that adds A-B. Skin 0.15 r (6 rebuilds),
// B offset laterally by 0.01 r (so no analytic check; measured 3.7e-6 of the peak from the reference, tolerance
// 1e-5). Known fragility, not of the rebuild: the quasi-static hertz_mindlin onset of the exactly aligned pair
// (tangential measures exactly 0) can stall (h -> 1e-16 s, a Newton failure every other step) when BDF restarted
// shortly before it. Measured with the reference itself (skin 5 r, no rebuild) when the protocol is split into two
// segments at 1.2 s, and here with skins 0.2 and 0.3 r. max_steps makes such a stall fail fast.
TEST(NeighbourRebuild, ContactFoundOnlyByRebuildsEqualsAnIndependentRunHertzMindlin) {
  compareWithReference("hertz_mindlin", 0.15, 0.01 * kR, 1e-5);
}

}  // namespace
}  // namespace ibond

namespace ibond {
namespace {

// 3. Settling under a preload that moves a particle past the list's validity bound: the column of test 2 (A
//    prescribed, B free 0.45 r above it, the plate 0.05 r above B), but the plate starts lowered by the preload
//    0.51 r and the protocol only holds. The settling carries B 0.45 r down onto A, through several validity
//    bounds (skin 0.2 r: B alone moves, m1 + m2 = |dx_B| < 0.2 r); each time the relaxation stops there, the list
//    is rebuilt and the settling goes on (Simulation's settle; before, the run stopped with "settling under the
//    preload did not converge"). Settled, the two Hertz contacts in series carry the analytic force of test 2 at
//    d = 0.51 r (tolerance 1e-6: the settling converges to 1e-2 of the position weights, here 1e-18 m).
TEST(NeighbourRebuild, SettlingUnderAPreloadRebuildsTheListOnTheWay) {
  Agglomerate a;
  const double gap_ab = 0.45 * kR, gap_plate = 0.05 * kR, d0 = 0.51 * kR;
  a.particles = {{10, Vec3(0, 0, 0), kR}, {11, Vec3(0, 0, 2 * kR + gap_ab), kR}};
  SystemConfig c = baseConfig("hertz", 0.2);
  c.pin.top_z_m = -10 * kR;
  c.plate_z0_m = 3 * kR + gap_ab + gap_plate;
  c.prescribed = {1, 0};
  c.prescribed_velocity = {Vec3::Zero(), Vec3::Zero()};
  System sys(a, c);
  const RunResult r = runSimulation(sys, {{"hold", 0.0, 1.0, d0, 0.0}}, tightSettings(1e-1));
  const double Ew = effectiveModulus(kEp, kNup, kEw, kNuw), Epp = effectiveModulus(kEp, kNup, kEp, kNup);
  const double k1 = 4.0 / 3.0 * Ew * std::sqrt(kR), k2 = 4.0 / 3.0 * Epp * std::sqrt(0.5 * kR);
  const double s = d0 - gap_ab - gap_plate, d2 = s / (1 + std::pow(k2 / k1, 2.0 / 3.0)), F = k2 * std::pow(d2, 1.5);
  const double F0 = r.samples.front().m.plate_force_N;
  std::cout << "[neighbour rebuild] settling: " << r.neighbour_rebuilds << " rebuilds, plate force " << F0
            << " N vs series Hertz " << F << " N (relative " << F0 / F - 1 << ")\n";
  EXPECT_GE(r.neighbour_rebuilds, 2);
  EXPECT_EQ(r.pair_candidates_final, 1);
  EXPECT_NEAR(F0, F, 1e-6 * F);
  EXPECT_NEAR(r.samples.back().m.plate_force_N, F, 1e-6 * F);
}

}  // namespace
}  // namespace ibond

namespace ibond {
namespace {

// 4. The kept pattern at the System level (system_neighbours.cpp, "Pattern kept"). Spheres A, B (no bond, no
//    walls, skin 0.2 r; a bonded pair far away sets the drag) start 0.4 r apart: no A-B candidate. B is moved to
//    a gap of 0.1 r and the list rebuilt there: frictionless, the rebuild adds A-B and keeps the pattern (same
//    nnz; A-B has no blocks, and nothing touches). B is then moved into an overlap of 0.01 r: A-B is an
//    unpatterned contact, and the next rebuild (same candidates) completes the pattern. On it, the assembled A-B
//    block d(dx_B/dt)/dx_A equals central differences of rhs (tolerance 1e-6 of the block's largest entry; Hertz
//    at 0.01 r overlap is smooth on the 1e-6 r step).
//    With hertz_mindlin the rebuild that adds A-B rebuilds the pattern (its layout changes) and A-B has blocks.
void expectPatternKeptThenCompleted(const std::string& contact) {
  Agglomerate a;
  // + a bonded pair far away: its bond sets the explicit critical step and so the drag of every particle
  a.particles = {{0, Vec3(0, 0, 0), kR}, {1, Vec3(2.4 * kR, 0, 0), kR}, {2, Vec3(0, 20 * kR, 0), kR},
                 {3, Vec3(2 * kR, 20 * kR, 0), kR}};
  a.bonds = {{2, 3, 0.5 * kR}};
  SystemConfig c = baseConfig(contact, 0.2);
  c.walls = false;
  System sys(a, c);
  const int D = sys.dofs();
  ASSERT_EQ(sys.numPairCandidates(), 1);  // the bonded pair (a contact once its bond breaks)
  std::vector<double> y(sys.size()), y_new;
  sys.initialState(y.data());
  const Index nnz0 = sys.pattern().nnz();

  y[D] = 2.1 * kR;  // gap 0.1 r < skin
  const System::NeighbourChange c1 = sys.rebuildNeighbours(y.data(), y_new);
  ASSERT_EQ(sys.numPairCandidates(), 2);
  y = y_new;
  const int ab = 1;  // A-B: candidates are the bonded pairs first, then the new ones
  ASSERT_EQ(sys.pairEnds(ab), std::make_pair(0, 1));
  if (contact != "hertz") {
    EXPECT_EQ(c1, System::NeighbourChange::Pattern);
    EXPECT_TRUE(sys.pairPatterned(ab));
    return;
  }
  EXPECT_EQ(c1, System::NeighbourChange::Candidates);
  EXPECT_FALSE(sys.pairPatterned(ab));
  EXPECT_EQ(sys.pattern().nnz(), nnz0);
  EXPECT_FALSE(sys.pattern().has(D, 0));  // no (rows of B, columns of A) block
  EXPECT_FALSE(sys.hasUnpatternedContact(y.data()));

  y[D] = 1.99 * kR;  // overlap 0.01 r
  EXPECT_TRUE(sys.hasUnpatternedContact(y.data()));
  EXPECT_EQ(sys.rebuildNeighbours(y.data(), y_new), System::NeighbourChange::PatternCompleted);
  y = y_new;
  EXPECT_TRUE(sys.pairPatterned(ab));
  EXPECT_GT(sys.pattern().nnz(), nnz0);
  EXPECT_TRUE(sys.pattern().has(D, 0));
  EXPECT_FALSE(sys.hasUnpatternedContact(y.data()));

  std::vector<double> vals(sys.pattern().nnz(), 0.0), fp(sys.size()), fm(sys.size());
  sys.jacobian(0.0, y.data(), vals.data());
  const double h = 1e-6 * kR;
  double worst = 0, scale = 0;
  for (int l = 0; l < 3; ++l) {  // column x_A,l
    std::vector<double> yp = y, ym = y;
    yp[l] += h, ym[l] -= h;
    sys.rhs(0.0, yp.data(), fp.data());
    sys.rhs(0.0, ym.data(), fm.data());
    for (int k = 0; k < 3; ++k) {  // row x_B,k
      const double fd = (fp[D + k] - fm[D + k]) / (2 * h);
      const double an = vals[sys.pattern().slot(D + k, l)];
      worst = std::max(worst, std::abs(an - fd));
      scale = std::max(scale, std::abs(fd));
    }
  }
  std::cout << "[neighbour rebuild] kept pattern, completed: A-B block vs FD " << worst / scale
            << " of its largest entry " << scale << " 1/s\n";
  ASSERT_TRUE(std::isfinite(scale) && scale > 0) << scale;
  EXPECT_LT(worst, 1e-6 * scale);
}

TEST(NeighbourRebuild, FrictionlessRebuildKeepsThePatternUntilTheNewPairTouches) {
  expectPatternKeptThenCompleted("hertz");
}

TEST(NeighbourRebuild, FrictionRebuildRebuildsThePattern) { expectPatternKeptThenCompleted("hertz_mindlin"); }

}  // namespace
}  // namespace ibond
