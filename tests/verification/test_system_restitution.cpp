// Restitution coefficient as the user's parameter of the damped Hertz contact, in the assembled System (inertial
// mode, CVODES): a free sphere moving at v0 toward the plate (no gravity, plate at rest, pin far away) rebounds at
// -e v0, with zeta set from `restitution_coefficient` through hertz_restitution.hpp.
//
// Reference: the map e(zeta) of hertz_restitution.hpp (its own convergence checked in test_hertz_restitution.cpp),
// whose nondimensional impact equation makes e independent of material, size and impact speed. The System's run
// must reproduce the requested e within 2 % (issue 3 acceptance item) at impact speeds over two decades (0.01, 0.1,
// 1 m/s), for "hertz" and "hertz_mindlin" (normal impact: no tangential load), and for "linear_spring_dashpot"
// against its closed form e = exp(-pi zeta / sqrt(1 - zeta^2)) (linear_spring_dashpot.hpp; the dashpot force is
// nonzero at delta = 0, so the run re-initialises at the contact onset and release). The measured e is the ratio of the
// sphere's velocity after the contact has ended (one contact_on and one contact_off event) to v0.
// The explicit integrator on the same impacts: ExplicitIntegratorMatchesTheModelAndCvodes (below).
// Also: both damping_ratio and restitution_coefficient given is an error naming both keys.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <map>
#include <string>

#include "core/errors.hpp"
#include "models/registry.hpp"
#include "solver/simulation.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

constexpr double kR = 2.5e-6, kRho = 3000, kEp = 2e9, kNup = 0.25, kEw = 200e9, kNuw = 0.3;
constexpr double kKn = 1e4;  ///< linear_spring_dashpot stiffness [N/m]

struct Impact {
  double e_measured;
  int on, off;
};

Impact impact(const std::string& model, double e, double v0, IntegratorChoice integrator = IntegratorChoice::Cvode,
              double explicit_safety_factor = 0.2) {
  SystemConfig c;
  c.mode = SolverMode::Inertial;
  c.material.density_kg_m3 = kRho;
  c.material.youngs_modulus_Pa = kEp;
  c.material.poisson_ratio = kNup;
  c.bond = resolveModelParams(*findModel("bond", "elastic"), {}, "test");
  const bool lsd = model == "linear_spring_dashpot";
  std::map<std::string, double> given{{"restitution_coefficient", e}};
  if (lsd) given["normal_stiffness_N_per_m"] = kKn;
  c.contact = resolveModelParams(*findModel("contact", model), given, "test");
  c.pin.radius_m = 10 * kR;
  c.pin.youngs_modulus_Pa = c.plate.youngs_modulus_Pa = kEw;
  c.pin.poisson_ratio = c.plate.poisson_ratio = kNuw;
  c.pin.top_z_m = -100 * kR;  // far below: never touched
  // Hertz impact scales (hertz_restitution.hpp): delta0 = (m v0^2 / k_H)^(2/5), t0 = delta0 / v0.
  const double Estar = 1.0 / ((1 - kNup * kNup) / kEp + (1 - kNuw * kNuw) / kEw);
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * std::pow(kR, 3), kH = 4.0 / 3.0 * Estar * std::sqrt(kR);
  // linear spring: t0 = sqrt(m / k_n) (the contact lasts ~pi t0), delta0 = v0 t0
  const double delta0 = lsd ? v0 * std::sqrt(m / kKn) : std::pow(m * v0 * v0 / kH, 0.4), t0 = delta0 / v0;
  const double gap = 0.5 * delta0;
  c.plate_z0_m = kR + gap;  // sphere at the origin moving up (+z) toward the plate face
  Agglomerate a;
  a.particles = {{1, Vec3(0, 0, 0), kR}};
  System sys(a, c);
  RunSettings rs;
  rs.solver.mode = SolverMode::Inertial;
  rs.solver.integrator = integrator;
  rs.solver.explicit_safety_factor = explicit_safety_factor;
  rs.solver.rtol = 1e-9;
  rs.solver.atol_position_m = 1e-7 * delta0;
  rs.solver.atol_velocity_m_per_s = 1e-9 * v0;
  rs.solver.max_step_s = 0.05 * t0;
  rs.samples_per_segment = 10;
  rs.start_state.assign(sys.size(), 0.0);
  sys.initialState(rs.start_state.data());
  rs.start_state[8] = v0;  // v_z
  const double t_end = gap / v0 + 15 * t0;  // the contact lasts ~3.2 t0 (longer with damping)
  const RunResult r = runSimulation(sys, {{"flight", 0.0, t_end, 0.0, 0.0}}, rs);
  Impact out{-r.final_state[8] / v0, 0, 0};
  for (const EventRecord& ev : r.events) out.on += ev.kind == "contact_on", out.off += ev.kind == "contact_off";
  return out;
}

