// Verification of the bond bending, shear, axial and torsion stiffness on a clamped chain (cantilever beam).
//
// A straight chain of n + 1 touching spheres (radius r) along x, n bonds of radius R_b = r/2. Bond-length
// convention: L0 = centre distance = 2 r, beam length L = n L0 from the clamped centre (particle 0, prescribed
// at rest: position and rotation fixed) to the loaded tip centre (particle n). Elastic bonds, E = 2e9 Pa,
// nu = 0.25; A = pi R_b^2, I = pi R_b^4 / 4, J = 2 I, G = E / (2 (1 + nu)). Static equilibrium by
// Relaxer::relax (quasi-static mode, h_ref = 1e-2 s; converged flag checked), in four variants: plain
// pseudo-transient continuation (one factorisation per iteration), with chord steps on a kept factorisation (the
// default), with preconditioned GMRES for fresh steps (linear_solver = gmres), each on the energy merit (the
// default; the tip force has the potential -F . x, the tip torque none, so the torsion cases run on the residual
// merit), and chord steps on the residual merit (relaxation_merit = "residual"); all four must meet the same
// tolerances. Loads are small (tip deflection 1e-3 L). Each case runs with elastic bonds and with Maxwell bonds
// (viscosity 1e9 Pa s): the relaxation holds the Maxwell variables at their initial zero, so the chain responds
// as the elastic one, and the relaxer's linear algebra runs on the fast block of the system (particle rows and
// columns only, relaxation.hpp) rather than on all of it; the Maxwell variables must come out unchanged.
//   transverse tip force F:  Timoshenko cantilever with shear factor kappa = 1 (a bond's shear spring is
//       G A / L0, no section correction):  delta = F L^3 / (3 E I) + F L / (G A);   tip rotation F L^2 / (2 E I).
//       Tolerance 2 % (the brief). The chain itself is solved exactly by the discrete formula
//       delta_chain = F L^3/(3 E I) - F L L0^2/(12 E I) + F L/(G A) (bending moment at bond k = F (n - k - 1/2) L0,
//       node rotations exact, deflection by the trapezoidal rule); checked to 1e-4 (geometric nonlinearity ~1e-6).
//   axial tip force F:        delta = F L / (E A);  tolerance 1e-6 (the chain is exact).
//   torque T about the axis:  phi = T L / (G J);    tolerance 1e-5 (sin-measure nonlinearity ~(T L0/GJ)^2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "models/registry.hpp"
#include "solver/relaxation.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

constexpr double kR = 2.5e-6, kL0 = 2 * kR, kRb = 0.5 * kR;
constexpr double kE = 2e9, kNu = 0.25, kG = kE / (2 * (1 + kNu));
const double kA = std::numbers::pi * kRb * kRb, kI = std::numbers::pi * std::pow(kRb, 4) / 4, kJ = 2 * kI;

struct Chain {
  Agglomerate agg;
  SystemConfig cfg;
};

Chain makeChain(int n, const std::string& bond_model) {
  Chain c;
  for (int k = 0; k <= n; ++k) c.agg.particles.push_back({k, Vec3(k * kL0, 0, 0), kR});
  for (int k = 0; k < n; ++k) c.agg.bonds.push_back({k, k + 1, kRb});
  SystemConfig& s = c.cfg;
  s.mode = SolverMode::QuasiStatic;
  s.material.density_kg_m3 = 3000;
  s.material.youngs_modulus_Pa = kE;
  s.material.poisson_ratio = kNu;
  s.bond = resolveModelParams(*findModel("bond", bond_model),
                              {{"youngs_modulus_Pa", kE}, {"poisson_ratio", kNu}, {"tensile_strength_Pa", kInf},
                               {"shear_strength_Pa", kInf}},
                              "test");
  s.contact = resolveModelParams(*findModel("contact", "hertz"), {}, "test");
  s.pin.top_z_m = -1.0;
  s.walls = false;
  s.prescribed.assign(n + 1, 0);
  s.prescribed[0] = 1;  // clamped
  s.external_force.assign(n + 1, Vec3::Zero());
  s.external_torque.assign(n + 1, Vec3::Zero());
  return c;
}

struct Solved {
  std::vector<double> y, y0;
  RelaxationStats st;
  int D = 6;
  Index internal = 0;             ///< number of Maxwell variables (components past the fast ones)
  bool internal_frozen = false;   ///< they are bit for bit as before the relaxation
};

