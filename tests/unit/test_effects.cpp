// The effects registry (src/effects/effects.hpp) and the load cell (io/load_cell.hpp).
//  - every registered effect, applied to tests/input/valid_small.toml (maxwell bond, hertz contacts, protocol
//    0.5 ms + 1 ms hold + 0.5 ms: T = 2e-3 s) at s = 0.4, sets its keys to the documented values of the map, read
//    back from the case as parsed after the overrides (so they went through the normal case checks); the
//    reference load of compliance and sensor is given (EffectContext::setReference) so the expected values are
//    closed forms;
//  - the reference load of the case itself is computed once (positive force at the first target);
//  - placement: offset_x_m = s R_pin (adds to a given offset), s = 0 no override, s out of range an error; the
//    loaded particles move by exactly s R_pin along x; a run at s = 1 (two of the four particles beyond the rim
//    reach) has exactly as many pin contacts fewer as the geometry says (contact count of the samples);
//  - errors: s outside [0, 1], an unknown name, a bad form, compliance s = 1, viscosity on elastic_plastic, two
//    effects that set one key differently, an effect whose result the case checks reject (compliance with friction);
//  - the load cell: a run of the small case with offset and drift; every row of force_displacement.csv has
//    measured - true = offset + drift t for plate and pin (to the 12 printed digits).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/errors.hpp"
#include "effects/effects.hpp"
#include "io/agglomerate_input.hpp"
#include "models/hertz_contact.hpp"
#include "io/outputs.hpp"
#include "io/setup.hpp"
#include "solver/simulation.hpp"

namespace ibond {
namespace {

const std::string kCase = std::string(IBOND_SOURCE_DIR) + "/tests/input/valid_small.toml";
constexpr double kT = 2e-3;  // protocol duration of valid_small.toml [s]

/// The case after the effect {name, s}, with a given reference load (F_ref = 1e-3 N at s_ref = 0.5 um).
Case withEffect(const std::string& name, double s, const Case& base) {
  EffectContext ctx(base);
  ctx.setReference({0.5e-6, 0.5e-6, 1e-3, kT});
  return readCase(kCase, effectOverrides({{name, s}}, ctx));
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(Effects, RegistryHoldsTheImplementedEffectsOnly) {
  std::vector<std::string> names;
  for (const EffectSpec& e : effectRegistry()) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"compliance", "viscosity", "bond-plasticity", "strength-scatter",
                                             "friction", "contact-plasticity", "adhesion", "liquid-bridge",
                                             "sensor", "placement"}));
  const std::string table = formatEffectTable();
  for (const std::string& n : names) EXPECT_NE(table.find("effect \"" + n + "\""), std::string::npos);
}

