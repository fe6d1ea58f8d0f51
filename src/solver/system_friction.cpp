// Hertz–Mindlin friction of the ODE system (contact model "hertz_mindlin", or "linear_spring_dashpot" with
// friction_coefficient > 0: the linear variant of hertz_mindlin_contact.hpp): tangential loads, slip rates, their
// Jacobian blocks, the stick/slip root functions and the re-anchoring of the tangential measures at a rebase.
// Law: models/hertz_mindlin_contact.hpp. Every sphere–sphere candidate and every particle's pin and plate contact
// carries two slip states s (m) after the particle components (system.hpp). The slip rows are fast: they are
// relaxed with the particles at an event and, in the quasi-static mode, left out of IDAS' error test.
// Rolling resistance (rolling_friction_coefficient mu_r > 0; models/rolling_resistance.hpp, Ai et al. 2011 type C):
// every friction contact carries two more states, the plastic rolling w_r (m), right after its slip states
// (fs_ = 4 per contact); the rolling spring is evaluated with the same functions as the tangential one and its
// hold/roll transitions are roots with the same hysteresis rule (PairRolling, PinRolling, PlateRolling; events
// "hold" and "roll"). With mu_r = 0 nothing of it exists (layout, roots and arithmetic as without the option).
//
// Stick/slip events (root functions, with a hysteresis band against chattering; x = slip excess, c = cone radius,
// mindlinSlipExcess): a contact flagged "stick" has
//   g = -x / L + eps         (fires when the elastic displacement reaches the cone: stick -> slip)
// and a contact flagged "slip"
//   g = (x + h c) / L + eps  (fires when it falls h c = 0.05 c inside the cone: slip -> stick),
// L = r_i + r_j (pair) or r (wall), eps = 1e-12. After a toggle the new function starts at h c / L > 0, so one
// transition fires one event; crossing back needs the band h c to be traversed. The force law does not depend on
// the flag (it is C^1 in x: dw/dt = s(x) ..., see mindlinSlipRate), so an event needs no re-initialisation.
// The rolling roots are the same functions of the rolling excess x_r and cone c_r (flag "hold" for stick).
#include <cmath>
#include <numbers>
#include <tuple>
#include <type_traits>

#include "models/rolling_resistance.hpp"
#include "solver/system.hpp"
#include "solver/system_slots.hpp"

