// Frictionless Hertz normal contact with Tsuji-type damping, for sphere–plate, sphere–pin and sphere–sphere.
//
//   overlap delta > 0, approach rate r = d(delta)/dt, E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2),
//   R* = r (wall) or r_i r_j / (r_i + r_j), m* = m (wall) or m_i m_j / (m_i + m_j)
//   elastic part:  F_e = 4/3 E* sqrt(R*) delta^(3/2)          (Hertz 1882; Johnson, Contact Mechanics, eq. 4.22)
//                  k(delta) = dF_e/d(delta) = 2 E* sqrt(R* delta),  energy U = 8/15 E* sqrt(R*) delta^(5/2)
//   damping part:  F_d = 2 zeta sqrt(m* k(delta)) r            (Tsuji et al. 1992 form: vanishes at delta = 0)
// The normal force F = F_e + F_d acts along the contact normal, pushing the bodies apart. In the quasi-static mode
// F_d is off (zeta = 0): the drag of the overdamped formulation dissipates instead.
// The Jacobian of F_d is singular like delta^(-3/4) at delta -> 0; delta in sqrt(k) is floored at 1e-9 R*.
#pragma once
#include <cmath>

#include "models/autodiff.hpp"

namespace ibond {

struct HertzLaw {
  double Estar = 0;  ///< effective modulus [Pa]
  double Rstar = 0;  ///< effective radius [m]
  double mstar = 0;  ///< effective mass [kg]
  double zeta = 0;   ///< damping ratio [1]
  double Rlin = 0;   ///< linear_spring_dashpot with stiffness_modulus_Pa: 2 r_a r_b / (r_a + r_b) [m], a wall r_b = r_a
};

inline double effectiveModulus(double E1, double nu1, double E2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / E1 + (1 - nu2 * nu2) / E2);
}

/// Damping coefficient c(delta) = 2 zeta sqrt(m* k(delta)) [N s/m] of F_d = c rate, delta floored at 1e-9 R*.
template <class S>
S hertzDampingCoefficient(const HertzLaw& law, const S& delta) {
  using std::sqrt;
  const S dfl = val(delta) > 1e-9 * law.Rstar ? delta : S(1e-9 * law.Rstar);
  const S k = 2 * law.Estar * std::sqrt(law.Rstar) * sqrt(dfl);
  return 2 * law.zeta * sqrt(law.mstar * k);
}

/// Normal force F(delta, rate) [N] for delta > 0 (zero otherwise), any scalar type.
template <class S>
S hertzNormalForce(const HertzLaw& law, const S& delta, const S& rate) {
  if (val(delta) <= 0) return S(0.0);
  using std::sqrt;
  const S sq = sqrt(delta);
  S F = (4.0 / 3.0) * law.Estar * std::sqrt(law.Rstar) * delta * sq;
  if (law.zeta > 0) F += hertzDampingCoefficient(law, delta) * rate;
  return F;
}

/// Elastic energy stored in the contact [J].
inline double hertzEnergy(const HertzLaw& law, double delta) {
  return delta > 0 ? (8.0 / 15.0) * law.Estar * std::sqrt(law.Rstar) * std::pow(delta, 2.5) : 0.0;
}

/// Dissipated power of the damping part [W].
inline double hertzDampingPower(const HertzLaw& law, double delta, double rate) {
  if (delta <= 0 || law.zeta <= 0) return 0;
  return hertzDampingCoefficient(law, delta) * rate * rate;
}

/// Contact of a sphere with a body: outward normal (from the body to the sphere centre) and overlap [m].
template <class S>
struct ContactGeometry {
  V3<S> normal;
  S delta;
};

/// Sphere (centre p, radius r) against the loading pin: a solid cylinder of radius R about the vertical axis
/// through (cx, cy), with its flat end face at z = zt; the rim of the face is an edge:
///   face (rho <= R):        normal e_z, delta = r - (z - zt)
///   rim  (rho > R, z >= zt): e = ((rho - R) e_rho, z - zt), normal e / |e|, delta = r - |e|
///   side (rho > R, z < zt):  normal e_rho, delta = r - (rho - R)
template <class S>
ContactGeometry<S> pinContact(const V3<S>& p, double r, double cx, double cy, double R, double zt) {
  const S rx = p.x() - cx, ry = p.y() - cy;
  const double rho = std::hypot(val(rx), val(ry));
  ContactGeometry<S> c;
  if (rho <= R) {
    c.normal << S(0.0), S(0.0), S(1.0);
    c.delta = r - (p.z() - zt);
    return c;
  }
  const S rh = sqrt(rx * rx + ry * ry);
  V3<S> e;
  e << rx * (1 - R / rh), ry * (1 - R / rh), val(p.z()) >= zt ? S(p.z() - zt) : S(0.0);
  const S dist = e.norm();
  c.normal = e / dist;
  c.delta = r - dist;
  return c;
}

/// Sphere against the plate, a plane at height zp with its face downwards.
template <class S>
ContactGeometry<S> plateContact(const V3<S>& p, double r, double zp) {
  ContactGeometry<S> c;
  c.normal << S(0.0), S(0.0), S(-1.0);
  c.delta = p.z() + r - zp;
  return c;
}

}  // namespace ibond