TEST(Effects, EachEffectSetsItsKeysToTheDocumentedValues) {
  const Case base = readCase(kCase);
  ASSERT_EQ(base.bond.model, "maxwell");
  ASSERT_EQ(base.contact.model, "hertz");
  const double s = 0.4, E = base.bond["youngs_modulus_Pa"];
  {
    const Case c = withEffect("compliance", s, base);
    EXPECT_DOUBLE_EQ(c.rig.compliance_m_per_N, s / (1 - s) * 0.5e-6 / 1e-3);
    // the documented meaning: at F_ref the rig takes the share s of the crosshead displacement s_ref + C F_ref
    const double C = c.rig.compliance_m_per_N;
    EXPECT_NEAR(C * 1e-3 / (0.5e-6 + C * 1e-3), s, 1e-14);
    EXPECT_EQ(withEffect("compliance", 0, base).rig.compliance_m_per_N, 0.0);
  }
  {
    const Case c = withEffect("viscosity", s, base);
    EXPECT_EQ(c.bond.model, "maxwell");
    EXPECT_NEAR(c.bond["viscosity_Pa_s"], kT * std::pow(10.0, 2 - 4 * s) * E, 1e-12 * c.bond["viscosity_Pa_s"]);
    for (const char* k : {"tau_normal_s", "tau_shear_s", "tau_twist_s", "tau_bending_s"}) EXPECT_EQ(c.bond[k], 0.0);
    EXPECT_TRUE(std::isinf(withEffect("viscosity", 0, base).bond["viscosity_Pa_s"]));
  }
  {
    const Case c = withEffect("bond-plasticity", s, base);
    EXPECT_EQ(c.bond.model, "elastic_plastic");
    EXPECT_DOUBLE_EQ(c.bond["yield_stress_Pa"], (1 - 0.9 * s) * base.bond["tensile_strength_Pa"]);
    EXPECT_DOUBLE_EQ(c.bond["shear_yield_stress_Pa"], (1 - 0.9 * s) * base.bond["shear_strength_Pa"]);
    EXPECT_EQ(c.bond["youngs_modulus_Pa"], E);  // the shared keys carry over, the viscosity is dropped
    EXPECT_EQ(c.bond.values.count("viscosity_Pa_s"), 0u);
    EXPECT_EQ(withEffect("bond-plasticity", 0, base).bond.model, "maxwell");  // off: unchanged
  }
  {
    EXPECT_DOUBLE_EQ(withEffect("strength-scatter", s, base).bond["strength_weibull_modulus"], 3.0 / s);
    EXPECT_EQ(withEffect("strength-scatter", 0, base).bond["strength_weibull_modulus"], 0.0);
    EXPECT_EQ(withEffect("strength-scatter", 1e-4, base).bond["strength_weibull_modulus"], 1000.0);
  }
  {
    const Case c = withEffect("friction", s, base);
    EXPECT_EQ(c.contact.model, "hertz_mindlin");
    EXPECT_DOUBLE_EQ(c.contact["friction_coefficient"], s);
    EXPECT_EQ(withEffect("friction", 0, base).contact.model, "hertz");
  }
  {
    const Case c = withEffect("contact-plasticity", s, base);
    EXPECT_EQ(c.contact.model, "thornton_ning");
    EXPECT_NEAR(c.contact["yield_pressure_Pa"], base.material.youngs_modulus_Pa * std::pow(10.0, -1 - 2 * s),
                1e-12 * c.contact["yield_pressure_Pa"]);
    EXPECT_EQ(withEffect("contact-plasticity", 0, base).contact.model, "hertz");
  }
  {
    const Case c = withEffect("adhesion", s, base);
    EXPECT_EQ(c.contact.model, "jkr");
    EXPECT_DOUBLE_EQ(c.contact["work_of_adhesion_J_per_m2"], 0.2 * s);
    EXPECT_EQ(withEffect("adhesion", 0, base).contact.model, "hertz");
  }
  {
    // valid_small: four particles of r = 2.5 um (tests/input/small_particles.csv)
    const Case c = withEffect("liquid-bridge", s, base);
    EXPECT_EQ(c.contact.model, "hertz");
    EXPECT_NEAR(c.contact["liquid_bridge_volume_m3"], 0.05 * s * std::pow(2.5e-6, 3), 1e-12 * std::pow(2.5e-6, 3));
    EXPECT_EQ(withEffect("liquid-bridge", 0, base).contact["liquid_bridge_volume_m3"], 0.0);
  }
  {
    const Case c = withEffect("sensor", s, base);
    EXPECT_DOUBLE_EQ(c.rig.force_offset_N, 0.02 * s * 1e-3);
    EXPECT_DOUBLE_EQ(c.rig.force_drift_N_per_s, 0.02 * s * 1e-3 / kT);
  }
}

TEST(Effects, ReferenceLoadOfTheSmallCase) {
  const ReferenceLoad r = computeReferenceLoad(readCase(kCase));
  std::cout << "[ effects ] valid_small: d_ref " << r.displacement_m << " m, F_ref " << r.force_N << " N, k_ref "
            << r.stiffness() << " N/m, T " << r.duration_s << " s\n";
  EXPECT_DOUBLE_EQ(r.displacement_m, 0.5e-6);
  EXPECT_DOUBLE_EQ(r.specimen_displacement_m, 0.5e-6);
  EXPECT_NEAR(r.duration_s, kT, 1e-15);
  EXPECT_GT(r.force_N, 0.0);
  EXPECT_DOUBLE_EQ(protocolDuration(readCase(kCase)), r.duration_s);
}