namespace ibond {
namespace {

using Map3 = Eigen::Map<const Vec3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
constexpr double kHysteresis = 0.05;
constexpr double kRootOffset = 1e-12;
/// The stick/slip root of a contact flagged `stick` with slip excess x, cone radius c and length L (header).
double frictionRootValue(bool stick, double x, double c, double L) {
  return (stick ? -x : x + kHysteresis * c) / L + kRootOffset;
}

/// Rebase (and re-anchor the tangential measures) once a rotation reaches 2 degrees: the measures are exact to
/// first order in the rotation since the last anchoring. A sphere rolling without slip by theta since the anchoring
/// has the tangential measure r (theta - sin theta) ~ r theta^3 / 6: at the earlier 20 degrees 7e-3 r, far beyond
/// the cone radius mu F_n / k_t (~1e-4 r at delta ~ 1e-3 r), so a rolling sphere slid spuriously over part of every
/// 20 degrees and dragged mu F_n against the roll (measured: +2.45 % spin-up of a torqued sphere, 41 slip events);
/// at 2 degrees it is 7e-6 r (-6.6e-5, 1 event). With rolling resistance the rolling measure R* sin(theta) then
/// carries the moment to cos(theta) >= 0.9994 of its value.
constexpr double kFrictionRebaseAngle = 2.0 * std::numbers::pi / 180.0;

// Friction slot table: per pair candidate kPairStride entries, then per particle and wall (pin 0, plate 1)
// kWallStride entries, for up to 4 states per contact (l < fs_). Rows of a particle (D) and the rows of one
// contact's states (fs_) are contiguous in CSC.
constexpr int kPairStride = 36;  // wcol(a, l): 4a + l | wrow(b, c): 8 + 12 b + c | wblk(l): 32 + l
constexpr int kWallStride = 20;  // wcol(l): l | wrow(c): 4 + c | wblk(l): 16 + l
constexpr int pairWCol(int a, int l) { return 4 * a + l; }
constexpr int pairWRow(int b, int c) { return 8 + 12 * b + c; }
constexpr int pairWBlk(int l) { return 32 + l; }
constexpr int wallWCol(int l) { return l; }
constexpr int wallWRow(int c) { return 4 + c; }
constexpr int wallWBlk(int l) { return 16 + l; }

}  // namespace

void System::buildFriction(const SystemConfig& cfg) {
  const double mu = cfg.contact["friction_coefficient"], inv_tau = 1.0 / cfg.contact["slip_time_s"];
  kt_ratio_ = cfg.contact.has("tangential_stiffness_ratio") ? cfg.contact["tangential_stiffness_ratio"] : 0.0;
  const double Ep = cfg.material.youngs_modulus_Pa, nup = cfg.material.poisson_ratio;
  const double Gpp = effectiveShearModulus(Ep, nup, Ep, nup);
  const double Gpin = effectiveShearModulus(Ep, nup, cfg.pin.youngs_modulus_Pa, cfg.pin.poisson_ratio);
  const double Gplate = effectiveShearModulus(Ep, nup, cfg.plate.youngs_modulus_Pa, cfg.plate.poisson_ratio);
  mindlin_proto_ = {Gpp, mu, inv_tau, 0, 0, 0, 0};
  std::vector<double> y0(Index(numParticles()) * D_, 0.0);
  for (int p = 0; p < numParticles(); ++p) std::copy(x0_[p].data(), x0_[p].data() + 3, y0.data() + Index(p) * D_);
  for (std::size_t k = 0; k < ci_.size(); ++k) {
    pair_mindlin_.push_back(pairMindlin(pair_law_[k]));
    pair_tref_.push_back(freshPairReference(ci_[k], cj_[k], y0.data()));
  }
  for (std::size_t p = 0; p < pin_law_.size(); ++p) {
    const HertzLaw &hp = pin_law_[p], &hl = plate_law_[p];
    pin_mindlin_.push_back(linearFriction({Gpin, mu, inv_tau, hp.Estar, hp.Rstar, hp.mstar, hp.zeta}, hp));
    plate_mindlin_.push_back(linearFriction({Gplate, mu, inv_tau, hl.Estar, hl.Rstar, hl.mstar, hl.zeta}, hl));
    TangentialReference ref;  // t = e_x, s = e_y: u = (x, y) + r n_w . (t, s) - a = (x, y) - a
    ref.a = x0_[p].head<2>();
    pin_tref_.push_back(ref);
    plate_tref_.push_back(ref);
  }
  pair_stick_.assign(ci_.size(), 0);
  pin_stick_.assign(pin_law_.size(), 0);
  plate_stick_.assign(pin_law_.size(), 0);
  // rolling resistance: hertz_mindlin only (linear_spring_dashpot friction has no rolling parameter)
  mu_roll_ = cfg.contact.has("rolling_friction_coefficient") ? cfg.contact["rolling_friction_coefficient"] : 0.0;
  rolling_ = mu_roll_ > 0;
  fs_ = rolling_ ? 4 : 2;
  if (rolling_) {
    for (std::size_t k = 0; k < ci_.size(); ++k) pair_roll_.push_back(pairRollLaw(ci_[k], cj_[k], pair_mindlin_[k]));
    for (std::size_t p = 0; p < pin_law_.size(); ++p) {
      const double Ir = rollingInertia(inertia_[p], m_[p], r_[p], 0, 0, 0);
      pin_roll_.push_back(rollingLaw(pin_mindlin_[p], mu_roll_, Ir));
      plate_roll_.push_back(rollingLaw(plate_mindlin_[p], mu_roll_, Ir));
    }
    pair_hold_.assign(ci_.size(), 0);
    pin_hold_.assign(pin_law_.size(), 0);
    plate_hold_.assign(pin_law_.size(), 0);
  }
  rebase_g2_ = std::pow(std::tan(0.5 * kFrictionRebaseAngle), 2);
}

MindlinLaw System::pairMindlin(const HertzLaw& h) const {
  MindlinLaw m = mindlin_proto_;
  m.Estar = h.Estar, m.Rstar = h.Rstar, m.mstar = h.mstar, m.zeta = h.zeta;
  return linearFriction(m, h);
}

MindlinLaw System::linearFriction(MindlinLaw m, const HertzLaw& h) const {
  if (ncm_.model != NormalModel::LinearSpringDashpot) return m;
  // linear_spring_dashpot with friction (hertz_mindlin_contact.hpp, linear variant): k_n of the contact, k_t = r_t k_n,
  // the tangential dashpot with the normal one's zeta(e)
  m.kn_lin = lsdLaw(ncm_, h).kn;
  m.kt_lin = kt_ratio_ * m.kn_lin;
  m.zeta = ncm_.zeta_lsd;
  return m;
}

MindlinLaw System::pairRollLaw(int i, int j, const MindlinLaw& m) const {
  return rollingLaw(m, mu_roll_, rollingInertia(inertia_[i], m_[i], r_[i], inertia_[j], m_[j], r_[j]));
}

TangentialReference System::freshPairReference(int i, int j, const double* y) const {
  const Vec3 xi = Map3(y + Index(i) * D_), xj = Map3(y + Index(j) * D_);
  const Vec3 gi = Map3(y + Index(i) * D_ + 3), gj = Map3(y + Index(j) * D_ + 3);
  const Vec3 n = (xj - xi).normalized(), t0 = anyNormal(n), s0 = n.cross(t0);
  TangentialReference ref;  // body-fixed: R(g) c = current vector, R(g)^T = R(-g)
  ref.ct_i = rotateByGibbs<double>(Vec3(-gi), t0), ref.cs_i = rotateByGibbs<double>(Vec3(-gi), s0);
  ref.ct_j = rotateByGibbs<double>(Vec3(-gj), t0), ref.cs_j = rotateByGibbs<double>(Vec3(-gj), s0);
  ref.a = pairTangential<double>(ref, r_[i], r_[j], xi, gi, xj, gj).u;  // u = 0 now
  ref.ar = pairRolling<double>(ref, r_[i] * r_[j] / (r_[i] + r_[j]), xi, gi, xj, gj).u;  // u_r = 0 now
  return ref;
}

std::vector<double> System::fastTimeScales() const {
  std::vector<double> t(fast_, HUGE_VAL);
  for (std::size_t k = 0; k < pair_mindlin_.size(); ++k)
    for (int l = 0; l < fs_; ++l) t[pair_soff_ + fs_ * k + l] = 1.0 / pair_mindlin_[k].inv_tau_slip;
  for (std::size_t p = 0; p < pin_mindlin_.size(); ++p) {
    for (int l = 0; l < fs_; ++l) t[wall_soff_ + 2 * fs_ * p + l] = 1.0 / pin_mindlin_[p].inv_tau_slip;
    for (int l = 0; l < fs_; ++l) t[wall_soff_ + 2 * fs_ * p + fs_ + l] = 1.0 / plate_mindlin_[p].inv_tau_slip;
  }
  return t;
}

bool System::symmetrisable() const {
  return hasPotential() && D_ == 6 && fast_ == Index(numParticles()) * D_ && !clump_;
}

void System::symmetricRowScaling(const double* y, double* out) const {
  for (int p = 0; p < numParticles(); ++p) {
    Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> L(out + 36 * Index(p));
    L.setZero();
    L.topLeftCorner<3, 3>() = c_[p] * Mat3::Identity();
    const Mat3 Winv = gibbsRateMatrix(Map3(y + Index(p) * D_ + 3)).inverse();
    L.bottomRightCorner<3, 3>() = 4 * cr_[p] * Winv.transpose() * Winv;
  }
}

Eigen::Matrix<double, 6, 6> System::rowScale(int p, const double* y) const {
  Mat6 S = Mat6::Zero();
  if (D_ == 12) {
    S.topLeftCorner<3, 3>() = Mat3::Identity() / m_[p];
    S.bottomRightCorner<3, 3>() = Mat3::Identity() / inertia_[p];
  } else {
    S.topLeftCorner<3, 3>() = Mat3::Identity() / c_[p];
    S.bottomRightCorner<3, 3>() = 0.5 * gibbsRateMatrix(Map3(y + Index(p) * D_ + 3)) / cr_[p];
  }
  return S;
}

namespace {


/// One spring of a friction contact (tangential or rolling), for a scalar type S (double: rhs; AD: Jacobian).
template <class S, int Q>
struct SpringEval {
  S x, c;                    // excess, cone radius (mindlinSlipExcess)
  V2<S> e, wdot, f, udot;    // elastic displacement, plastic rate, force, du/dt (inertial)
  TangentialKinematics<S, Q> kin;
  S ct;                      // dashpot coefficient (inertial)
};

/// Everything one friction contact computes.
template <class S, int Q>
struct FrictionEval {
  bool active = false;       // in contact (bond broken or none) with delta > 0
  bool rolling = false;      // the rolling spring r is evaluated
  S delta, psi;              // overlap, weight
  SpringEval<S, Q> t, r;     // tangential (slip) and rolling spring
  Eigen::Matrix<S, Q, 1> Q_; // loads on q
};

/// One spring from its kinematics and state w: plastic rate, force; returns its loads (zero out of contact).
template <class S, int Q>
Eigen::Matrix<S, Q, 1> finishSpring(SpringEval<S, Q>& sp, const MindlinLaw& law, const V2<S>& w, bool active,
                                    const S& delta, const S& psi, const Eigen::Matrix<S, Q, 1>& ddelta,
                                    const Eigen::Matrix<S, Q, 1>& dpsi, const Eigen::Matrix<double, Q, 1>* V) {
  using std::sqrt;
  sp.e = sp.kin.u - w;
  sp.ct = S(0.0);
  std::tie(sp.x, sp.c) = mindlinSlipExcess(law, active ? delta : S(0.0), psi, sp.e);
  sp.wdot = mindlinSlipRate(law, sp.e, sp.x, sp.c);
  Eigen::Matrix<S, Q, 1> loads;
  if (!active) {  // out of contact: x = |e|, w follows u
    sp.f = V2<S>(S(0.0), S(0.0));
    loads.setZero();
    return loads;
  }
  sp.udot = V2<S>(S(0.0), S(0.0));
  if (V) sp.udot = sp.kin.B * V->template cast<S>();
  const V2<S> edot = sp.udot - sp.wdot;
  sp.f = mindlinForce(law, delta, psi, sp.e, V ? &edot : nullptr);
  const S k = psi * mindlinStiffness(law, delta);
  if (V && law.zeta > 0 && val(k) > 0) sp.ct = 2 * law.zeta * sqrt(law.mstar * k);
  return mindlinLoads(law, sp.kin, sp.f, sp.e, delta, psi, ddelta, dpsi);
}

/// Shared tail of a contact: both springs' rates, forces and loads.
template <class S, int Q>
void finishFriction(FrictionEval<S, Q>& r, const MindlinLaw& law, const MindlinLaw* rlaw, const V2<S>& w,
                    const V2<S>* wr, const Eigen::Matrix<S, Q, 1>& ddelta, const Eigen::Matrix<S, Q, 1>& dpsi,
                    const Eigen::Matrix<double, Q, 1>* V) {
  r.Q_ = finishSpring(r.t, law, w, r.active, r.delta, r.psi, ddelta, dpsi, V);
  if (r.rolling) r.Q_ += finishSpring(r.r, *rlaw, *wr, r.active, r.delta, r.psi, ddelta, dpsi, V);
}

/// rlaw, wr: the rolling law and plastic rolling state, or nullptr (no rolling spring evaluated). candidate: the
/// pair exerts contact forces (System::pairInteracts: no intact bond, neither end removed); otherwise, as out of
/// contact, the contact is inactive and w follows u.
template <class S>
FrictionEval<S, 12> pairFriction(const MindlinLaw& law, const MindlinLaw* rlaw, const TangentialReference& ref,
                                 double ri, double rj, bool candidate, const V3<S>& xi, const V3<S>& gi,
                                 const V3<S>& xj, const V3<S>& gj, const V2<S>& w, const V2<S>* wr,
                                 const Eigen::Matrix<double, 12, 1>* V) {
  FrictionEval<S, 12> r;
  r.t.kin = pairTangential<S>(ref, ri, rj, xi, gi, xj, gj);
  r.rolling = rlaw != nullptr;
  if (r.rolling) r.r.kin = pairRolling<S>(ref, law.Rstar, xi, gi, xj, gj);
  const V3<S> d = xj - xi;
  const S L = d.norm();
  r.delta = ri + rj - L;
  r.psi = S(1.0);
  r.active = candidate && val(r.delta) > 0;
  Eigen::Matrix<S, 12, 1> dd, dp;
  dd.setZero(), dp.setZero();
  if (r.active) {
    const V3<S> n = d / L;
    dd.template segment<3>(0) = n;
    dd.template segment<3>(6) = -n;
  }
  finishFriction(r, law, rlaw, w, wr, dd, dp, V);
  return r;
}

/// candidate: false for a removed particle (solver.remove_loose_particles), whose wall contacts are then inactive.
template <class S>
FrictionEval<S, 6> wallFriction(const MindlinLaw& law, const MindlinLaw* rlaw, const TangentialReference& ref,
                                double r, double nz, bool candidate, const ContactGeometry<S>& geo, bool pin,
                                const V3<S>& x, const V3<S>& g, const V2<S>& w, const V2<S>* wr,
                                const Eigen::Matrix<double, 6, 1>* V) {
  FrictionEval<S, 6> out;
  out.t.kin = wallTangential<S>(ref, r, nz, x, g);
  out.rolling = rlaw != nullptr;
  if (out.rolling) out.r.kin = wallRolling<S>(ref, law.Rstar, nz, g);
  out.delta = geo.delta;
  Eigen::Matrix<S, 6, 1> dd, dp;
  dd.setZero(), dp.setZero();
  out.psi = S(1.0);
  if (pin) {
    const auto [psi, dpsi] = pinFrictionWeight<S>(geo, r);
    out.psi = psi;
    dp.template segment<3>(0) = dpsi;
  }
  out.active = candidate && val(out.delta) > 0 && val(out.psi) > 0;
  if (out.active) dd.template segment<3>(0) = -geo.normal;
  finishFriction(out, law, rlaw, w, wr, dd, dp, V);
  return out;
}

}  // namespace

void System::frictionLoads(double t, const double* y, double* ydot, FrictionTally* tally, double* roots) {
  // roots: the frictionRoots layout, per set (stick/slip, then hold/roll) pairs, pins, plates
  const Index nc = Index(ci_.size()), np = numParticles(), set = numFrictionRoots() / (rolling_ ? 2 : 1);
  const bool inertial = D_ == 12;
  auto pos = [&](int p) { return Map3(y + Index(p) * D_); };
  auto rot = [&](int p) { return Map3(y + Index(p) * D_ + 3); };
  auto slip = [&](Index s) { return Eigen::Vector2d(y[s], y[s + 1]); };
  auto bookSpring = [&](const auto& sp, const auto& r, const MindlinLaw& law, Index s) {
    if (ydot) ydot[s] = sp.wdot[0], ydot[s + 1] = sp.wdot[1];
    if (tally && r.active) {
      tally->energy += mindlinEnergy(law, r.delta, r.psi, sp.e);
      tally->slip_power += r.psi * mindlinStiffness(law, r.delta) * sp.e.dot(sp.wdot);
      if (inertial) tally->damping_power += sp.ct * (sp.udot - sp.wdot).dot(sp.udot);
    }
  };
  for (std::size_t k = 0; k < ci_.size(); ++k) {
    const int i = ci_[k], j = cj_[k];
    const bool candidate = pairInteracts(k);
    const Index s = pair_soff_ + fs_ * Index(k);
    Eigen::Matrix<double, 12, 1> V;
    if (inertial) V << Map3(y + Index(i) * D_ + 6), Map3(y + Index(i) * D_ + 9), Map3(y + Index(j) * D_ + 6),
        Map3(y + Index(j) * D_ + 9);
    const Eigen::Vector2d wr = rolling_ ? slip(s + 2) : Eigen::Vector2d::Zero();
    const auto r = pairFriction<double>(pair_mindlin_[k], rolling_ ? &pair_roll_[k] : nullptr, pair_tref_[k], r_[i],
                                        r_[j], candidate, pos(i), rot(i), pos(j), rot(j), slip(s), &wr,
                                        inertial ? &V : nullptr);
    if (r.active)
      F_[i] += r.Q_.segment<3>(0), T_[i] += r.Q_.segment<3>(3), F_[j] += r.Q_.segment<3>(6),
          T_[j] += r.Q_.segment<3>(9);
    bookSpring(r.t, r, pair_mindlin_[k], s);
    if (rolling_) bookSpring(r.r, r, pair_roll_[k], s + 2);
    if (roots) {
      const double L = r_[i] + r_[j];
      roots[k] = frictionRootValue(pair_stick_[k], r.t.x, r.t.c, L);
      if (rolling_) roots[set + Index(k)] = frictionRootValue(pair_hold_[k], r.r.x, r.r.c, L);
    }
  }
  if (pin_law_.empty()) return;
  const double zp = plateZ(t);
  for (int p = 0; p < numParticles(); ++p) {
    Eigen::Matrix<double, 6, 1> V;
    if (inertial) V << Map3(y + Index(p) * D_ + 6), Map3(y + Index(p) * D_ + 9);
    for (int wall = 0; wall < 2; ++wall) {
      const bool pin = wall == 0;
      const auto geo = pin ? pinContact<double>(pos(p), r_[p], pin_.center_x_m, pin_.center_y_m, pin_.radius_m,
                                                *pin_.top_z_m)
                           : plateContact<double>(pos(p), r_[p], zp);
      const MindlinLaw& law = pin ? pin_mindlin_[p] : plate_mindlin_[p];
      const MindlinLaw* rlaw = rolling_ ? &(pin ? pin_roll_ : plate_roll_)[p] : nullptr;
      const Index s = wall_soff_ + 2 * fs_ * Index(p) + fs_ * wall;
      const Eigen::Vector2d wr = rolling_ ? slip(s + 2) : Eigen::Vector2d::Zero();
      const auto r = wallFriction<double>(law, rlaw, pin ? pin_tref_[p] : plate_tref_[p], r_[p], pin ? 1.0 : -1.0,
                                          !isRemoved(p), geo, pin, pos(p), rot(p), slip(s), &wr,
                                          inertial ? &V : nullptr);
      if (r.active) {
        F_[p] += r.Q_.segment<3>(0), T_[p] += r.Q_.segment<3>(3);
        if (tally) (pin ? tally->pin_fz : tally->plate_fz) += pin ? r.Q_[2] : -r.Q_[2];
      }
      bookSpring(r.t, r, law, s);
      if (rolling_) bookSpring(r.r, r, *rlaw, s + 2);
      if (roots) {
        const Index slot = nc + wall * np + p;
        roots[slot] = frictionRootValue((pin ? pin_stick_ : plate_stick_)[p], r.t.x, r.t.c, r_[p]);
        if (rolling_) roots[set + slot] = frictionRootValue((pin ? pin_hold_ : plate_hold_)[p], r.r.x, r.r.c, r_[p]);
      }
    }
  }
}

void System::frictionJacobian(double t, const double* y, double* vals) {
  if (rolling_)
    frictionJacobianT<16, 10>(t, y, vals);
  else
    frictionJacobianT<14, 8>(t, y, vals);
}

template <int NP, int NW>
void System::frictionJacobianT(double t, const double* y, double* vals) {
  using ADP = AD<NP>;
  using ADW = AD<NW>;
  const bool inertial = D_ == 12;
  const int rowOff = inertial ? 6 : 0;
  auto pos = [&](int p) { return Map3(y + Index(p) * D_); };
  auto rot = [&](int p) { return Map3(y + Index(p) * D_ + 3); };
  const Index* fs = fslots_.data();
  /// Velocity columns of the loads of a spring with a dashpot: dQ/dV = -c B^T B (rows of particle a).
  auto dashpotBlock = [&](const auto& sp, int a, const Mat6& S, auto&& add) {
    constexpr int Q = std::decay_t<decltype(sp.kin.B)>::ColsAtCompileTime;
    if (!inertial || !(sp.ct.value() > 0)) return;
    Eigen::Matrix<double, 2, Q> Bv;
    for (int l = 0; l < 2; ++l)
      for (int c = 0; c < Q; ++c) Bv(l, c) = sp.kin.B(l, c).value();
    const Eigen::Matrix<double, 6, Q> Sv = -sp.ct.value() * S * Bv.template middleCols<6>(6 * a).transpose() * Bv;
    add(Sv);
  };

  for (std::size_t k = 0; k < ci_.size(); ++k) {
    const int ends[2] = {ci_[k], cj_[k]};
    const bool candidate = pairInteracts(k);
    const Index s = pair_soff_ + fs_ * Index(k);
    Eigen::Matrix<double, 12, 1> V;
    if (inertial)
      V << Map3(y + Index(ends[0]) * D_ + 6), Map3(y + Index(ends[0]) * D_ + 9), Map3(y + Index(ends[1]) * D_ + 6),
          Map3(y + Index(ends[1]) * D_ + 9);
    V2<ADP> w(ADP(y[s], NP, 12), ADP(y[s + 1], NP, 13));
    V2<ADP> wr(ADP(0.0), ADP(0.0));
    if (rolling_) wr = V2<ADP>(ADP(y[s + 2], NP, 14), ADP(y[s + 3], NP, 15));
    const auto r = pairFriction<ADP>(pair_mindlin_[k], rolling_ ? &pair_roll_[k] : nullptr, pair_tref_[k],
                                     r_[ends[0]], r_[ends[1]], candidate, seed<NP>(pos(ends[0]), 0),
                                     seed<NP>(rot(ends[0]), 3), seed<NP>(pos(ends[1]), 6), seed<NP>(rot(ends[1]), 9), w,
                                     &wr, inertial ? &V : nullptr);
    const Index* sl = &slots_[(bi_.size() + k) * kSlotStride];
    const Index* f = fs + k * kPairStride;
    if (r.active) {
      for (int a = 0; a < 2; ++a) {
        const Mat6 S = rowScale(ends[a], y);
        Eigen::Matrix<double, 6, NP> dQ;
        for (int q = 0; q < 6; ++q) {
          dQ.row(q) = r.Q_[6 * a + q].derivatives().transpose();
          (q < 3 ? F_[ends[a]][q] : T_[ends[a]][q - 3]) += r.Q_[6 * a + q].value();
        }
        const Eigen::Matrix<double, 6, NP> Sd = S * dQ;
        for (int b = 0; b < 2; ++b)
          for (int c = 0; c < 6; ++c)
            for (int q = 0; q < 6; ++q) vals[sl[slotPair(a, b, c)] + rowOff + q] += Sd(q, 6 * b + c);
        for (int l = 0; l < fs_; ++l)
          for (int q = 0; q < 6; ++q) vals[f[pairWCol(a, l)] + rowOff + q] += Sd(q, 12 + l);
        auto addV = [&](const Eigen::Matrix<double, 6, 12>& Sv) {
          for (int b = 0; b < 2; ++b)
            for (int c = 0; c < 6; ++c)
              for (int q = 0; q < 6; ++q) vals[sl[slotPair(a, b, 6 + c)] + rowOff + q] += Sv(q, 6 * b + c);
        };
        dashpotBlock(r.t, a, S, addV);
        if (rolling_) dashpotBlock(r.r, a, S, addV);
      }
    }
    for (int l = 0; l < fs_; ++l) {
      const auto& dw = (l < 2 ? r.t.wdot[l] : r.r.wdot[l - 2]).derivatives();
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 6; ++c) vals[f[pairWRow(b, c)] + l] += dw[6 * b + c];
      for (int m = 0; m < fs_; ++m) vals[f[pairWBlk(m)] + l] += dw[12 + m];
    }
  }
  if (pin_law_.empty()) return;
  const double zp = plateZ(t);
  const Index* fw = fs + ci_.size() * kPairStride;
  for (int p = 0; p < numParticles(); ++p) {
    Eigen::Matrix<double, 6, 1> V;
    if (inertial) V << Map3(y + Index(p) * D_ + 6), Map3(y + Index(p) * D_ + 9);
    const auto x = seed<NW>(pos(p), 0), g = seed<NW>(rot(p), 3);
    const Index* d = &diag_slots_[Index(p) * D_];
    for (int wall = 0; wall < 2; ++wall) {
      const bool pin = wall == 0;
      const auto geo = pin ? pinContact<ADW>(x, r_[p], pin_.center_x_m, pin_.center_y_m, pin_.radius_m, *pin_.top_z_m)
                           : plateContact<ADW>(x, r_[p], zp);
      const MindlinLaw& law = pin ? pin_mindlin_[p] : plate_mindlin_[p];
      const MindlinLaw* rlaw = rolling_ ? &(pin ? pin_roll_ : plate_roll_)[p] : nullptr;
      const Index s = wall_soff_ + 2 * fs_ * Index(p) + fs_ * wall;
      V2<ADW> w(ADW(y[s], NW, 6), ADW(y[s + 1], NW, 7));
      V2<ADW> wr(ADW(0.0), ADW(0.0));
      if (rolling_) wr = V2<ADW>(ADW(y[s + 2], NW, 8), ADW(y[s + 3], NW, 9));
      const auto r = wallFriction<ADW>(law, rlaw, pin ? pin_tref_[p] : plate_tref_[p], r_[p], pin ? 1.0 : -1.0,
                                       !isRemoved(p), geo, pin, x, g, w, &wr, inertial ? &V : nullptr);
      const Index* f = fw + (2 * Index(p) + wall) * kWallStride;
      if (r.active) {
        const Mat6 S = rowScale(p, y);
        Eigen::Matrix<double, 6, NW> dQ;
        for (int q = 0; q < 6; ++q) {
          dQ.row(q) = r.Q_[q].derivatives().transpose();
          (q < 3 ? F_[p][q] : T_[p][q - 3]) += r.Q_[q].value();
        }
        const Eigen::Matrix<double, 6, NW> Sd = S * dQ;
        for (int c = 0; c < 6; ++c)
          for (int q = 0; q < 6; ++q) vals[d[c] + rowOff + q] += Sd(q, c);
        for (int l = 0; l < fs_; ++l)
          for (int q = 0; q < 6; ++q) vals[f[wallWCol(l)] + rowOff + q] += Sd(q, 6 + l);
        auto addV = [&](const Mat6& Sv) {
          for (int c = 0; c < 6; ++c)
            for (int q = 0; q < 6; ++q) vals[d[6 + c] + rowOff + q] += Sv(q, c);
        };
        dashpotBlock(r.t, 0, S, addV);
        if (rolling_) dashpotBlock(r.r, 0, S, addV);
      }
      for (int l = 0; l < fs_; ++l) {
        const auto& dw = (l < 2 ? r.t.wdot[l] : r.r.wdot[l - 2]).derivatives();
        for (int c = 0; c < 6; ++c) vals[f[wallWRow(c)] + l] += dw[c];
        for (int m = 0; m < fs_; ++m) vals[f[wallWBlk(m)] + l] += dw[6 + m];
      }
    }
  }
}

