// The effects registry (src/effects/effects.hpp) and the load cell (io/load_cell.hpp).
//  - every registered effect, applied to tests/input/valid_small.toml (maxwell bond, hertz contacts, protocol
//    0.5 ms + 1 ms hold + 0.5 ms: T = 2e-3 s) at s = 0.4, sets its keys to the documented values of the map, read
//    back from the case as parsed after the overrides (so they went through the normal case checks); the
//    reference load of compliance and sensor is given (EffectContext::setReference) so the expected values are
//    closed forms;
//  - the reference load of the case itself is computed once (positive force at the first target);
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
                                             "sensor"}));
  EXPECT_EQ(findEffect("placement"), nullptr);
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
  const std::string unknown = messageOf([] { parseEffectRequest("placement=0.5"); });
  EXPECT_NE(unknown.find("unknown effect 'placement' (allowed: compliance, viscosity"), std::string::npos) << unknown;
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