/// The relaxation variants under test (relaxation.hpp).
enum class RelaxVariant { Plain, Chord, ChordGmres, ChordResidual };
const char* variantName(RelaxVariant v) {
  return v == RelaxVariant::Plain            ? "plain"
         : v == RelaxVariant::Chord          ? "chord"
         : v == RelaxVariant::ChordGmres     ? "chord+gmres"
                                             : "chord, residual merit";
}

Solved solveStatic(const Chain& c, RelaxVariant v) {
  System sys(c.agg, c.cfg);
  Solved s;
  s.D = sys.dofs();
  s.y.resize(sys.size());
  sys.initialState(s.y.data());
  s.y0 = s.y;
  SolverInput si;
  si.rtol = 1e-8;
  // Angle weights matched to the position weights over the particle radius (a rotation by atol_angle moves the
  // surface by atol_position): the pseudo-transient iteration accepts a step only if the WRMS residual decreases,
  // and with much tighter angle weights it stalls (see the report). h_ref = 1e-2 s (> the slowest drag time of the
  // chain, c / (3 E I / L^3) ~ 2e-3 s): with h_ref = 1 s the criterion || h_ref f_s || < 1e-2 asks for a force
  // balance below the round-off of the axial bond forces (K_n * eps * |x| ~ 1e-17 N) and is never met.
  si.atol_position_m = 1e-14;
  si.atol_angle_rad = 1e-14 / kR;
  std::vector<double> atol(sys.size());
  sys.absoluteTolerances(si, atol.data());
  Relaxer relaxer(sys, si.rtol, atol, SparseLu{}, v != RelaxVariant::Plain, v == RelaxVariant::ChordGmres, 0,
                  v == RelaxVariant::ChordResidual ? RelaxationMerit::Residual : RelaxationMerit::Energy);
  s.st = relaxer.relax(0.0, s.y.data(), /*h_ref=*/1e-2, /*tol=*/1e-2, /*max_iter=*/60);
  const Index ns = sys.fastComponents();
  s.internal = sys.size() - ns;
  s.internal_frozen = std::equal(s.y.begin() + ns, s.y.end(), s.y0.begin() + ns);
  return s;
}

Vec3 pos(const Solved& s, int p) { return Eigen::Map<const Vec3>(s.y.data() + p * s.D); }
Vec3 gibbs(const Solved& s, int p) { return Eigen::Map<const Vec3>(s.y.data() + p * s.D + 3); }
double angle(const Vec3& g) { return 2 * std::atan(g.norm()); }

class BeamChain : public ::testing::TestWithParam<std::tuple<int, RelaxVariant, std::string>> {};

/// The Maxwell chain has its internal variables (6 per bond, one per mode), the elastic one none; both come out unchanged.
void expectInternals(const Solved& s, int n, const std::string& model) {
  EXPECT_EQ(s.internal, model == "maxwell" ? 6 * n : 0);
  EXPECT_TRUE(s.internal_frozen);
}

TEST_P(BeamChain, TransverseTipLoadBendingAndShear) {
  const auto [n, variant, model] = GetParam();
  const double L = n * kL0;
  const double F = 3 * kE * kI * 1e-3 / (L * L);  // Euler-Bernoulli tip deflection 1e-3 L
  const Vec3 dir(0, std::cos(0.4), std::sin(0.4));  // any transverse direction (round section)
  Chain c = makeChain(n, model);
  c.cfg.external_force[n] = F * dir;
  const Solved s = solveStatic(c, variant);
  expectInternals(s, n, model);
  ASSERT_TRUE(s.st.converged) << "residual " << s.st.residual << " after " << s.st.iterations << " iterations";
  const Vec3 u = pos(s, n) - Vec3(L, 0, 0);
  const double delta = u.dot(dir);
  const double eb = F * L * L * L / (3 * kE * kI), shear = F * L / (kG * kA);
  const double chain = eb - F * L * kL0 * kL0 / (12 * kE * kI) + shear;
  const double rot = angle(gibbs(s, n)), rot_exact = F * L * L / (2 * kE * kI);
  std::cout << "[beam bending n=" << n << ", " << variantName(variant) << ", " << model << " bonds] delta/(EB+shear) - 1 = " << delta / (eb + shear) - 1
            << ", delta/delta_chain - 1 = " << delta / chain - 1 << ", shear share " << shear / eb
            << ", rotation/(F L^2/2EI) - 1 = " << rot / rot_exact - 1 << " (" << s.st.iterations << " iterations)\n";
  EXPECT_NEAR(delta, eb + shear, 0.02 * (eb + shear));
  EXPECT_NEAR(delta, chain, 1e-4 * chain);
  EXPECT_NEAR(rot, rot_exact, 1e-4 * rot_exact);
  // Tip rotation axis: about dir x ... the beam bends towards dir, so it rotates about e_x x dir.
  EXPECT_NEAR(gibbs(s, n).normalized().dot(Vec3::UnitX().cross(dir)), 1.0, 1e-6);
  // No out-of-plane deflection; axial shortening is second order (~ delta^2 / L).
  EXPECT_LT(std::abs(u.dot(Vec3::UnitX().cross(dir))), 1e-6 * delta);
  EXPECT_LT(std::abs(u.x()), 1e-2 * delta);
  // Clamp stays put.
  EXPECT_EQ(pos(s, 0), Vec3::Zero());
  EXPECT_EQ(gibbs(s, 0), Vec3::Zero());
}

