// Burgers (four-parameter) solid bond: per mode k a Maxwell element (spring K1_k, dashpot eta1_k = K1_k tau1_k) in
// series with a Kelvin–Voigt element (spring K2_k, dashpot eta2_k = K2_k tau2_k), on the bonded-particle model of
// Potyondy & Cundall (2004) (Findley, Lai & Onaran, "Creep and relaxation of nonlinear viscoelastic materials", 1976,
// ch. 5, the four-parameter model: instantaneous, viscous-flow and delayed-elastic creep).
//
// Modes k = (n, s1, s2, t, b1, b2), measures u_k of bond_kinematics.hpp. The Maxwell part is the Maxwell bond
// (maxwell_bond.hpp): K1 = K = (E A, G A, G A, G J, E I, E I) / L0, tau1 = eta/E (n, b), eta/G (s, t), overrides
// tau_*_s. Kelvin–Voigt part: K2_k = r K1_k (r = kelvin_modulus_ratio), tau2 = eta2 / (r E) (n, b), eta2 / (r G)
// (s, t), eta2 = kelvin_viscosity_Pa_s (inf: the element never moves, a Maxwell bond). Two internal variables per
// mode (12 per bond, state order w1_0..w1_5, w2_0..w2_5): w1 the Maxwell dashpot, w2 the Kelvin–Voigt displacement.
//   f_k       = K1_k (u_k - w1_k - w2_k)                 (the spring force: loads and breakage)
//   dw1_k/dt  = f_k / (K1_k tau1_k)
//   dw2_k/dt  = (f_k - K2_k w2_k) / (K2_k tau2_k)
// Creep under a constant generalised force F:  u(t) = F/K1 + F t / (K1 tau1) + F/K2 (1 - e^{-t/tau2});
// unloaded at t1 (F -> 0): u = w1 + w2 with w1 = F t1 / (K1 tau1) kept (the Maxwell flow is permanent) and
// w2 = F/K2 (1 - e^{-t1/tau2}) e^{-(t - t1)/tau2} recovered.
// The parallel dashpot of the inertial mode is c_k = 2 zeta sqrt(m_eff K1_k), as for the Maxwell bond.
// Breakage part: the Potyondy–Cundall stresses (bondStresses, maxwell_bond.hpp) on f.
// Energy: stored 1/2 sum K1 (u - w1 - w2)^2 + 1/2 sum K2 w2^2 (Q = -dE/dq), dissipation
// sum f dw1/dt + (f - K2 w2) dw2/dt = sum K1 tau1 (dw1/dt)^2 + K2 tau2 (dw2/dt)^2 >= 0.
#pragma once
#include "models/maxwell_bond.hpp"

namespace ibond {

/// Elastic part: f = K1 (u - w1 - w2).
template <class S>
Eigen::Matrix<S, 6, 1> burgersSpringForces(const BondLaw& law, const Eigen::Matrix<S, 6, 1>& u, const VecW& w) {
  Eigen::Matrix<S, 6, 1> f;
  for (int k = 0; k < 6; ++k) f[k] = law.K[k] * (u[k] - w[k] - w[6 + k]);
  return f;
}

/// Viscous part: (dw1/dt, dw2/dt) into r[0..12).
inline void burgersRates(const BondLaw& law, const Vec6& u, const VecW& w, VecW& r) {
  for (int k = 0; k < 6; ++k) {
    const double e = u[k] - w[k] - w[6 + k];  // f / K1
    r[k] = law.invTau[k] * e;
    r[6 + k] = law.invTau2[k] * (law.K[k] * e - law.K2[k] * w[6 + k]) / law.K2[k];
  }
}

/// Stored energy 1/2 sum K1 (u - w1 - w2)^2 + 1/2 sum K2 w2^2 [J].
inline double burgersEnergy(const BondLaw& law, const Vec6& u, const VecW& w) {
  double e = 0;
  for (int k = 0; k < 6; ++k) {
    const double d = u[k] - w[k] - w[6 + k];
    e += law.K[k] * d * d + law.K2[k] * w[6 + k] * w[6 + k];
  }
  return 0.5 * e;
}

/// Dissipated power sum f dw1/dt + (f - K2 w2) dw2/dt [W].
inline double burgersDissipation(const BondLaw& law, const Vec6& u, const VecW& w, const VecW& wdot) {
  double d = 0;
  for (int k = 0; k < 6; ++k) {
    const double f = law.K[k] * (u[k] - w[k] - w[6 + k]);
    d += f * wdot[k] + (f - law.K2[k] * w[6 + k]) * wdot[6 + k];
  }
  return d;
}

}  // namespace ibond
