// Normal-law dispatch of the System's contacts (sphere–pin, sphere–plate, sphere–sphere): the law chosen by
// `[contact] model` for every contact, plus the optional additive capillary force of a liquid bridge. One switch per
// contact evaluation (no virtual call); the laws themselves are the pure functions of models/:
//   hertz, hertz_mindlin (normal part)  hertz_contact.hpp            F = 4/3 E* sqrt(R*) delta^1.5 + Tsuji dashpot
//   linear_spring_dashpot               linear_spring_dashpot.hpp    F = k_n delta + c_n rate, c_n = 2 zeta(e) sqrt(m* k_n)
//   dmt                                 dmt_contact.hpp              Hertz - 2 pi W R*, optional van der Waals tail
//   jkr                                 jkr_contact.hpp              stable JKR branch while attached
//   thornton_ning                       thornton_ning_contact.hpp    plastic loading / elastic unloading from delta_max
//   liquid bridge (any model)           liquid_bridge.hpp            Willett et al. 2000 while the bridge exists
// dmt, jkr and thornton_ning take an optional Tsuji dashpot 2 zeta sqrt(m* k_H(delta)) rate for delta > 0 (k_H the
// Hertz stiffness; `damping_ratio`, default 0, inertial mode only) as hertz does.
//
// Per-contact state (ContactState, discrete: changed only at root events, System::toggleContactState):
//   jkr: attached (forms at delta = 0 on approach, detaches at delta_c = -(3/4)(pi^2 W^2 R*/E*^2)^(1/3));
//   thornton_ning: the branch (loading / unloading) and the plastic history delta_max, set to delta at the
//     loading -> unloading switch (the force needs no flag: loading curve for delta >= delta_max);
//   liquid bridge: exists (forms at delta = 0, ruptures at S = -delta = S_c = (1 + theta/2) V^(1/3)).
// A contact with delta > 0 counts as attached / bridged whatever its flag (the flags are synchronised at every
// re-initialisation, System::syncContactStates), so force and energy never depend on a stale flag in contact.
//
// Energies U (dU/d(delta) = F, so the energy balance holds; jumps of U at the events are booked by the run loop as
// event losses): hertz 8/15 k delta^2.5; lsd 1/2 k_n delta^2; dmt 8/15 k delta^2.5 - P delta in contact (P = 2 pi W R*),
// on the tail P |delta| (|delta| <= D0), P (2 D0 - D0^2 / |delta|) beyond; jkr U(a) = 8 E* a^5/(15 R*^2)
// - 4/3 E* c a^3.5 / R* + pi W a^2 (c = sqrt(2 pi W / E*); the integral of F d(delta) along the branch from a = 0);
// thornton_ning: loading W(delta) - W_p(delta_max) (the plastic work of a loading is booked when it ends),
// unloading the recoverable 8/15 E* sqrt(R_p) (delta - delta_p)^2.5; bridge: the integral of F from rupture
// (-S_c) to delta (16-point Gauss–Legendre on [S, S_c]; continuous at rupture, negative).
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "models/dmt_contact.hpp"
#include "models/hertz_contact.hpp"
#include "models/jkr_contact.hpp"
#include "models/linear_spring_dashpot.hpp"
#include "models/liquid_bridge.hpp"
#include "models/thornton_ning_contact.hpp"

namespace ibond {

enum class NormalModel { Hertz, LinearSpringDashpot, Dmt, Jkr, ThorntonNing };

/// System-wide parameters of the normal law (per-contact constants E*, R*, m*, zeta are in the contact's HertzLaw).
struct NormalContactModel {
  NormalModel model = NormalModel::Hertz;
  double kn = 0, zeta_lsd = 0;                       ///< linear_spring_dashpot: k_n [N/m], zeta(e) (0 quasi-static)
  double E_lin = 0;  ///< linear_spring_dashpot stiffness_modulus_Pa [Pa]: k_n = E_lin Rlin per contact (0 = kn for all)
  double W = 0;                                      ///< jkr, dmt: work of adhesion [J/m^2]
  double D0 = 0, Dmax = std::numeric_limits<double>::infinity();  ///< dmt tail [m]
  double py = 0;                                     ///< thornton_ning: limiting contact pressure [Pa]
  bool bridge = false;                               ///< liquid bridges on (volume > 0)
  double gamma = 0, theta = 0, V = 0;                ///< bridge: surface tension [N/m], angle [rad], volume [m^3]

