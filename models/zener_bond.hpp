// Standard linear solid (Zener) bond: per mode a spring K_inf,k in parallel with a Maxwell element (K_k, tau_k),
// on the bonded-particle model of Potyondy & Cundall (2004); the three-parameter solid of linear viscoelasticity
// (Findley, Lai & Onaran, "Creep and relaxation of nonlinear viscoelastic materials", 1976, ch. 5; Zener 1948).
//
// Modes k = (n, s1, s2, t, b1, b2) with the measures u_k of bond_kinematics.hpp; K_k and tau_k exactly as for the
// Maxwell bond (maxwell_bond.hpp: K = (E A, G A, G A, G J, E I, E I) / L0, tau = eta/E (n, b), eta/G (s, t), per-mode
// overrides tau_*_s), E being the modulus of the Maxwell arm; K_inf,k = r K_k with r = relaxed_modulus_ratio.
// Elastic part   (springs):  f_k = K_inf,k u_k + K_k (u_k - w_k)
// Viscous part   (dashpot):  dw_k/dt = (u_k - w_k) / tau_k          (the Maxwell rates, maxwellRates)
// Particle loads Q = -B^T f (bondLoads of maxwell_bond.hpp), optional parallel dashpots c_k as for Maxwell.
// Instantaneous stiffness (1 + r) K, relaxed stiffness r K: a held stretch u0 relaxes as
//   f_k(t) = (K_inf,k + K_k e^{-t/tau_k}) u0;  a constant rate u = v t gives f_k = K_inf,k v t + K_k v tau_k (1 - e^{-t/tau_k}).
// Breakage part: the Potyondy–Cundall stresses of maxwell_bond.hpp (bondStresses) on the total spring force f.
// Energy: stored 1/2 sum K_inf u^2 + 1/2 sum K (u - w)^2 (Q = -dE/dq), dissipation sum K (u - w)^2 / tau.
#pragma once
#include "models/maxwell_bond.hpp"

namespace ibond {

/// Elastic part: total spring forces f = K_inf u + K (u - w).
template <class S>
Eigen::Matrix<S, 6, 1> zenerSpringForces(const BondLaw& law, const Eigen::Matrix<S, 6, 1>& u, const VecW& w) {
  Eigen::Matrix<S, 6, 1> f;
  for (int k = 0; k < 6; ++k) f[k] = law.Kinf[k] * u[k] + law.K[k] * (u[k] - w[k]);
  return f;
}

/// Stored elastic energy 1/2 sum K_inf u^2 + 1/2 sum K (u - w)^2 [J].
inline double zenerEnergy(const BondLaw& law, const Vec6& u, const VecW& w) {
  return 0.5 * (law.Kinf.array() * u.array().square()).sum() + bondEnergy(law, u, w);
}

}  // namespace ibond
