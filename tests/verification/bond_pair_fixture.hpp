// Shared fixture of the bond-law analytic tests: one bond between two prescribed (clamped) spheres on the x axis,
// no walls, and the mode stiffnesses and relaxation times computed here from the section (independent of
// makeBondLaw). SI units.
#pragma once
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "models/bond_kinematics.hpp"
#include "models/registry.hpp"
#include "solver/integrator.hpp"
#include "solver/system.hpp"

namespace ibond::bond_pair {

constexpr double kR = 2.5e-6;     // particle radius [m]
constexpr double kL0 = 2 * kR;    // centre distance = bond length [m]
constexpr double kRb = 0.5 * kR;  // bond radius [m]
constexpr double kE = 2e9, kNu = 0.25, kEta = 1e7;
constexpr double kG = kE / (2 * (1 + kNu));

/// Stiffness and relaxation time of mode k (n, s1, s2, t, b1, b2).
inline double stiffness(int k) {
  const double A = std::numbers::pi * kRb * kRb, I = std::numbers::pi * std::pow(kRb, 4) / 4, J = 2 * I;
  const double K[6] = {kE * A, kG * A, kG * A, kG * J, kE * I, kE * I};
  return K[k] / kL0;
}
inline double relaxTime(int k) { return (k == 0 || k >= 4) ? kEta / kE : kEta / kG; }

inline const char* modeName(int k) {
  static const char* names[6] = {"normal", "shear1", "shear2", "twist", "bending1", "bending2"};
  return names[k];
}

struct Pair {
  Agglomerate agg;
  SystemConfig cfg;
  Vec3 n0, t0, s0;  // bond axis and the two body normals of the bond frame (as System builds them)
};

/// The pair with bond model `model` (E, nu as above, infinite strengths) and further bond parameters `extra`.
inline Pair makePair(const std::string& model, const std::map<std::string, double>& extra) {
  Pair p;
  p.agg.particles = {{0, Vec3(0, 0, 0), kR}, {1, Vec3(kL0, 0, 0), kR}};
  p.agg.bonds = {{0, 1, kRb}};
  p.n0 = Vec3::UnitX();
  p.t0 = anyNormal(p.n0);
  p.s0 = p.n0.cross(p.t0);
  SystemConfig& c = p.cfg;
  c.mode = SolverMode::QuasiStatic;
  c.material.density_kg_m3 = 3000;
  c.material.youngs_modulus_Pa = kE;
  c.material.poisson_ratio = kNu;
  std::map<std::string, double> bp{{"youngs_modulus_Pa", kE},   {"poisson_ratio", kNu},
                                   {"tensile_strength_Pa", kInf}, {"shear_strength_Pa", kInf}};
  for (const auto& [k, v] : extra) bp[k] = v;
  c.bond = resolveModelParams(*findModel("bond", model), bp, "test");
  c.contact = resolveModelParams(*findModel("contact", "hertz"), {}, "test");
  c.pin.top_z_m = -1.0;
  c.walls = false;
  c.prescribed = {1, 1};
  c.prescribed_velocity = {Vec3::Zero(), Vec3::Zero()};
  c.prescribed_angular_velocity = {Vec3::Zero(), Vec3::Zero()};
  return p;
}

/// World direction of mode k's measure (axis for n and t, the body normals for s and b).
inline Vec3 modeDirection(const Pair& p, int k) {
  return (k == 0 || k == 3) ? p.n0 : ((k == 1 || k == 4) ? p.t0 : p.s0);
}

/// The bond's reference as System builds it (axis n0, body normal t0, L0) — for measures computed by the test.
inline BondReference reference(const Pair& p) {
  BondReference r;
  r.L0 = kL0;
  r.cn_i = r.cn_j = p.n0;
  r.ct_i = r.ct_j = p.t0;
  return r;
}

/// The six bond measures u at state y (D state components per particle), from the positions and Gibbs vectors alone.
inline Vec6 measures(const Pair& p, const double* y, int D) {
  using M3 = Eigen::Map<const Vec3>;
  return bondKinematics<double>(reference(p), M3(y), M3(y + 3), M3(y + D), M3(y + D + 3)).u;
}

/// Constant-load driver: particle 0 clamped, particle 1 free under the dead load (force, torque) = F b_k, b_k the
/// particle-1 part of row k of B = du/dq at the reference configuration. At the reference the bond equilibrium
/// B_1^T f = F b_k then has the single solution f = F e_k (a pure generalised force F in mode k); as the pair
/// deforms by u, the other modes and the mode force change by O(u^2) relative (normal: exactly f_n = F; twist and
/// bending: f = F / cos(theta); shear: f_s = F L / L0, plus a normal force F u_s / L0; see test_creep_analytic.cpp).
inline void applyModeLoad(Pair& p, int k, double F) {
  const Vec3 x0 = p.agg.particles[0].x, x1 = p.agg.particles[1].x;
  const auto kin = bondKinematics<double>(reference(p), x0, Vec3::Zero(), x1, Vec3::Zero());
  p.cfg.prescribed = {1, 0};
  p.cfg.external_force = {Vec3::Zero(), F * kin.B.block<1, 3>(k, 6).transpose()};
  p.cfg.external_torque = {Vec3::Zero(), F * kin.B.block<1, 3>(k, 9).transpose()};
}

/// The tight integrator settings of the analytic bond tests: rtol 1e-9, atol 1e-21 m / 1e-16 rad (System's
/// per-component tolerances), steps of at most t_end / 20.
inline Integrator::Options tightOptions(const System& sys, double t_end) {
  SolverInput si;
  si.rtol = 1e-9;
  si.atol_position_m = 1e-21;
  si.atol_angle_rad = 1e-16;
  Integrator::Options o;
  o.rtol = si.rtol;
  o.atol.resize(sys.size());
  sys.absoluteTolerances(si, o.atol.data());
  o.max_step = t_end / 20;
  return o;
}

/// Steps `integ` (stop time t_end set) from y to t_end, y left at t_end; calls sample(t_s, y_s) at the n uniform
/// times t_end k / n (k = 1..n, the last exactly t_end), interpolated within the steps that reach them.
template <class Sample>
void sampleUniformly(Integrator& integ, Index size, double t_end, int n, double* y, Sample&& sample) {
  std::vector<double> ys(size);
  double t = 0;
  int next = 1;
  for (;;) {
    const auto status = integ.step(t, y);
    for (; next <= n; ++next) {
      const double ts = next == n ? t_end : t_end * next / n;
      if (ts > t) break;
      integ.interpolate(ts, ys.data());
      sample(ts, ys.data());
    }
    if (status == Integrator::Status::StopTime) break;
  }
}

/// The System's rhs and Jacobian (and, with `quadratures`, its energy quadrature rates) as integrator callbacks.
inline Integrator::Callbacks systemCallbacks(System& sys, bool quadratures = false) {
  Integrator::Callbacks cb;
  cb.rhs = [&sys](double t, const double* yy, double* f) { sys.rhs(t, yy, f); };
  cb.jacobian = [&sys](double t, const double* yy, double* v) { sys.jacobian(t, yy, v); };
  if (quadratures) cb.quadratures = [&sys](double t, const double* yy, double* q) { sys.quadratureRates(t, yy, q); };
  return cb;
}

}  // namespace ibond::bond_pair
