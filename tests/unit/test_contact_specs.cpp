// The contact-model specs of the registry are well formed: every contact law the System runs is listed (hertz,
// hertz_mindlin, linear_spring_dashpot, dmt, jkr, thornton_ning), each carries the liquid-bridge parameters,
// parameter names are unique within a model, defaults (or required / optional markers) lie inside their ranges,
// unit and description are present, and the defaults resolve through resolveModelParams (the case reader's check).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "models/model_specs.hpp"
#include "models/registry.hpp"

namespace ibond {
namespace {

TEST(ContactSpecs, WellFormedAndCarryTheLiquidBridge) {
  std::set<std::string> names;
  for (const ModelSpec& m : modelRegistry()) {
    if (m.kind != "contact") continue;
    EXPECT_TRUE(names.insert(m.name).second) << "duplicate model name " << m.name;
    EXPECT_FALSE(m.summary.empty()) << m.name;
    std::set<std::string> pnames;
    std::map<std::string, double> given;
    for (const ParamSpec& p : m.params) {
      EXPECT_TRUE(pnames.insert(p.name).second) << m.name << ": duplicate parameter " << p.name;
      EXPECT_FALSE(p.unit.empty()) << m.name << "." << p.name;
      EXPECT_FALSE(p.description.empty()) << m.name << "." << p.name;
      EXPECT_LE(p.min, p.max) << m.name << "." << p.name;
      if (p.required() || p.optional) continue;
      const double v = p.default_value;
      EXPECT_TRUE(p.min_exclusive ? v > p.min : v >= p.min) << m.name << "." << p.name << " default " << v;
      EXPECT_LE(v, p.max) << m.name << "." << p.name << " default " << v;
    }
    for (const char* b : {"liquid_bridge_volume_m3", "liquid_surface_tension_N_per_m", "liquid_contact_angle_rad"})
      EXPECT_EQ(pnames.count(b), 1u) << m.name << " lacks " << b;
    for (const ParamSpec& p : m.params)
      if (p.required()) given[p.name] = std::isfinite(p.max) ? p.max : p.min + 1;
    EXPECT_NO_THROW(resolveModelParams(m, given, "test")) << m.name;
    EXPECT_EQ(resolveModelParams(m, given, "test")["liquid_bridge_volume_m3"], 0.0) << m.name << ": dry by default";
  }
  for (const char* expected : {"hertz", "hertz_mindlin", "linear_spring_dashpot", "thornton_ning", "jkr", "dmt"})
    EXPECT_EQ(names.count(expected), 1u) << expected;
}

}  // namespace
}  // namespace ibond