void System::buildFrictionSlots() {
  const int np = numParticles();
  fslots_.assign(ci_.size() * kPairStride + (pin_law_.empty() ? 0 : 2 * Index(np) * kWallStride), -1);
  for (std::size_t k = 0; k < ci_.size(); ++k) {
    Index* f = &fslots_[k * kPairStride];
    const Index s = pair_soff_ + fs_ * Index(k);
    const int ends[2] = {ci_[k], cj_[k]};
    for (int a = 0; a < 2; ++a) {
      for (int l = 0; l < fs_; ++l) f[pairWCol(a, l)] = pattern_.slot(Index(ends[a]) * D_, s + l);
      for (int c = 0; c < D_; ++c) f[pairWRow(a, c)] = pattern_.slot(s, Index(ends[a]) * D_ + c);
    }
    for (int l = 0; l < fs_; ++l) f[pairWBlk(l)] = pattern_.slot(s, s + l);
  }
  if (pin_law_.empty()) return;
  Index* fw = &fslots_[ci_.size() * kPairStride];
  for (int p = 0; p < np; ++p)
    for (int wall = 0; wall < 2; ++wall) {
      Index* f = fw + (2 * Index(p) + wall) * kWallStride;
      const Index s = wall_soff_ + 2 * fs_ * Index(p) + fs_ * wall;
      for (int l = 0; l < fs_; ++l) f[wallWCol(l)] = pattern_.slot(Index(p) * D_, s + l);
      for (int c = 0; c < D_; ++c) f[wallWRow(c)] = pattern_.slot(s, Index(p) * D_ + c);
      for (int l = 0; l < fs_; ++l) f[wallWBlk(l)] = pattern_.slot(s, s + l);
    }
}