TEST_P(BeamChain, AxialTipLoad) {
  const auto [n, variant, model] = GetParam();
  const double L = n * kL0, F = kE * kA * 1e-3;  // strain 1e-3
  Chain c = makeChain(n, model);
  c.cfg.external_force[n] = Vec3(F, 0, 0);
  const Solved s = solveStatic(c, variant);
  expectInternals(s, n, model);
  ASSERT_TRUE(s.st.converged) << "residual " << s.st.residual;
  const double delta = pos(s, n).x() - L, exact = F * L / (kE * kA);
  std::cout << "[beam axial n=" << n << ", " << variantName(variant) << ", " << model << " bonds] delta/(F L/EA) - 1 = " << delta / exact - 1 << "\n";
  EXPECT_NEAR(delta, exact, 1e-6 * exact);
  for (int k = 1; k <= n; ++k) EXPECT_NEAR(pos(s, k).x() - k * kL0, k * exact / n, 1e-6 * exact) << k;
}

TEST_P(BeamChain, TorsionTipTorque) {
  const auto [n, variant, model] = GetParam();
  const double L = n * kL0, T = kG * kJ * 1e-3 / L;  // tip twist 1e-3 rad
  Chain c = makeChain(n, model);
  c.cfg.external_torque[n] = Vec3(T, 0, 0);
  const Solved s = solveStatic(c, variant);
  expectInternals(s, n, model);
  ASSERT_TRUE(s.st.converged) << "residual " << s.st.residual;
  const Vec3 g = gibbs(s, n);
  const double phi = angle(g), exact = T * L / (kG * kJ);
  std::cout << "[beam torsion n=" << n << ", " << variantName(variant) << ", " << model << " bonds] phi/(T L/GJ) - 1 = " << phi / exact - 1 << "\n";
  EXPECT_NEAR(phi, exact, 1e-5 * exact);
  EXPECT_NEAR(g.normalized().x(), 1.0, 1e-9);
  EXPECT_LT((pos(s, n) - Vec3(L, 0, 0)).norm(), 1e-6 * L * exact);  // pure twist, no displacement
}

INSTANTIATE_TEST_SUITE_P(Beam, BeamChain,
                         ::testing::Combine(::testing::Values(10, 20),
                                            ::testing::Values(RelaxVariant::Plain, RelaxVariant::Chord,
                                                              RelaxVariant::ChordGmres, RelaxVariant::ChordResidual),
                                            ::testing::Values(std::string("elastic"), std::string("maxwell"))),
                         [](const auto& info) {
                           const RelaxVariant v = std::get<1>(info.param);
                           std::string name(1, 'n');  // (operator+ on a literal trips GCC 12 -Wrestrict)
                           name += std::to_string(std::get<0>(info.param));
                           name += v == RelaxVariant::Plain        ? "_Plain"
                                   : v == RelaxVariant::Chord      ? "_Chord"
                                   : v == RelaxVariant::ChordGmres ? "_ChordGmres"
                                                                   : "_ChordResidual";
                           name += '_';
                           name += std::get<2>(info.param);
                           return name;
                         });

}  // namespace
}  // namespace ibond