TEST(SystemRestitution, SphereOnPlateReboundsWithTheSetRestitution) {
  double worst = 0;
  for (const std::string model : {"hertz", "hertz_mindlin", "linear_spring_dashpot"})
    for (double e : {0.9, 0.5, 0.2})
      for (double v0 : {0.01, 0.1, 1.0}) {
        const Impact im = impact(model, e, v0);
        const double err = std::abs(im.e_measured - e) / e;
        worst = std::max(worst, err);
        EXPECT_LT(err, 0.02) << model << " e = " << e << " v0 = " << v0 << ": measured " << im.e_measured;
        EXPECT_EQ(im.on, 1) << model << " e = " << e << " v0 = " << v0;
        EXPECT_EQ(im.off, 1) << model << " e = " << e << " v0 = " << v0;
      }
  std::cout << "[restitution] System impacts (hertz, hertz_mindlin, linear_spring_dashpot; e = 0.9, 0.5, 0.2; v0 = 0.01..1 m/s): max rel. "
               "error of e "
            << worst << "\n";
}

// The explicit integrator (explicit_integrator.hpp) on the same impacts: the restitution of the model within 2 %
// and within 1 % of the CVODES run (2 % for linear_spring_dashpot; the explicit step follows the contact stiffness
// of the current overlap). hertz at
// the default safety factor 0.2; linear_spring_dashpot at 0.02: its dashpot force jumps at delta = 0, which the
// explicit run meets at step granularity, a first-order error whose sign depends on where the onset falls in a step
// (measured at e = 0.5, v0 = 0.1 m/s: +3.1 % at S = 0.2, -0.6 % at 0.1, +1.3 % at 0.05, +0.08 % at 0.025, +0.5 % at
// 0.0125; hertz, whose force is smooth at the onset: -0.3 %, +0.2 %, +0.07 %, +0.01 %).
TEST(SystemRestitution, ExplicitIntegratorMatchesTheModelAndCvodes) {
  double worst = 0, worst_cv = 0;
  for (const std::string model : {"hertz", "linear_spring_dashpot"})
    for (double e : {0.9, 0.5, 0.2})
      for (double v0 : {0.01, 1.0}) {
        const double S = model == "hertz" ? 0.2 : 0.02;
        const Impact ex = impact(model, e, v0, IntegratorChoice::Explicit, S), cv = impact(model, e, v0);
        const double err = std::abs(ex.e_measured - e) / e, err_cv = std::abs(ex.e_measured - cv.e_measured) / e;
        worst = std::max(worst, err), worst_cv = std::max(worst_cv, err_cv);
        EXPECT_LT(err, 0.02) << model << " e = " << e << " v0 = " << v0 << ": explicit " << ex.e_measured;
        EXPECT_LT(err_cv, model == "hertz" ? 0.01 : 0.02) << model << " e = " << e << " v0 = " << v0 << ": explicit " << ex.e_measured
                                << ", cvodes " << cv.e_measured;
        EXPECT_EQ(ex.on, 1) << model << " e = " << e << " v0 = " << v0;
        EXPECT_EQ(ex.off, 1) << model << " e = " << e << " v0 = " << v0;
      }
  std::cout << "[restitution] explicit integrator: max rel. error of e " << worst << " (vs the model), " << worst_cv
            << " (vs cvodes)\n";
}

TEST(SystemRestitution, DampingRatioAndRestitutionAreAlternatives) {
  for (const char* model : {"hertz", "hertz_mindlin"}) {
    try {
      resolveModelParams(*findModel("contact", model), {{"damping_ratio", 0.2}, {"restitution_coefficient", 0.5}},
                         "case.toml:3: contact");
      ADD_FAILURE() << model << ": both accepted";
    } catch (const InputError& ex) {
      const std::string msg = ex.what();
      EXPECT_NE(msg.find("damping_ratio"), std::string::npos) << msg;
      EXPECT_NE(msg.find("restitution_coefficient"), std::string::npos) << msg;
      EXPECT_NE(msg.find("case.toml:3"), std::string::npos) << msg;
    }
    const ModelParams p = resolveModelParams(*findModel("contact", model), {{"restitution_coefficient", 0.5}}, "t");
    EXPECT_FALSE(p.has("damping_ratio")) << model;
    const ModelParams q = resolveModelParams(*findModel("contact", model), {}, "t");
    EXPECT_FALSE(q.has("restitution_coefficient")) << model;
    EXPECT_EQ(q["damping_ratio"], 0.3) << model;
  }
}

}  // namespace
}  // namespace ibond
