// Elastic–perfectly-plastic solid bond with a Perzyna overstress regularisation (P. Perzyna, "Fundamental problems in
// viscoplasticity", Adv. Appl. Mech. 9, 1966, linear overstress function), on the bonded-particle model of
// Potyondy & Cundall (2004); split into its elastic, plastic and breakage parts.
//
// Modes k = (n, s1, s2, t, b1, b2) with the measures u_k of bond_kinematics.hpp and K as in maxwell_bond.hpp. The
// internal variables w_k are the plastic displacements (m) / rotations (rad); e = u - w is the elastic part.
// Elastic part  (spring):  f_k = K_k (u_k - w_k) = K_k e_k
// Plastic part  (flow), per mode group g = normal {n}, shear {s1, s2}, twist {t}, bending {b1, b2}, |e_g| its
//   Euclidean norm (for the two-component groups: the yield surface is a circle, so the law does not depend on the
//   arbitrary body frame t0, s0 of the bond cross-section):
//     dw_g/dt = (1/tau_p) max(0, |e_g| - e_y,g) e_g / |e_g|          (scalar groups: e_g / |e_g| = sign(e_g))
//   e_y,g = f_y,g / K_g with the yield forces of first yield of the extreme fibre (uncoupled per group):
//     normal f_y = sigma_y A,  shear f_y = tau_y A,  twist M_y = tau_y J / R_b,  bending M_y = sigma_y I / R_b
//   i.e. e_y = sigma_y L0 / E (n), tau_y L0 / G (s), tau_y L0 / (G R_b) (t), sigma_y L0 / (E R_b) (b).
//   Rate-independent limit tau_p -> 0: |e_g| <= e_y,g. For tau_p > 0 the overstress during steady flow at a rate
//   d|u_g|/dt = v is |e_g| - e_y,g = tau_p v (1 - e^{-s/tau_p}), s the time since yield onset: tau_p x rate.
//   The rhs has kinks at |e_g| = e_y,g (yield onset / end): root functions 1 - |e_g| / e_y,g of the System.
// Breakage part: the Potyondy–Cundall stresses (bondStresses, maxwell_bond.hpp) on f, and the plastic strains
//     eps_p = (|w_n| + R_b |w_b|) / L0 (normal + extreme-fibre bending),  gamma_p = (|w_s| + R_b |w_t|) / L0
//   break the bond when max(eps_p, gamma_p) >= eps_f (failure_plastic_strain; the current plastic strain, not an
//   accumulated one, which would need a seventh internal variable).
// Energy: stored 1/2 sum K (u - w)^2, dissipation sum f_k dw_k/dt >= 0.
#pragma once
#include <cmath>

#include "models/autodiff.hpp"
#include "models/maxwell_bond.hpp"

namespace ibond {

/// First component and size of each mode group (normal, shear, twist, bending).
inline constexpr int kGroupStart[4] = {0, 1, 3, 4};
inline constexpr int kGroupSize[4] = {1, 2, 1, 2};
inline constexpr const char* kGroupName[4] = {"normal", "shear", "twist", "bending"};

template <class S>
S groupNorm(const Eigen::Matrix<S, 6, 1>& e, int g) {
  using std::sqrt;
  const int k = kGroupStart[g];
  return kGroupSize[g] == 1 ? S(val(e[k]) < 0 ? S(-e[k]) : S(e[k])) : S(sqrt(e[k] * e[k] + e[k + 1] * e[k + 1]));
}

/// Plastic part: Perzyna flow rates dw/dt from the elastic displacements e = u - w.
template <class S>
Eigen::Matrix<S, 6, 1> plasticRates(const BondLaw& law, const Eigen::Matrix<S, 6, 1>& e) {
  Eigen::Matrix<S, 6, 1> r;
  for (int k = 0; k < 6; ++k) r[k] = S(0.0);
  for (int g = 0; g < 4; ++g) {
    const int k = kGroupStart[g];
    const S n = groupNorm(e, g);
    if (!(val(n) > law.ey[k])) continue;  // elastic (also for e_y = inf)
    const S a = law.invTauP * (1.0 - law.ey[k] / n);
    for (int c = 0; c < kGroupSize[g]; ++c) r[k + c] = a * e[k + c];
  }
  return r;
}

/// d(plasticRates)/de (block diagonal: 1x1 for n, t; 2x2 for s, b).
inline Eigen::Matrix<double, 6, 6> plasticRateJacobian(const BondLaw& law, const Vec6& e) {
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
  for (int g = 0; g < 4; ++g) {
    const int k = kGroupStart[g], m = kGroupSize[g];
    const double n = groupNorm(e, g), ey = law.ey[k];
    if (!(n > ey)) continue;
    for (int a = 0; a < m; ++a) {
      J(k + a, k + a) += law.invTauP * (1 - ey / n);
      for (int b = 0; b < m; ++b) J(k + a, k + b) += law.invTauP * ey * e[k + a] * e[k + b] / (n * n * n);
    }
  }
  return J;
}

/// Yield root of group g: 1 - |e_g| / e_y,g (> 0 elastic, < 0 flowing).
inline double yieldRoot(const BondLaw& law, const Vec6& e, int g) {
  return 1.0 - groupNorm(e, g) / law.ey[kGroupStart[g]];
}

/// Breakage part (plastic): max(eps_p, gamma_p), see the header.
inline double plasticStrain(const BondLaw& law, const VecW& w) {
  const double eps = (std::abs(w[0]) + law.Rb * std::hypot(w[4], w[5])) / law.L0;
  const double gam = (std::hypot(w[1], w[2]) + law.Rb * std::abs(w[3])) / law.L0;
  return std::max(eps, gam);
}

}  // namespace ibond
