// `ibond run --set section.key=value` (io/set_option.hpp) and the case overrides it makes (io/case.hpp), including
// protocol[N].key for the N-th protocol segment (the rate series of the case library sets every segment's speed
// this way), and the [agglomerate.placement] keys read from a case file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/set_option.hpp"
#include "core/errors.hpp"
#include "io/case.hpp"

namespace ibond {
namespace {

const std::filesystem::path kInput = std::filesystem::path(IBOND_SOURCE_DIR) / "tests" / "input";

std::string message(const std::vector<std::string>& args) {
  try {
    readCase(kInput / "valid_small.toml", parseSetOverrides(args));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CaseOverrides, SetReplacesKeysAndProtocolSegments) {
  const Case base = readCase(kInput / "valid_small.toml");
  const Case c = readCase(kInput / "valid_small.toml",
                          parseSetOverrides({"bond.youngs_modulus_Pa=3.5e9", "protocol[2].hold_s=0.25",
                                             "protocol[1].speed_m_per_s=2e-3", "agglomerate.bond_radius_ratio=0.3"}));
  EXPECT_EQ(c.bond.values.at("youngs_modulus_Pa"), 3.5e9);
  EXPECT_EQ(*c.protocol[1].hold_s, 0.25);
  EXPECT_EQ(c.protocol[0].speed_m_per_s, 2e-3);
  EXPECT_EQ(c.agglomerate.bond_radius_ratio, 0.3);
  EXPECT_EQ(c.protocol.size(), base.protocol.size());
  EXPECT_EQ(c.protocol[2].speed_m_per_s, base.protocol[2].speed_m_per_s);
  const Case m = readCase(kInput / "valid_small.toml", parseSetOverrides({"bond.model=elastic"}));
  EXPECT_EQ(m.bond.model, "elastic");
  // An integral value reaches an integer key as an integer, and a floating-point key as its value.
  const Case i = readCase(kInput / "valid_small.toml",
                          parseSetOverrides({"solver.max_newton_iterations=8", "bond.youngs_modulus_Pa=2000000000"}));
  EXPECT_EQ(i.solver.max_newton_iterations, 8);
  EXPECT_EQ(i.bond.values.at("youngs_modulus_Pa"), 2e9);
  EXPECT_NE(message({"solver.max_newton_iterations=8.5"}).find("expected an integer"), std::string::npos);
}

TEST(CaseOverrides, ErrorsNameTheArgument) {
  EXPECT_NE(message({"bond.youngs_modulus_Pa"}).find("--set 'bond.youngs_modulus_Pa': expected section.key=value"),
            std::string::npos);
  const std::string far = message({"protocol[9].speed_m_per_s=1"});
  EXPECT_NE(far.find("override key 'protocol[9].speed_m_per_s': no table protocol[9] (allowed: protocol[1] .. "
                     "protocol[3])"),
            std::string::npos)
      << far;
  const std::string range = message({"bond.youngs_modulus_Pa=-1"});
  EXPECT_NE(range.find("youngs_modulus_Pa"), std::string::npos) << range;
  EXPECT_NE(range.find("--set bond.youngs_modulus_Pa=-1"), std::string::npos) << range;
}

TEST(CaseOverrides, PlacementKeysAreRead) {
  const Case c = readCase(kInput / "valid_small.toml",
                          parseSetOverrides({"plate.preload_displacement_m=1e-8"}));
  EXPECT_FALSE(c.agglomerate.placement.has_value());
  const auto dir = std::filesystem::temp_directory_path() / "ibond_case_overrides";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kInput / "small_particles.csv", dir / "small_particles.csv",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(kInput / "small_bonds.csv", dir / "small_bonds.csv",
                             std::filesystem::copy_options::overwrite_existing);
  std::ifstream in(kInput / "valid_small.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("[material]"), 10,
               "[agglomerate.placement]\nrotation_axis = [0, 0, 1]\nrotation_angle_rad = 0.5\n"
               "translation_m = [1e-6, 0, 0]\n\n[material]");
  std::ofstream(dir / "placed.toml") << text;
  const Case p = readCase(dir / "placed.toml");
  ASSERT_TRUE(p.agglomerate.placement.has_value());
  EXPECT_EQ(*p.agglomerate.placement->rotation_axis, Vec3(0, 0, 1));
  EXPECT_EQ(p.agglomerate.placement->rotation_angle_rad, 0.5);
  EXPECT_EQ(*p.agglomerate.placement->translation_m, Vec3(1e-6, 0, 0));
  EXPECT_FALSE(p.agglomerate.placement->rest_on_pin);
}

}  // namespace
}  // namespace ibond