// --- stick/slip state (and hold/roll of the rolling springs)

namespace {
bool isRollingRoot(RootKind k) {
  return k == RootKind::PairRolling || k == RootKind::PinRolling || k == RootKind::PlateRolling;
}
bool isFrictionRoot(RootKind k) {
  return k == RootKind::PairFriction || k == RootKind::PinFriction || k == RootKind::PlateFriction ||
         isRollingRoot(k);
}
}  // namespace

char& System::frictionFlag(const RootId& r) {
  switch (r.kind) {
    case RootKind::PairFriction: return pair_stick_[r.index];
    case RootKind::PinFriction: return pin_stick_[r.index];
    case RootKind::PlateFriction: return plate_stick_[r.index];
    case RootKind::PairRolling: return pair_hold_[r.index];
    case RootKind::PinRolling: return pin_hold_[r.index];
    default: return plate_hold_[r.index];
  }
}

double System::frictionRoot(const RootId& rid, double t, const double* y) const {
  auto pos = [&](int p) { return Map3(y + Index(p) * D_); };
  auto rot = [&](int p) { return Map3(y + Index(p) * D_ + 3); };
  const bool roll = isRollingRoot(rid.kind);
  double x = 0, c = 0, L = 0;
  bool stick = false;
  if (rid.kind == RootKind::PairFriction || rid.kind == RootKind::PairRolling) {
    const int k = rid.index, i = ci_[k], j = cj_[k];
    const Index s = pair_soff_ + fs_ * Index(k);
    const Eigen::Vector2d wr = roll ? Eigen::Vector2d(y[s + 2], y[s + 3]) : Eigen::Vector2d::Zero();
    const auto r = pairFriction<double>(pair_mindlin_[k], roll ? &pair_roll_[k] : nullptr, pair_tref_[k], r_[i],
                                        r_[j], pairInteracts(k), pos(i), rot(i), pos(j), rot(j),
                                        Eigen::Vector2d(y[s], y[s + 1]), &wr, nullptr);
    const auto& sp = roll ? r.r : r.t;
    x = sp.x, c = sp.c, L = r_[i] + r_[j], stick = (roll ? pair_hold_ : pair_stick_)[k];
  } else {
    const int p = rid.index;
    const bool pin = rid.kind == RootKind::PinFriction || rid.kind == RootKind::PinRolling;
    const auto geo = pin ? pinContact<double>(pos(p), r_[p], pin_.center_x_m, pin_.center_y_m, pin_.radius_m,
                                              *pin_.top_z_m)
                         : plateContact<double>(pos(p), r_[p], plateZ(t));
    const Index s = wall_soff_ + 2 * fs_ * Index(p) + (pin ? 0 : fs_);
    const Eigen::Vector2d wr = roll ? Eigen::Vector2d(y[s + 2], y[s + 3]) : Eigen::Vector2d::Zero();
    const MindlinLaw* rlaw = roll ? &(pin ? pin_roll_ : plate_roll_)[p] : nullptr;
    const auto r = wallFriction<double>(pin ? pin_mindlin_[p] : plate_mindlin_[p], rlaw,
                                        pin ? pin_tref_[p] : plate_tref_[p], r_[p], pin ? 1.0 : -1.0, !isRemoved(p),
                                        geo, pin, pos(p), rot(p), Eigen::Vector2d(y[s], y[s + 1]), &wr, nullptr);
    const auto& sp = roll ? r.r : r.t;
    x = sp.x, c = sp.c, L = r_[p];
    stick = roll ? (pin ? pin_hold_ : plate_hold_)[p] : (pin ? pin_stick_ : plate_stick_)[p];
  }
  return frictionRootValue(stick, x, c, L);
}

