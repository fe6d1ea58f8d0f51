// Set-ups and measures shared by the loose-particle and loose-fragment tests (test_loose_particles.cpp,
// test_loose_fragments.cpp), on the spheres of sphere_between_walls.hpp. SI units.
//   - the cradle: a prescribed sphere P (index 0) pulls a sphere A (index 1, bonded to P by bond 0; elastic bonds
//     of 2e5 Pa strength) in -x at 1e-6 m/s into a cradle of two fixed spheres S, Q (indices 2, 3) at -70 and
//     +60 deg from the pull direction, no walls; P-A breaks in tension and the event relaxation pushes A out;
//   - frictional contacts (hertz_mindlin) in place of wallConfig()'s frictionless ones;
//   - the tight run settings with loose removal on or off;
//   - the largest plate-force difference of two runs over the peak of the second;
//   - the energy balance after a breakage: it misses only P's prescribed work before it, so its error must stay
//     constant from the breakage on.
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "models/registry.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"
#include "tests/verification/sphere_between_walls.hpp"
#include "tests/verification/tight_run_settings.hpp"

namespace ibond::loose_removal_test {

using namespace sphere_walls_test;

/// The tight settings of the tests (tight_run_settings.hpp, 50 samples per segment) with loose removal on or off
/// and the loose-fragment limit.
inline RunSettings removalSettings(bool remove, int max_fragment = 1) {
  RunSettings rs = tightRunSettings(50);
  rs.solver.remove_loose_particles = remove;
  rs.solver.loose_fragment_max_particles = max_fragment;
  return rs;
}

/// Frictional contacts instead of the frictionless hertz of wallConfig(): hertz_mindlin with Coulomb coefficient mu
/// (its default slip time), for sphere-sphere, pin and plate contacts.
inline void makeFrictional(SystemConfig& c, double mu = 0.5) {
  c.contact = resolveModelParams(*findModel("contact", "hertz_mindlin"), {{"friction_coefficient", mu}}, "test");
}

/// The cradle's spheres and bond (P, A, S, Q; bond 0 = P-A) and its configuration for `n` particles in all (the
/// caller appends the others, free, after the four; prescribed: P moving, S and Q fixed).
struct CradleSetup {
  Agglomerate agglomerate;
  SystemConfig config;
};

/// mu > 0: hertz_mindlin contacts with that Coulomb coefficient (makeFrictional), else wallConfig()'s hertz.
inline CradleSetup cradleSetup(double mu = 0) {
  CradleSetup s;
  s.config = wallConfig();
  if (mu > 0) makeFrictional(s.config, mu);
  s.config.walls = false;
  s.config.bond = resolveModelParams(*findModel("bond", "elastic"),
                                     {{"tensile_strength_Pa", 2e5}, {"shear_strength_Pa", 2e5}}, "test");
  const double deg = std::numbers::pi / 180.0;
  const Vec3 xa(2 * kR, 0, 0);
  s.agglomerate.particles = {{1, Vec3(0, 0, 0), kR},
                             {2, xa, kR},
                             {3, xa + 2 * kR * Vec3(-std::cos(70 * deg), -std::sin(70 * deg), 0), kR},
                             {4, xa + 2 * kR * Vec3(-std::cos(60 * deg), std::sin(60 * deg), 0), kR}};
  s.agglomerate.bonds = {{0, 1, 0.5 * kR}};
  return s;
}

/// Prescribes the cradle's motions once every particle is in `s.agglomerate` (the ones after the fourth free).
inline void prescribeCradle(CradleSetup& s) {
  const std::size_t n = s.agglomerate.particles.size();
  s.config.prescribed.assign(n, 0);
  s.config.prescribed[0] = s.config.prescribed[2] = s.config.prescribed[3] = 1;
  s.config.prescribed_velocity.assign(n, Vec3::Zero());
  s.config.prescribed_velocity[0] = Vec3(-1e-6, 0, 0);
  s.config.prescribed_angular_velocity.assign(n, Vec3::Zero());
}

/// The cradle's protocol: 0.04 s of pulling (the plate is not used).
inline std::vector<Segment> cradleProtocol() { return {{"pull", 0.0, 0.04, 0.0, 0.0}}; }

struct CurveDifference {
  double peak = 0;   ///< largest plate force of `reference` [N]
  double worst = 0;  ///< largest |plate force difference| at a common sample [N]
};

/// Plate forces of `run` against `reference`, sample by sample (the caller checks that the sample times agree).
inline CurveDifference plateForceDifference(const RunResult& run, const RunResult& reference) {
  CurveDifference d;
  for (const Sample& s : reference.samples) d.peak = std::max(d.peak, std::abs(s.m.plate_force_N));
  const std::size_t n = std::min(run.samples.size(), reference.samples.size());
  for (std::size_t k = 0; k < n; ++k)
    d.worst = std::max(d.worst, std::abs(run.samples[k].m.plate_force_N - reference.samples[k].m.plate_force_N));
  return d;
}

struct BalanceAfterBreakage {
  double e_freed = 0;       ///< contact energy at the last sample at or before the breakage [J]
  double drift = 0;         ///< largest change of the balance error after it, from its first sample after it [J]
  bool any_after = false;   ///< a sample after the breakage exists
};

inline BalanceAfterBreakage balanceAfterBreakage(const RunResult& r, double t_break) {
  BalanceAfterBreakage b;
  double e0 = 0;
  for (const Sample& s : r.samples) {
    if (s.t <= t_break) {
      b.e_freed = s.m.contact_energy_J;
      continue;
    }
    if (!b.any_after) e0 = energyBalance(s).error, b.any_after = true;
    b.drift = std::max(b.drift, std::abs(energyBalance(s).error - e0));
  }
  return b;
}

}  // namespace ibond::loose_removal_test
