// Dispatch of the solid-bond force laws on BondLaw::model: one switch per bond in the hot loops (no virtual calls,
// no allocation). Laws: Maxwell / elastic (maxwell_bond.hpp), Zener (zener_bond.hpp), elastic–perfectly-plastic
// (elastic_plastic_bond.hpp), Kelvin–Voigt with an instantaneous series spring (kelvin_voigt_bond.hpp), Burgers
// (burgers_bond.hpp). All have the same structure: spring forces f(u, w), Q = -B^T f, internal variables w (the
// first law.nw entries of a VecW: 0 for the elastic bond, 12 for burgers, 6 otherwise) with rates dw/dt = phi(u, w),
// and f_k depends on w through -a_k sum_{j = k mod 6} w_j (springForceWeights).
#pragma once
#include <span>

#include "models/burgers_bond.hpp"
#include "models/elastic_plastic_bond.hpp"
#include "models/kelvin_voigt_bond.hpp"
#include "models/maxwell_bond.hpp"
#include "models/zener_bond.hpp"

namespace ibond {

/// Elastic part: the spring forces of the bond's law (the forces the breakage stresses use).
template <class S>
Eigen::Matrix<S, 6, 1> elasticForces(const BondLaw& law, const Eigen::Matrix<S, 6, 1>& u, const VecW& w) {
  switch (law.model) {
    case BondModel::Zener: return zenerSpringForces<S>(law, u, w);
    case BondModel::KelvinVoigt: return kelvinVoigtSpringForces<S>(law, u, w);
    case BondModel::Burgers: return burgersSpringForces<S>(law, u, w);
    default: return springForces<S>(law, u, w);
  }
}

/// a_k of df_k/dw_j = -a_k for every internal variable j of mode k (j = k, and j = 6 + k for burgers).
inline const Vec6& springForceWeights(const BondLaw& law) {
  return law.model == BondModel::KelvinVoigt ? law.K2 : law.K;
}

/// Viscous / plastic part: dw/dt (first law.nw entries of the result; the rest is zero).
inline VecW internalRates(const BondLaw& law, const Vec6& u, const VecW& w) {
  VecW r = VecW::Zero();
  switch (law.model) {
    case BondModel::ElasticPlastic: r.head<6>() = plasticRates<double>(law, u - w.head<6>()); break;
    case BondModel::KelvinVoigt: kelvinVoigtRates(law, u, w, r); break;
    case BondModel::Burgers: burgersRates(law, u, w, r); break;
    default: maxwellRates(law, u, w, r);  // maxwell, zener (elastic: invTau = 0)
  }
  return r;
}

/// d(dw/dt)/du (nw x 6) and d(dw/dt)/dw (nw x nw); entries beyond nw are zero.
struct InternalRateJacobian {
  Eigen::Matrix<double, kMaxInternal, 6> du;
  Eigen::Matrix<double, kMaxInternal, kMaxInternal> dw;
};

inline void internalRateJacobian(const BondLaw& law, const Vec6& u, const VecW& w, InternalRateJacobian& J) {
  J.du.setZero();
  J.dw.setZero();
  switch (law.model) {
    case BondModel::ElasticPlastic: {  // the rates depend on e = u - w only
      const Eigen::Matrix<double, 6, 6> P = plasticRateJacobian(law, u - w.head<6>());
      J.du.topRows<6>() = P;
      J.dw.topLeftCorner<6, 6>() = -P;
      break;
    }
    case BondModel::KelvinVoigt:
      for (int k = 0; k < 6; ++k) J.du(k, k) = kelvinVoigtRateDu(law, k), J.dw(k, k) = kelvinVoigtRateDw(law, k);
      break;
    case BondModel::Burgers:
      for (int k = 0; k < 6; ++k) {
        const double a = law.invTau[k], b = law.invTau2[k] * law.K[k] / law.K2[k];
        J.du(k, k) = a, J.dw(k, k) = -a, J.dw(k, 6 + k) = -a;
        J.du(6 + k, k) = b, J.dw(6 + k, k) = -b, J.dw(6 + k, 6 + k) = -b - law.invTau2[k];
      }
      break;
    default:
      for (int k = 0; k < 6; ++k) J.du(k, k) = law.invTau[k], J.dw(k, k) = -law.invTau[k];
  }
}

/// One (row, column) entry of the internal block d(dw/dt)/dw, local to the bond.
struct InternalEntry {
  int row, col;
};
inline constexpr int kMaxInternalCouplings = 12;
/// Off-diagonal entries of d(dw/dt)/dw a law can fill (the diagonal, nw entries, always can): the System's pattern.
inline std::span<const InternalEntry> internalCouplings(BondModel m) {
  static constexpr InternalEntry plastic[] = {{1, 2}, {2, 1}, {4, 5}, {5, 4}};  // the 2x2 shear and bending groups
  static constexpr InternalEntry burgers[] = {{0, 6}, {1, 7}, {2, 8},  {3, 9},  {4, 10}, {5, 11},
                                              {6, 0}, {7, 1}, {8, 2},  {9, 3},  {10, 4}, {11, 5}};
  if (m == BondModel::ElasticPlastic) return plastic;
  if (m == BondModel::Burgers) return burgers;
  return {};
}

/// Instantaneous stiffness per mode (the spring the particles see at once): K, (1 + r) K (zener), r_g K (kelvin_voigt).
inline Vec6 instantaneousStiffness(const BondLaw& law) {
  if (law.model == BondModel::Zener) return law.K + law.Kinf;
  if (law.model == BondModel::KelvinVoigt) return law.K2;
  return law.K;
}

/// Stored elastic energy [J] (its gradient is -Q).
inline double bondStoredEnergy(const BondLaw& law, const Vec6& u, const VecW& w) {
  switch (law.model) {
    case BondModel::Zener: return zenerEnergy(law, u, w);
    case BondModel::KelvinVoigt: return kelvinVoigtEnergy(law, u, w);
    case BondModel::Burgers: return burgersEnergy(law, u, w);
    default: return bondEnergy(law, u, w);
  }
}

/// Power dissipated in the dashpots / plastic flow [W], so that d(stored)/dt = f du/dt - dissipation: for
/// maxwell, zener and elastic_plastic sum K (u - w) dw/dt (the force on the Maxwell arm, or the spring force, times
/// its rate); kelvin_voigt and burgers: see their headers.
inline double internalDissipation(const BondLaw& law, const Vec6& u, const VecW& w, const VecW& wdot) {
  switch (law.model) {
    case BondModel::KelvinVoigt: return kelvinVoigtDissipation(law, u, w, wdot);
    case BondModel::Burgers: return burgersDissipation(law, u, w, wdot);
    default: return (law.K.array() * (u - w.head<6>()).array() * wdot.head<6>().array()).sum();
  }
}

}  // namespace ibond
