// Set-up shared by the tests of spheres between the pin face and the plate (test_hertz.cpp: the Hertz wall
// contacts; test_drag_frame.cpp: the quasi-static drag frame; test_machine_compliance.cpp: the compliant rig):
// spheres of radius kR with hydrated titania-like binder values (E = 2 GPa, nu = 0.25, rho = 3000 kg/m^3), a steel
// pin (radius 40 um) and plate (E = 200 GPa, nu = 0.3), quasi-static mode, elastic bonds, frictionless hertz
// contacts. SI units.
#pragma once
#include "models/registry.hpp"
#include "solver/system.hpp"

namespace ibond::sphere_walls_test {

constexpr double kR = 2.5e-6;                          // sphere radius [m]
constexpr double kEp = 2e9, kNup = 0.25, kRho = 3000;  // sphere [Pa], [1], [kg/m^3]
constexpr double kEw = 200e9, kNuw = 0.3;              // pin and plate (steel) [Pa], [1]

/// 1/E* = (1 - nu_p^2)/E_p + (1 - nu_w^2)/E_w of the sphere on either wall [Pa].
inline double estarWall() { return 1.0 / ((1 - kNup * kNup) / kEp + (1 - kNuw * kNuw) / kEw); }

inline SystemConfig wallConfig() {
  SystemConfig c;
  c.mode = SolverMode::QuasiStatic;
  c.material.density_kg_m3 = kRho;
  c.material.youngs_modulus_Pa = kEp;
  c.material.poisson_ratio = kNup;
  c.bond = resolveModelParams(*findModel("bond", "elastic"), {}, "test");
  c.contact = resolveModelParams(*findModel("contact", "hertz"), {}, "test");
  c.pin.radius_m = 40e-6;
  c.pin.youngs_modulus_Pa = kEw;
  c.pin.poisson_ratio = kNuw;
  c.plate.youngs_modulus_Pa = kEw;
  c.plate.poisson_ratio = kNuw;
  c.walls = true;
  return c;
}

}  // namespace ibond::sphere_walls_test
