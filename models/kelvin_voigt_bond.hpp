// Kelvin–Voigt solid bond with a stiff instantaneous series spring, per mode k on the bonded-particle model of
// Potyondy & Cundall (2004). Kelvin–Voigt element: spring K_k parallel to a dashpot eta_k = K_k tau_k, creep
// u = F/K (1 - e^{-t/tau}) (Findley, Lai & Onaran, "Creep and relaxation of nonlinear viscoelastic materials", 1976,
// ch. 5, the Kelvin model).
//
// Why a series spring: a pure Kelvin–Voigt element has an infinite instantaneous stiffness (f = K u + eta du/dt),
// i.e. its force is a rate term. The quasi-static formulation of ibond is overdamped (dx/dt = F/c) and has no
// velocity states to carry eta du/dt, and in the inertial mode the dashpot alone would have no spring in series to
// bound the stiffness the integrator sees. So the element is carried by its displacement w_k as an internal variable
// and put in series with a stiff instantaneous spring r_g K_k (r_g = instantaneous_stiffness_ratio, default 100):
//   f_k     = r_g K_k (u_k - w_k)                      (the spring force: loads and breakage)
//   dw_k/dt = (f_k - K_k w_k) / (K_k tau_k)            (the Kelvin–Voigt element carries f_k)
// As r_g -> inf this tends to the pure Kelvin–Voigt element (u - w = f / (r_g K) -> 0); it is the standard linear
// solid in its Kelvin representation (Findley et al., ch. 5), instantaneous stiffness r_g K, relaxed stiffness
// r_g K / (1 + r_g). Creep under a constant generalised force F:
//   u(t) = F / (r_g K) + F / K (1 - e^{-t/tau})
// (retardation time tau); a held stretch relaxes with the shorter time tau / (1 + r_g).
// Modes k = (n, s1, s2, t, b1, b2), measures u_k of bond_kinematics.hpp; K_k and tau_k exactly as for the Maxwell bond
// (maxwell_bond.hpp: K = (E A, G A, G A, G J, E I, E I) / L0, tau = eta/E (n, b), eta/G (s, t), per-mode overrides
// tau_*_s; tau = inf: the dashpot never moves, f = r_g K u). The parallel dashpot of the inertial mode damps the
// ringing of the instantaneous spring: c_k = 2 zeta sqrt(m_eff r_g K_k) (the other models: K_k).
// Breakage part: the Potyondy–Cundall stresses (bondStresses, maxwell_bond.hpp) on the spring force f.
// Energy: stored 1/2 sum r_g K (u - w)^2 + 1/2 sum K w^2 (Q = -dE/dq), dissipation sum (f - K w) dw/dt
// = sum K tau (dw/dt)^2 >= 0, so that dE/dt = f du/dt - dissipation.
#pragma once
#include "models/maxwell_bond.hpp"

namespace ibond {

/// Elastic part: the series-spring force f = K_g (u - w), K_g = law.K2 = r_g K.
template <class S>
Eigen::Matrix<S, 6, 1> kelvinVoigtSpringForces(const BondLaw& law, const Eigen::Matrix<S, 6, 1>& u, const VecW& w) {
  Eigen::Matrix<S, 6, 1> f;
  for (int k = 0; k < 6; ++k) f[k] = law.K2[k] * (u[k] - w[k]);
  return f;
}

/// Viscous part: dw/dt = (K_g (u - w) - K w) / (K tau) into r[0..6).
inline void kelvinVoigtRates(const BondLaw& law, const Vec6& u, const VecW& w, VecW& r) {
  for (int k = 0; k < 6; ++k) r[k] = law.invTau[k] * (law.K2[k] * (u[k] - w[k]) - law.K[k] * w[k]) / law.K[k];
}

/// d(dw/dt)/du (diagonal) and d(dw/dt)/dw (diagonal) of mode k.
inline double kelvinVoigtRateDu(const BondLaw& law, int k) { return law.invTau[k] * law.K2[k] / law.K[k]; }
inline double kelvinVoigtRateDw(const BondLaw& law, int k) {
  return -law.invTau[k] * (law.K2[k] + law.K[k]) / law.K[k];
}

/// Stored energy 1/2 sum K_g (u - w)^2 + 1/2 sum K w^2 [J].
inline double kelvinVoigtEnergy(const BondLaw& law, const Vec6& u, const VecW& w) {
  double e = 0;
  for (int k = 0; k < 6; ++k) e += law.K2[k] * (u[k] - w[k]) * (u[k] - w[k]) + law.K[k] * w[k] * w[k];
  return 0.5 * e;
}

/// Dissipated power sum (f - K w) dw/dt [W].
inline double kelvinVoigtDissipation(const BondLaw& law, const Vec6& u, const VecW& w, const VecW& wdot) {
  double d = 0;
  for (int k = 0; k < 6; ++k) d += (law.K2[k] * (u[k] - w[k]) - law.K[k] * w[k]) * wdot[k];
  return d;
}

}  // namespace ibond