Index System::numFrictionRoots() const {
  return (rolling_ ? 2 : 1) * (Index(ci_.size()) + (pin_law_.empty() ? 0 : 2 * Index(numParticles())));
}

void System::frictionRoots(double t, const double* y, double* g) const {
  int k = 0;
  const bool walls = !pin_law_.empty();
  auto set = [&](RootKind pair, RootKind pinK, RootKind plateK) {
    for (std::size_t c = 0; c < ci_.size(); ++c) g[k++] = frictionRoot({pair, int(c)}, t, y);
    if (!walls) return;
    for (int p = 0; p < numParticles(); ++p) g[k++] = frictionRoot({pinK, p}, t, y);
    for (int p = 0; p < numParticles(); ++p) g[k++] = frictionRoot({plateK, p}, t, y);
  };
  set(RootKind::PairFriction, RootKind::PinFriction, RootKind::PlateFriction);
  if (rolling_) set(RootKind::PairRolling, RootKind::PinRolling, RootKind::PlateRolling);
}

bool System::toggleFriction(const RootId& r) {
  char& f = frictionFlag(r);
  f = !f;
  return f;
}

std::vector<std::pair<RootId, bool>> System::syncFrictionModes(double t, const double* y) {
  std::vector<std::pair<RootId, bool>> changed;
  if (!friction_) return changed;
  for (const RootId& r : roots_) {
    if (!isFrictionRoot(r.kind)) continue;
    // Decided by the cone itself: stick iff x < 0.
    char& f = frictionFlag(r);
    const char old = f;
    f = 1;
    const double g_stick = frictionRoot(r, t, y) - kRootOffset;  // -x / L
    f = g_stick > 0;
    if (f != old) changed.emplace_back(r, f != 0);
  }
  return changed;
}