TEST(Effects, BadRequestsAreClearErrors) {
  EXPECT_NE(messageOf([] { parseEffectRequest("viscosity=1.5"); }).find("out of range (allowed: [0, 1])"),
            std::string::npos);
  EXPECT_NE(messageOf([] { parseEffectRequest("viscosity=-0.1"); }).find("out of range"), std::string::npos);
  EXPECT_NE(messageOf([] { parseEffectRequest("viscosity=nan"); }).find("out of range"), std::string::npos);
  EXPECT_NE(messageOf([] { parseEffectRequest("viscosity=0.5x"); }).find("not a number"), std::string::npos);
  const std::string unknown = messageOf([] { parseEffectRequest("gravity=0.5"); });
  EXPECT_NE(unknown.find("unknown effect 'gravity' (allowed: compliance, viscosity"), std::string::npos) << unknown;
  EXPECT_NE(messageOf([] { parseEffectRequest("viscosity"); }).find("expected name=s"), std::string::npos);
  EXPECT_EQ(parseEffectRequest("friction=0.25").strength, 0.25);

  const Case base = readCase(kCase);
  EXPECT_NE(messageOf([&] { withEffect("compliance", 1.0, base); }).find("zero stiffness"), std::string::npos);
  // two effects on one key with different values; one effect twice
  EXPECT_NE(messageOf([&] {
              EffectContext ctx(base);
              effectOverrides({{"viscosity", 0.5}, {"bond-plasticity", 0.5}}, ctx);
            }).find("set bond.model to different values"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              EffectContext ctx(base);
              effectOverrides({{"friction", 0.5}, {"adhesion", 0.5}}, ctx);
            }).find("set contact.model to different values"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              EffectContext ctx(base);
              effectOverrides({{"friction", 0.5}, {"friction", 0.2}}, ctx);
            }).find("given twice"),
            std::string::npos);
  // the normal case checks: a compliant rig needs the frictionless hertz contacts
  const std::string both = messageOf([&] {
    EffectContext ctx(base);
    ctx.setReference({0.5e-6, 0.5e-6, 1e-3, kT});
    readCase(kCase, effectOverrides({{"compliance", 0.3}, {"friction", 0.3}}, ctx));
  });
  EXPECT_NE(both.find("rig.compliance_m_per_N: not available with contact.model = \"hertz_mindlin\""),
            std::string::npos)
      << both;
  EXPECT_NE(both.find("--effect compliance=0.3"), std::string::npos) << both;
  // viscosity on an elastic_plastic bond
  const Case plastic = withEffect("bond-plasticity", 0.5, base);
  EXPECT_NE(messageOf([&] {
              EffectContext ctx(plastic);
              effectOverrides({{"viscosity", 0.5}}, ctx);
            }).find("has no viscosity"),
            std::string::npos);
}

/// Particles whose face or rim contact with the pin is geometrically possible (rho < R_pin + r).
int particlesWithinPinReach(const Agglomerate& a, const PinInput& pin) {
  int n = 0;
  for (const Particle& p : a.particles)
    n += std::hypot(p.x.x() - pin.center_x_m, p.x.y() - pin.center_y_m) < pin.radius_m + p.radius;
  return n;
}

/// Pin contacts (overlap > 0) at the end of the loading segment of case c, and the mean x of their particles.
std::pair<int, double> pinContactsAtPeak(const Case& c) {
  const Agglomerate a = loadAgglomerate(c);
  const ibond::Setup setup = makeSetup(c, a);
  System sys(a, setup.config);
  const RunResult r = runSimulation(sys, {setup.segments.front()}, {c.solver, c.output.samples_per_segment, false, {}});
  const PinInput& pin = setup.config.pin;
  int n = 0;
  double xs = 0;
  for (int p = 0; p < sys.numParticles(); ++p) {
    const Vec3 x(r.final_state[p * sys.dofs()], r.final_state[p * sys.dofs() + 1], r.final_state[p * sys.dofs() + 2]);
    if (pinContact<double>(x, sys.radius(p), pin.center_x_m, pin.center_y_m, pin.radius_m, sys.pinTopZ(r.final_state.data()))
            .delta > 0)
      ++n, xs += x.x();
  }
  return {n, n > 0 ? xs / n : 0.0};
}

