// Placement on the pin (core/placement.hpp, io/placement_report.hpp; acceptance 5 of issue 4):
//   - the given transform is the rigid motion x' = R x + t (Rodrigues against hand values, distances kept);
//   - rest_on_pin turns a thin slab of spheres, given in a tilted orientation, flat (its height becomes its
//     thickness 2r, hand value) and centres it on the pin axis;
//   - the first pin contact of a sphere beyond the rim is on the rim (closed form);
//   - the example irregular agglomerate (cases/titania_irregular) settled under its preload: the net force of all
//     contacts with the rig (pin and plate forces computed from the contact geometry, independently of the
//     solver's force balance; the bond forces are internal) is below 1e-6 of the preload force, the pin carries
//     the plate force, and every contact with the rig is with the pin face, the pin rim or the plate.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "core/placement.hpp"
#include "io/agglomerate_input.hpp"
#include "io/case.hpp"
#include "io/placement_report.hpp"
#include "io/setup.hpp"
#include "solver/relaxation.hpp"
#include "solver/settle.hpp"
#include "solver/system.hpp"

#ifndef IBOND_SOURCE_DIR
#error "IBOND_SOURCE_DIR must point at the repository (tests/CMakeLists.txt)"
#endif

namespace ibond {
namespace {

TEST(Placement, GivenTransformIsTheRigidMotion) {
  const Mat3 R = axisAngleRotation(Vec3(0, 0, 2), std::numbers::pi / 2);
  EXPECT_LT((R * Vec3(1, 0, 0) - Vec3(0, 1, 0)).norm(), 1e-15);
  Agglomerate a;
  a.particles = {{0, Vec3(1e-5, 0, 0), 1e-6}, {1, Vec3(0, 2e-5, 3e-5), 2e-6}};
  PlacementInput p;
  p.rotation_axis = Vec3(1, 1, 0);
  p.rotation_angle_rad = 0.7;
  p.translation_m = Vec3(1e-6, -2e-6, 3e-6);
  const Agglomerate before = a;
  const PlacementRecord rec = applyPlacement(a, p, 0, 0);
  const Mat3 Rg = axisAngleRotation(Vec3(1, 1, 0), 0.7);
  for (int k = 0; k < 2; ++k)
    EXPECT_LT((a.particles[k].x - (Rg * before.particles[k].x + *p.translation_m)).norm(), 1e-20);
  EXPECT_NEAR((a.particles[0].x - a.particles[1].x).norm(), (before.particles[0].x - before.particles[1].x).norm(),
              1e-20);
  EXPECT_LT((rec.rotation - Rg).norm(), 1e-15);
  EXPECT_LT((rec.translation_m - *p.translation_m).norm(), 1e-20);
}

TEST(Placement, RestOnPinLaysASlabFlatOnTheAxis) {
  // 5 x 4 slab of touching spheres (r = 5 um) in the x-y plane, then tilted about an oblique axis
  const double r = 5e-6;
  Agglomerate a;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j) a.particles.push_back({i * 4 + j, Vec3(2 * r * i, 2 * r * j, 0), r});
  PlacementInput p;
  p.rotation_axis = Vec3(1, 2, 0.5);
  p.rotation_angle_rad = 1.1;
  p.rest_on_pin = true;
  const PlacementRecord rec = applyPlacement(a, p, 3e-6, -4e-6);
  std::cout << "slab: height " << rec.height_before_m << " m before, " << rec.height_after_m << " m after\n";
  EXPECT_NEAR(rec.height_after_m, 2 * r, 1e-6 * r);  // Nelder-Mead's tolerance
  EXPECT_GT(rec.height_before_m, 4 * r);
  Vec3 c(0, 0, 0);
  for (const Particle& q : a.particles) c += q.x / a.particles.size();
  EXPECT_NEAR(c.x(), 3e-6, 1e-18);
  EXPECT_NEAR(c.y(), -4e-6, 1e-18);
  EXPECT_EQ(rec.support_particles, 20);
}

TEST(Placement, FirstPinContactBeyondTheRimIsOnTheRim) {
  Agglomerate a;
  const double r = 5e-6, R = 30e-6;
  a.particles = {{0, Vec3(R + 3e-6, 0, 1e-6), r}};  // 3 um beyond the rim: touches the edge
  EXPECT_NEAR(pinFirstContactZ(a, 0, 0, R), 1e-6 - std::sqrt(r * r - 9e-12), 1e-18);
  a.particles.push_back({1, Vec3(0, 10e-6, 5e-6), r});  // over the face, higher
  EXPECT_NEAR(pinFirstContactZ(a, 0, 0, R), 1e-6 - std::sqrt(r * r - 9e-12), 1e-18);
  a.particles.push_back({2, Vec3(0, 0, -5e-6), r});  // over the face, lowest
  EXPECT_NEAR(pinFirstContactZ(a, 0, 0, R), -10e-6, 1e-18);
}

TEST(Placement, IrregularAgglomerateSettlesOnPinFaceAndRimInEquilibrium) {
  const Case c = readCase(std::filesystem::path(IBOND_SOURCE_DIR) / "cases/titania_irregular/titania_irregular.toml");
  AgglomerateReport rep;
  const Agglomerate a = loadAgglomerate(c, &rep);
  ASSERT_TRUE(rep.placement.has_value());
  const ibond::Setup setup = makeSetup(c, a);
  System sys(a, setup.config);
  const Segment& first = setup.segments.front();
  sys.plate() = {first.t_start, first.d_start, first.v};
  std::vector<double> y(sys.size()), atol(sys.size());
  sys.initialState(y.data());
  sys.absoluteTolerances(c.solver, atol.data());
  Relaxer relaxer(sys, c.solver, atol);
  settleUnderPreload(relaxer, first.t_start, y.data(), c.solver.max_step_s);
  const auto j = placementReport(c, sys, y, setup.config.plate_z0_m - first.d_start, rep.placement);
  const double preload = j["plate_force_N"].get<double>(), rel = j["net_force_relative_to_preload"].get<double>();
  std::cout << "titania_irregular settled: plate force " << preload << " N, pin force " << j["pin_force_N"]
            << " N, |net| / preload " << rel << ", contacts " << j["contact_counts"] << ", overhang "
            << j["overhang_beyond_pin_rim_m"] << " m, height " << rep.placement->height_before_m << " -> "
            << rep.placement->height_after_m << " m\n";
  EXPECT_GT(preload, 0);
  EXPECT_LT(rel, 1e-6);
  EXPECT_NEAR(j["pin_force_N"].get<double>(), preload, 1e-6 * preload);
  EXPECT_EQ(j["contact_counts"]["pin_side"].get<int>(), 0);
  EXPECT_GE(j["contact_counts"]["pin_face"].get<int>() + j["contact_counts"]["pin_rim"].get<int>(), 1);
  EXPECT_GE(j["contact_counts"]["plate"].get<int>(), 1);
  for (const auto& k : j["contacts"]) {
    const std::string body = k["body"];
    EXPECT_TRUE(body == "pin_face" || body == "pin_rim" || body == "plate") << body;
  }
}

}  // namespace
}  // namespace ibond