void System::reanchorFriction(const double* y) {
  auto pos = [&](int p) { return Map3(y + Index(p) * D_); };
  auto rot = [&](int p) { return Map3(y + Index(p) * D_ + 3); };
  for (std::size_t k = 0; k < ci_.size(); ++k) {
    const int i = ci_[k], j = cj_[k];
    const double Rs = pair_mindlin_[k].Rstar;
    TangentialReference& ref = pair_tref_[k];
    const auto before = pairTangential<double>(ref, r_[i], r_[j], pos(i), rot(i), pos(j), rot(j));
    const Eigen::Vector2d before_r =
        rolling_ ? pairRolling<double>(ref, Rs, pos(i), rot(i), pos(j), rot(j)).u : Eigen::Vector2d::Zero();
    const double alpha = r_[i] / (r_[i] + r_[j]);
    const Vec3 tb = alpha * rotateByGibbs<double>(rot(i), ref.ct_i) + (1 - alpha) * rotateByGibbs<double>(rot(j), ref.ct_j);
    const Vec3 n = (pos(j) - pos(i)).normalized();
    Vec3 t0 = tb - n * n.dot(tb);
    t0 = t0.norm() > 1e-3 ? Vec3(t0.normalized()) : anyNormal(n);
    ref.ct_i = ref.ct_j = t0;
    ref.cs_i = ref.cs_j = n.cross(t0);
    ref.a.setZero();
    const auto raw = pairTangential<double>(ref, r_[i], r_[j], pos(i), Vec3::Zero(), pos(j), Vec3::Zero());
    ref.a = raw.u - before.u;
    if (rolling_) {  // u_r kept as well
      ref.ar.setZero();
      ref.ar = pairRolling<double>(ref, Rs, pos(i), Vec3::Zero(), pos(j), Vec3::Zero()).u - before_r;
    }
  }
  for (std::size_t p = 0; p < pin_tref_.size(); ++p)
    for (int wall = 0; wall < 2; ++wall) {
      TangentialReference& ref = (wall == 0 ? pin_tref_ : plate_tref_)[p];
      const double nz = wall == 0 ? 1.0 : -1.0, Rs = (wall == 0 ? pin_mindlin_ : plate_mindlin_)[p].Rstar;
      const auto before = wallTangential<double>(ref, r_[p], nz, pos(int(p)), rot(int(p)));
      const Eigen::Vector2d before_r =
          rolling_ ? wallRolling<double>(ref, Rs, nz, rot(int(p))).u : Eigen::Vector2d::Zero();
      ref.ct_i = Vec3::UnitX(), ref.cs_i = Vec3::UnitY(), ref.a.setZero();
      const auto raw = wallTangential<double>(ref, r_[p], nz, pos(int(p)), Vec3::Zero());
      ref.a = raw.u - before.u;
      if (rolling_) {
        ref.ar.setZero();
        ref.ar = wallRolling<double>(ref, Rs, nz, Vec3::Zero()).u - before_r;
      }
    }
}

}  // namespace ibond