TEST(Effects, PlacementMovesTheAgglomerateOffThePinAxis) {
  const Case base = readCase(kCase);
  ASSERT_FALSE(base.agglomerate.placement.has_value());
  const double R = base.pin.radius_m;
  ASSERT_EQ(R, 10e-6);
  // the documented value; s = 0 leaves the case as it is (no override, no placement table)
  const Case c04 = withEffect("placement", 0.4, base);
  ASSERT_TRUE(c04.agglomerate.placement.has_value());
  EXPECT_EQ(c04.agglomerate.placement->offset_x_m, 0.4 * R);
  {
    EffectContext ctx(base);
    EXPECT_TRUE(effectOverrides({{"placement", 0.0}}, ctx).empty());
    EXPECT_FALSE(withEffect("placement", 0.0, base).agglomerate.placement.has_value());
  }
  // a given offset is kept and the effect's shift added to it
  const Case given = readCase(kCase, {{"agglomerate.placement.offset_x_m", -1e-6, "test"}});
  EXPECT_EQ(withEffect("placement", 0.5, given).agglomerate.placement->offset_x_m, -1e-6 + 0.5 * R);
  // out of range
  EXPECT_NE(messageOf([] { parseEffectRequest("placement=1.5"); }).find("out of range (allowed: [0, 1])"),
            std::string::npos);
  EXPECT_NE(messageOf([&] {
              EffectContext ctx(base);
              effectOverrides({{"placement", -0.1}}, ctx);
            }).find("strength out of range"),
            std::string::npos);
  // the particles move by s R_pin along x, nothing else changes
  const Agglomerate a0 = loadAgglomerate(base), a1 = loadAgglomerate(withEffect("placement", 1.0, base));
  ASSERT_EQ(a0.particles.size(), a1.particles.size());
  for (std::size_t k = 0; k < a0.particles.size(); ++k) {
    EXPECT_NEAR(a1.particles[k].x.x() - a0.particles[k].x.x(), R, 1e-20);
    EXPECT_EQ(a1.particles[k].x.y(), a0.particles[k].x.y());
    EXPECT_EQ(a1.particles[k].x.z(), a0.particles[k].x.z());
  }
  // s = 1: the centroid (2.5, 2.5) um moves onto the rim; particles 2 and 3 (x = 15 um) are 12.75 um from the axis,
  // beyond R_pin + r = 12.5 um: at the end of the loading the pin touches particles 1 and 4 only (at x = 10 um,
  // moved by R_pin from 0), against all four (mean x 2.5 um) without the effect
  const int reach0 = particlesWithinPinReach(a0, base.pin), reach1 = particlesWithinPinReach(a1, base.pin);
  EXPECT_EQ(reach0, 4);
  EXPECT_EQ(reach1, 2);
  const auto [n0, x0] = pinContactsAtPeak(base);
  const auto [n1, x1] = pinContactsAtPeak(withEffect("placement", 1.0, base));
  std::cout << "[ placement ] pin contacts at the end of loading: s = 0 " << n0 << " (mean x " << x0 << " m), s = 1 "
            << n1 << " (mean x " << x1 << " m)\n";
  EXPECT_EQ(n0, reach0);
  EXPECT_EQ(n1, reach1);
  EXPECT_NEAR(x0, 2.5e-6, 0.05e-6);  // the face contact points lie under the particle centres
  EXPECT_NEAR(x1, 10e-6, 0.5e-6);    // (the overhanging pair tilts the chain: some lateral motion)
}

/// Columns of a CSV file by header name.
std::map<std::string, std::vector<double>> readColumns(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) names.push_back(f);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::size_t k = 0;
    for (std::string f; std::getline(ls, f, ',') && k < names.size(); ++k) cols[names[k]].push_back(std::stod(f));
  }
  return cols;
}

TEST(LoadCell, MeasuredColumnsAreTrueForcePlusOffsetAndDrift) {
  const double offset = 3e-5, drift = -0.02;  // N, N/s
  const Case c = readCase(kCase, {{"rig.force_offset_N", offset, "test"}, {"rig.force_drift_N_per_s", drift, "test"}});
  ASSERT_EQ(c.rig.force_offset_N, offset);
  const Agglomerate a = loadAgglomerate(c);
  const ibond::Setup setup = makeSetup(c, a);
  System sys(a, setup.config);
  const RunResult r = runSimulation(sys, setup.segments, {c.solver, c.output.samples_per_segment, false, {}});
  const auto dir = std::filesystem::temp_directory_path() / "ibond_test_load_cell";
  std::filesystem::remove_all(dir);
  writeOutputs(dir, c, a, sys, setup.segments, r);
  const auto cols = readColumns(dir / "force_displacement.csv");
  std::filesystem::remove_all(dir);
  const auto& t = cols.at("time_s");
  ASSERT_EQ(t.size(), r.samples.size());
  double fmax = 0, worst = 0;
  for (double f : cols.at("plate_force_true_N")) fmax = std::max(fmax, std::abs(f));
  ASSERT_GT(fmax, 0.0);
  for (const char* w : {"plate", "pin"})
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double measured = cols.at(std::string(w) + "_force_N")[k], truth = cols.at(std::string(w) + "_force_true_N")[k];
      worst = std::max(worst, std::abs(measured - truth - (offset + drift * t[k])));
    }
  // the true columns are the sampled contact forces
  for (std::size_t k = 0; k < t.size(); ++k)
    EXPECT_NEAR(cols.at("plate_force_true_N")[k], r.samples[k].m.plate_force_N, 1e-11 * fmax);
  std::cout << "[ load cell ] max |measured - true - (offset + drift t)| " << worst << " N (forces up to " << fmax
            << " N)\n";
  EXPECT_LT(worst, 1e-11 * (fmax + std::abs(offset) + std::abs(drift) * t.back()));
}

}  // namespace
}  // namespace ibond