  bool hasSwitch() const { return model == NormalModel::Jkr || model == NormalModel::ThorntonNing || dmtTailCut(); }
  bool dmtTailCut() const { return model == NormalModel::Dmt && D0 > 0 && std::isfinite(Dmax); }
};

struct ContactState {
  char attached = 0;   ///< jkr
  char unloading = 0;  ///< thornton_ning branch (0: loading)
  char bridged = 0;    ///< liquid bridge exists
  double delta_max = 0;  ///< thornton_ning plastic history [m]
};

inline DmtLaw dmtLaw(const NormalContactModel& m, const HertzLaw& h) { return {h.Estar, h.Rstar, m.W, m.D0, m.Dmax}; }
inline JkrLaw jkrLaw(const NormalContactModel& m, const HertzLaw& h) { return {h.Estar, h.Rstar, m.W}; }
inline ThorntonNingLaw tnLaw(const NormalContactModel& m, const HertzLaw& h) { return {h.Estar, h.Rstar, m.py}; }
inline LiquidBridgeLaw bridgeLaw(const NormalContactModel& m, const HertzLaw& h) {
  return {h.Rstar, m.gamma, m.theta, m.V};
}
inline LinearSpringDashpotLaw lsdLaw(const NormalContactModel& m, const HertzLaw& h) {
  const double kn = m.E_lin > 0 ? m.E_lin * h.Rlin : m.kn;  // per contact (Yade's harmonic mean) or one k_n
  return {kn, 2 * m.zeta_lsd * std::sqrt(h.mstar * kn), false};
}

inline bool jkrAttached(const ContactState& s, double delta) { return s.attached || delta > 0; }
inline bool bridged(const NormalContactModel& m, const ContactState& s, double delta) {
  return m.bridge && (s.bridged || delta > 0);
}

/// Largest separation -delta [m] at which the contact can carry a force (0: only in overlap).
inline double contactReach(const NormalContactModel& m, const HertzLaw& h, const ContactState& s) {
  double r = 0;
  if (m.model == NormalModel::Dmt && m.D0 > 0) r = m.Dmax;
  if (m.model == NormalModel::Jkr && s.attached) r = -jkrLaw(m, h).detachmentOverlap();
  if (m.bridge && s.bridged) r = std::max(r, bridgeLaw(m, h).ruptureDistance());
  return r;
}

/// Coefficient dF/d(rate) of the dashpot [N s/m] (0 where there is none).
inline double normalDampingCoefficient(const NormalContactModel& m, const HertzLaw& h, double delta) {
  if (delta <= 0) return 0;
  if (m.model == NormalModel::LinearSpringDashpot) return lsdLaw(m, h).cn;
  return h.zeta > 0 ? hertzDampingCoefficient(h, delta) : 0.0;
}

/// Normal force F(delta, rate) [N], repulsive positive, of a contact in state s. Any scalar type.
template <class S>
S normalForce(const NormalContactModel& m, const HertzLaw& h, const ContactState& s, const S& delta, const S& rate) {
  S F(0.0);
  switch (m.model) {
    case NormalModel::Hertz:
      F = hertzNormalForce<S>(h, delta, rate);
      break;
    case NormalModel::LinearSpringDashpot:
      F = linearSpringDashpotForce<S>(lsdLaw(m, h), delta, rate);
      break;
    case NormalModel::Dmt:
      F = dmtForce<S>(dmtLaw(m, h), delta);
      break;
    case NormalModel::Jkr:
      if (jkrAttached(s, val(delta))) F = jkrForce<S>(jkrLaw(m, h), delta);
      break;
    case NormalModel::ThorntonNing:
      F = s.unloading ? thorntonNingForce<S>(tnLaw(m, h), delta, S(s.delta_max))
                      : thorntonNingLoadingForce<S>(tnLaw(m, h), delta);
      break;
  }
  if (m.model != NormalModel::Hertz && m.model != NormalModel::LinearSpringDashpot && h.zeta > 0 && val(delta) > 0)
    F += hertzDampingCoefficient(h, delta) * rate;
  if (bridged(m, s, val(delta))) F += liquidBridgeForce<S>(bridgeLaw(m, h), delta);
  return F;
}

/// Capillary energy of an existing bridge at overlap delta [J]: integral of F from -S_c to delta (<= 0).
inline double liquidBridgeEnergy(const LiquidBridgeLaw& law, double delta) {
  const double Sc = law.ruptureDistance(), S = std::min(-delta, Sc);
  double U = delta > 0 ? liquidBridgeForce<double>(law, 0.0) * delta : 0.0;  // constant (floored) force in overlap
  const double Sl = std::max(S, 0.0);
  // 16-point Gauss–Legendre on [Sl, Sc] of F dS (d(delta) = -dS: the integral from -Sc to -Sl of F d(delta)).
  static constexpr double x[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
                                  0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
  static constexpr double w[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
                                  0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};
  const double c = 0.5 * (Sc + Sl), hw = 0.5 * (Sc - Sl);
  for (int k = 0; k < 8; ++k)
    for (double sg : {-1.0, 1.0}) U += w[k] * hw * liquidBridgeForce<double>(law, -(c + sg * hw * x[k]));
  return U;
}

/// Stored energy of the contact [J] (header comment).
inline double normalEnergy(const NormalContactModel& m, const HertzLaw& h, const ContactState& s, double delta) {
  double U = 0;
  switch (m.model) {
    case NormalModel::Hertz:
      U = hertzEnergy(h, delta);
      break;
    case NormalModel::LinearSpringDashpot:
      U = linearSpringDashpotEnergy<double>(lsdLaw(m, h), delta);
      break;
    case NormalModel::Dmt: {
      const DmtLaw l = dmtLaw(m, h);
      const double P = l.pullOffForce(), D = -delta;
      if (delta > 0) U = hertzEnergy(h, delta) - P * delta;
      else if (m.D0 > 0 && D < m.Dmax) U = D <= m.D0 ? P * D : P * (2 * m.D0 - m.D0 * m.D0 / D);
      break;
    }
    case NormalModel::Jkr:
      if (jkrAttached(s, delta) && delta >= jkrLaw(m, h).detachmentOverlap()) {
        const double a = jkrContactRadius(jkrLaw(m, h), delta), R = h.Rstar;
        const double c = std::sqrt(2 * std::numbers::pi * m.W / h.Estar);
        U = 8 * h.Estar * std::pow(a, 5) / (15 * R * R) - 4.0 / 3.0 * h.Estar * c * std::pow(a, 3.5) / R +
            std::numbers::pi * m.W * a * a;
      }
      break;
    case NormalModel::ThorntonNing: {
      const ThorntonNingLaw l = tnLaw(m, h);
      U = s.unloading ? thorntonNingElasticEnergy(l, delta, s.delta_max)
                      : thorntonNingLoadingWork(l, delta) - thorntonNingPlasticWork(l, s.delta_max);
      break;
    }
  }
  if (bridged(m, s, delta)) U += liquidBridgeEnergy(bridgeLaw(m, h), delta);
  return U;
}

/// Dissipated power of the dashpot [W].
inline double normalDampingPower(const NormalContactModel& m, const HertzLaw& h, double delta, double rate) {
  return normalDampingCoefficient(m, h, delta) * rate * rate;
}

}  // namespace ibond
