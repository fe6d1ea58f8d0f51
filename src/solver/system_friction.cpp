// Hertz–Mindlin friction of the ODE system (contact model "hertz_mindlin"): tangential loads, slip rates, their
// Jacobian blocks, the stick/slip root functions and the re-anchoring of the tangential measures at a rebase.
// Law: models/hertz_mindlin_contact.hpp. Every sphere–sphere candidate and every particle's pin and plate contact
// carries two slip states s (m) after the particle components (system.hpp). The slip rows are fast: they are
// relaxed with the particles at an event and, in the quasi-static mode, left out of IDAS' error test.
//
// Stick/slip events (root functions, with a hysteresis band against chattering; x = slip excess, c = cone radius,
// mindlinSlipExcess): a contact flagged "stick" has
//   g = -x / L + eps         (fires when the elastic displacement reaches the cone: stick -> slip)
// and a contact flagged "slip"
//   g = (x + h c) / L + eps  (fires when it falls h c = 0.05 c inside the cone: slip -> stick),
// L = r_i + r_j (pair) or r (wall), eps = 1e-12. After a toggle the new function starts at h c / L > 0, so one
// transition fires one event; crossing back needs the band h c to be traversed. The force law does not depend on
// the flag (it is C^1 in x: dw/dt = s(x) ..., see mindlinSlipRate), so an event needs no re-initialisation.
#include <cmath>
#include <numbers>
#include <tuple>

#include "solver/system.hpp"
#include "solver/system_slots.hpp"

namespace ibond {
namespace {

using Map3 = Eigen::Map<const Vec3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
constexpr double kHysteresis = 0.05;
constexpr double kRootOffset = 1e-12;
/// Rebase (and re-anchor the tangential measures) once a rotation reaches 20 degrees: the measures are exact to
/// first order in the rotation since the last anchoring (rolling by theta measures r sin(theta) instead of r theta).
constexpr double kFrictionRebaseAngle = 20.0 * std::numbers::pi / 180.0;

// Friction slot table: per pair candidate kPairStride entries, then per particle and wall (pin 0, plate 1)
// kWallStride entries. Rows of a particle (D) and rows of a slip pair (2) are contiguous in CSC.
constexpr int kPairStride = 30;  // wcol(a, l): 2a + l | wrow(b, c): 4 + 12 b + c | wblk(l): 28 + l
constexpr int kWallStride = 16;  // wcol(l): l | wrow(c): 2 + c | wblk(l): 14 + l
constexpr int pairWCol(int a, int l) { return 2 * a + l; }
constexpr int pairWRow(int b, int c) { return 4 + 12 * b + c; }
constexpr int pairWBlk(int l) { return 28 + l; }
constexpr int wallWCol(int l) { return l; }
constexpr int wallWRow(int c) { return 2 + c; }
constexpr int wallWBlk(int l) { return 14 + l; }

}  // namespace

void System::buildFriction(const SystemConfig& cfg) {
  const double mu = cfg.contact["friction_coefficient"], inv_tau = 1.0 / cfg.contact["slip_time_s"];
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
    pin_mindlin_.push_back({Gpin, mu, inv_tau, hp.Estar, hp.Rstar, hp.mstar, hp.zeta});
    plate_mindlin_.push_back({Gplate, mu, inv_tau, hl.Estar, hl.Rstar, hl.mstar, hl.zeta});
    TangentialReference ref;  // t = e_x, s = e_y: u = (x, y) + r n_w . (t, s) - a = (x, y) - a
    ref.a = x0_[p].head<2>();
    pin_tref_.push_back(ref);
    plate_tref_.push_back(ref);
  }
  pair_stick_.assign(ci_.size(), 0);
  pin_stick_.assign(pin_law_.size(), 0);
  plate_stick_.assign(pin_law_.size(), 0);
  rebase_g2_ = std::pow(std::tan(0.5 * kFrictionRebaseAngle), 2);
}

MindlinLaw System::pairMindlin(const HertzLaw& h) const {
  MindlinLaw m = mindlin_proto_;
  m.Estar = h.Estar, m.Rstar = h.Rstar, m.mstar = h.mstar, m.zeta = h.zeta;
  return m;
}

TangentialReference System::freshPairReference(int i, int j, const double* y) const {
  const Vec3 xi = Map3(y + Index(i) * D_), xj = Map3(y + Index(j) * D_);
  const Vec3 gi = Map3(y + Index(i) * D_ + 3), gj = Map3(y + Index(j) * D_ + 3);
  const Vec3 n = (xj - xi).normalized(), t0 = anyNormal(n), s0 = n.cross(t0);
  TangentialReference ref;  // body-fixed: R(g) c = current vector, R(g)^T = R(-g)
  ref.ct_i = rotateByGibbs<double>(Vec3(-gi), t0), ref.cs_i = rotateByGibbs<double>(Vec3(-gi), s0);
  ref.ct_j = rotateByGibbs<double>(Vec3(-gj), t0), ref.cs_j = rotateByGibbs<double>(Vec3(-gj), s0);
  ref.a = pairTangential<double>(ref, r_[i], r_[j], xi, gi, xj, gj).u;  // u = 0 now
  return ref;
}

std::vector<double> System::fastTimeScales() const {
  std::vector<double> t(fast_, HUGE_VAL);
  for (std::size_t k = 0; k < pair_mindlin_.size(); ++k)
    t[pair_soff_ + 2 * k] = t[pair_soff_ + 2 * k + 1] = 1.0 / pair_mindlin_[k].inv_tau_slip;
  for (std::size_t p = 0; p < pin_mindlin_.size(); ++p) {
    for (int l = 0; l < 2; ++l) t[wall_soff_ + 4 * p + l] = 1.0 / pin_mindlin_[p].inv_tau_slip;
    for (int l = 0; l < 2; ++l) t[wall_soff_ + 4 * p + 2 + l] = 1.0 / plate_mindlin_[p].inv_tau_slip;
  }
  return t;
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

/// Everything one friction contact computes, for a scalar type S (double: rhs; AD: Jacobian).
template <class S, int Q>
struct FrictionEval {
  bool active = false;       // in contact (bond broken or none) with delta > 0
  S delta, psi, c, x;        // overlap, weight, cone radius, slip excess (mindlinSlipExcess)
  V2<S> e, wdot, f, udot;    // elastic displacement, slip rate, tangential force, du/dt (inertial)
  Eigen::Matrix<S, Q, 1> Q_; // loads on q
  TangentialKinematics<S, Q> kin;
  S ct;                      // tangential dashpot coefficient (inertial)
};

/// Shared tail of a contact: force, loads, cone, slip rate from the kinematics and geometry.
template <class S, int Q>
void finishFriction(FrictionEval<S, Q>& r, const MindlinLaw& law, const V2<S>& w,
                    const Eigen::Matrix<S, Q, 1>& ddelta, const Eigen::Matrix<S, Q, 1>& dpsi,
                    const Eigen::Matrix<double, Q, 1>* V) {
  using std::sqrt;
  r.e = r.kin.u - w;
  r.ct = S(0.0);
  std::tie(r.x, r.c) = mindlinSlipExcess(law, r.active ? r.delta : S(0.0), r.psi, r.e);
  r.wdot = mindlinSlipRate(law, r.e, r.x, r.c);
  if (!r.active) {  // out of contact: x = |e|, w follows u
    r.f = V2<S>(S(0.0), S(0.0));
    r.Q_.setZero();
    return;
  }
  r.udot = V2<S>(S(0.0), S(0.0));
  if (V) r.udot = r.kin.B * V->template cast<S>();
  const V2<S> edot = r.udot - r.wdot;
  r.f = mindlinForce(law, r.delta, r.psi, r.e, V ? &edot : nullptr);
  const S k = r.psi * mindlinStiffness(law, r.delta);
  if (V && law.zeta > 0 && val(k) > 0) r.ct = 2 * law.zeta * sqrt(law.mstar * k);
  r.Q_ = mindlinLoads(law, r.kin, r.f, r.e, r.delta, r.psi, ddelta, dpsi);
}

template <class S>
FrictionEval<S, 12> pairFriction(const MindlinLaw& law, const TangentialReference& ref, double ri, double rj,
                                 bool candidate, const V3<S>& xi, const V3<S>& gi, const V3<S>& xj, const V3<S>& gj,
                                 const V2<S>& w, const Eigen::Matrix<double, 12, 1>* V) {
  FrictionEval<S, 12> r;
  r.kin = pairTangential<S>(ref, ri, rj, xi, gi, xj, gj);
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
  finishFriction(r, law, w, dd, dp, V);
  return r;
}

template <class S>
FrictionEval<S, 6> wallFriction(const MindlinLaw& law, const TangentialReference& ref, double r, double nz,
                                const ContactGeometry<S>& geo, bool pin, const V3<S>& x, const V3<S>& g,
                                const V2<S>& w, const Eigen::Matrix<double, 6, 1>* V) {
  FrictionEval<S, 6> out;
  out.kin = wallTangential<S>(ref, r, nz, x, g);
  out.delta = geo.delta;
  Eigen::Matrix<S, 6, 1> dd, dp;
  dd.setZero(), dp.setZero();
  out.psi = S(1.0);
  if (pin) {
    const auto [psi, dpsi] = pinFrictionWeight<S>(geo, r);
    out.psi = psi;
    dp.template segment<3>(0) = dpsi;
  }
  out.active = val(out.delta) > 0 && val(out.psi) > 0;
  if (out.active) dd.template segment<3>(0) = -geo.normal;
  finishFriction(out, law, w, dd, dp, V);
  return out;
}

}  // namespace

void System::frictionLoads(double t, const double* y, double* ydot, FrictionTally* tally) {
  const bool inertial = D_ == 12;
  auto pos = [&](int p) { return Map3(y + Index(p) * D_); };
  auto rot = [&](int p) { return Map3(y + Index(p) * D_ + 3); };
  auto slip = [&](Index s) { return Eigen::Vector2d(y[s], y[s + 1]); };
  auto book = [&](const auto& r, const MindlinLaw& law, Index s) {
    if (ydot) ydot[s] = r.wdot[0], ydot[s + 1] = r.wdot[1];
    if (tally && r.active) {
      tally->energy += mindlinEnergy(law, r.delta, r.psi, r.e);
      tally->slip_power += r.psi * mindlinStiffness(law, r.delta) * r.e.dot(r.wdot);
    }
  };
  for (std::size_t k = 0; k < ci_.size(); ++k) {
    const int i = ci_[k], j = cj_[k];
    const bool candidate = cbond_[k] < 0 || !alive_[cbond_[k]];
    const Index s = pair_soff_ + 2 * Index(k);
    Eigen::Matrix<double, 12, 1> V;
    if (inertial) V << Map3(y + Index(i) * D_ + 6), Map3(y + Index(i) * D_ + 9), Map3(y + Index(j) * D_ + 6),
        Map3(y + Index(j) * D_ + 9);
    const auto r = pairFriction<double>(pair_mindlin_[k], pair_tref_[k], r_[i], r_[j], candidate, pos(i), rot(i),
                                        pos(j), rot(j), slip(s), inertial ? &V : nullptr);
    if (r.active) {
      F_[i] += r.Q_.segment<3>(0), T_[i] += r.Q_.segment<3>(3), F_[j] += r.Q_.segment<3>(6),
          T_[j] += r.Q_.segment<3>(9);
      if (tally && inertial) tally->damping_power += r.ct * (r.udot - r.wdot).dot(r.udot);
    }
    book(r, pair_mindlin_[k], s);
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
      const Index s = wall_soff_ + 4 * Index(p) + 2 * wall;
      const auto r = wallFriction<double>(law, pin ? pin_tref_[p] : plate_tref_[p], r_[p], pin ? 1.0 : -1.0, geo,
                                          pin, pos(p), rot(p), slip(s), inertial ? &V : nullptr);
      if (r.active) {
        F_[p] += r.Q_.segment<3>(0), T_[p] += r.Q_.segment<3>(3);
        if (tally && inertial) tally->damping_power += r.ct * (r.udot - r.wdot).dot(r.udot);
        if (tally) (pin ? tally->pin_fz : tally->plate_fz) += pin ? r.Q_[2] : -r.Q_[2];
      }
      book(r, law, s);
    }
  }
}

void System::frictionJacobian(double t, const double* y, double* vals) {
  using AD14 = AD<14>;
  using AD8 = AD<8>;
  const bool inertial = D_ == 12;
  const int rowOff = inertial ? 6 : 0;
  auto pos = [&](int p) { return Map3(y + Index(p) * D_); };
  auto rot = [&](int p) { return Map3(y + Index(p) * D_ + 3); };
  const Index* fs = fslots_.data();

  for (std::size_t k = 0; k < ci_.size(); ++k) {
    const int ends[2] = {ci_[k], cj_[k]};
    const bool candidate = cbond_[k] < 0 || !alive_[cbond_[k]];
    const Index s = pair_soff_ + 2 * Index(k);
    Eigen::Matrix<double, 12, 1> V;
    if (inertial)
      V << Map3(y + Index(ends[0]) * D_ + 6), Map3(y + Index(ends[0]) * D_ + 9), Map3(y + Index(ends[1]) * D_ + 6),
          Map3(y + Index(ends[1]) * D_ + 9);
    V2<AD14> w(AD14(y[s], 14, 12), AD14(y[s + 1], 14, 13));
    const auto r = pairFriction<AD14>(pair_mindlin_[k], pair_tref_[k], r_[ends[0]], r_[ends[1]], candidate,
                                      seed<14>(pos(ends[0]), 0), seed<14>(rot(ends[0]), 3), seed<14>(pos(ends[1]), 6),
                                      seed<14>(rot(ends[1]), 9), w, inertial ? &V : nullptr);
    const Index* sl = &slots_[(bi_.size() + k) * kSlotStride];
    const Index* f = fs + k * kPairStride;
    if (r.active) {
      Eigen::Matrix<double, 2, 12> Bv;
      for (int a = 0; a < 2; ++a)
        for (int c = 0; c < 12; ++c) Bv(a, c) = r.kin.B(a, c).value();
      for (int a = 0; a < 2; ++a) {
        const Mat6 S = rowScale(ends[a], y);
        Eigen::Matrix<double, 6, 14> dQ;
        for (int q = 0; q < 6; ++q) {
          dQ.row(q) = r.Q_[6 * a + q].derivatives().transpose();
          (q < 3 ? F_[ends[a]][q] : T_[ends[a]][q - 3]) += r.Q_[6 * a + q].value();
        }
        const Eigen::Matrix<double, 6, 14> Sd = S * dQ;
        for (int b = 0; b < 2; ++b)
          for (int c = 0; c < 6; ++c)
            for (int q = 0; q < 6; ++q) vals[sl[slotPair(a, b, c)] + rowOff + q] += Sd(q, 6 * b + c);
        for (int l = 0; l < 2; ++l)
          for (int q = 0; q < 6; ++q) vals[f[pairWCol(a, l)] + rowOff + q] += Sd(q, 12 + l);
        if (inertial && r.ct.value() > 0) {
          const Eigen::Matrix<double, 6, 12> Sv = -r.ct.value() * S * Bv.middleCols<6>(6 * a).transpose() * Bv;
          for (int b = 0; b < 2; ++b)
            for (int c = 0; c < 6; ++c)
              for (int q = 0; q < 6; ++q) vals[sl[slotPair(a, b, 6 + c)] + rowOff + q] += Sv(q, 6 * b + c);
        }
      }
    }
    for (int l = 0; l < 2; ++l) {
      const auto& dw = r.wdot[l].derivatives();
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 6; ++c) vals[f[pairWRow(b, c)] + l] += dw[6 * b + c];
      for (int m = 0; m < 2; ++m) vals[f[pairWBlk(m)] + l] += dw[12 + m];
    }
  }
  if (pin_law_.empty()) return;
  const double zp = plateZ(t);
  const Index* fw = fs + ci_.size() * kPairStride;
  for (int p = 0; p < numParticles(); ++p) {
    Eigen::Matrix<double, 6, 1> V;
    if (inertial) V << Map3(y + Index(p) * D_ + 6), Map3(y + Index(p) * D_ + 9);
    const auto x = seed<8>(pos(p), 0), g = seed<8>(rot(p), 3);
    const Index* d = &diag_slots_[Index(p) * D_];
    for (int wall = 0; wall < 2; ++wall) {
      const bool pin = wall == 0;
      const auto geo = pin ? pinContact<AD8>(x, r_[p], pin_.center_x_m, pin_.center_y_m, pin_.radius_m, *pin_.top_z_m)
                           : plateContact<AD8>(x, r_[p], zp);
      const MindlinLaw& law = pin ? pin_mindlin_[p] : plate_mindlin_[p];
      const Index s = wall_soff_ + 4 * Index(p) + 2 * wall;
      V2<AD8> w(AD8(y[s], 8, 6), AD8(y[s + 1], 8, 7));
      const auto r = wallFriction<AD8>(law, pin ? pin_tref_[p] : plate_tref_[p], r_[p], pin ? 1.0 : -1.0, geo, pin,
                                       x, g, w, inertial ? &V : nullptr);
      const Index* f = fw + (2 * Index(p) + wall) * kWallStride;
      if (r.active) {
        const Mat6 S = rowScale(p, y);
        Eigen::Matrix<double, 6, 8> dQ;
        for (int q = 0; q < 6; ++q) {
          dQ.row(q) = r.Q_[q].derivatives().transpose();
          (q < 3 ? F_[p][q] : T_[p][q - 3]) += r.Q_[q].value();
        }
        const Eigen::Matrix<double, 6, 8> Sd = S * dQ;
        for (int c = 0; c < 6; ++c)
          for (int q = 0; q < 6; ++q) vals[d[c] + rowOff + q] += Sd(q, c);
        for (int l = 0; l < 2; ++l)
          for (int q = 0; q < 6; ++q) vals[f[wallWCol(l)] + rowOff + q] += Sd(q, 6 + l);
        if (inertial && r.ct.value() > 0) {
          Eigen::Matrix<double, 2, 6> Bv;
          for (int a = 0; a < 2; ++a)
            for (int c = 0; c < 6; ++c) Bv(a, c) = r.kin.B(a, c).value();
          const Mat6 Sv = -r.ct.value() * S * Bv.transpose() * Bv;
          for (int c = 0; c < 6; ++c)
            for (int q = 0; q < 6; ++q) vals[d[6 + c] + rowOff + q] += Sv(q, c);
        }
      }
      for (int l = 0; l < 2; ++l) {
        const auto& dw = r.wdot[l].derivatives();
        for (int c = 0; c < 6; ++c) vals[f[wallWRow(c)] + l] += dw[c];
        for (int m = 0; m < 2; ++m) vals[f[wallWBlk(m)] + l] += dw[6 + m];
      }
    }
  }
}

void System::buildFrictionSlots() {
  const int np = numParticles();
  fslots_.assign(ci_.size() * kPairStride + (pin_law_.empty() ? 0 : 2 * Index(np) * kWallStride), -1);
  for (std::size_t k = 0; k < ci_.size(); ++k) {
    Index* f = &fslots_[k * kPairStride];
    const Index s = pair_soff_ + 2 * Index(k);
    const int ends[2] = {ci_[k], cj_[k]};
    for (int a = 0; a < 2; ++a) {
      for (int l = 0; l < 2; ++l) f[pairWCol(a, l)] = pattern_.slot(Index(ends[a]) * D_, s + l);
      for (int c = 0; c < D_; ++c) f[pairWRow(a, c)] = pattern_.slot(s, Index(ends[a]) * D_ + c);
    }
    for (int l = 0; l < 2; ++l) f[pairWBlk(l)] = pattern_.slot(s, s + l);
  }
  if (pin_law_.empty()) return;
  Index* fw = &fslots_[ci_.size() * kPairStride];
  for (int p = 0; p < np; ++p)
    for (int wall = 0; wall < 2; ++wall) {
      Index* f = fw + (2 * Index(p) + wall) * kWallStride;
      const Index s = wall_soff_ + 4 * Index(p) + 2 * wall;
      for (int l = 0; l < 2; ++l) f[wallWCol(l)] = pattern_.slot(Index(p) * D_, s + l);
      for (int c = 0; c < D_; ++c) f[wallWRow(c)] = pattern_.slot(s, Index(p) * D_ + c);
      for (int l = 0; l < 2; ++l) f[wallWBlk(l)] = pattern_.slot(s, s + l);
    }
}

// --- stick/slip state

double System::frictionRoot(const RootId& rid, double t, const double* y) const {
  auto pos = [&](int p) { return Map3(y + Index(p) * D_); };
  auto rot = [&](int p) { return Map3(y + Index(p) * D_ + 3); };
  double x = 0, c = 0, L = 0;
  bool stick = false;
  if (rid.kind == RootKind::PairFriction) {
    const int k = rid.index, i = ci_[k], j = cj_[k];
    const Index s = pair_soff_ + 2 * Index(k);
    const auto r = pairFriction<double>(pair_mindlin_[k], pair_tref_[k], r_[i], r_[j],
                                        cbond_[k] < 0 || !alive_[cbond_[k]], pos(i), rot(i), pos(j), rot(j),
                                        Eigen::Vector2d(y[s], y[s + 1]), nullptr);
    x = r.x, c = r.c, L = r_[i] + r_[j], stick = pair_stick_[k];
  } else {
    const int p = rid.index;
    const bool pin = rid.kind == RootKind::PinFriction;
    const auto geo = pin ? pinContact<double>(pos(p), r_[p], pin_.center_x_m, pin_.center_y_m, pin_.radius_m,
                                              *pin_.top_z_m)
                         : plateContact<double>(pos(p), r_[p], plateZ(t));
    const Index s = wall_soff_ + 4 * Index(p) + (pin ? 0 : 2);
    const auto r = wallFriction<double>(pin ? pin_mindlin_[p] : plate_mindlin_[p], pin ? pin_tref_[p] : plate_tref_[p],
                                        r_[p], pin ? 1.0 : -1.0, geo, pin, pos(p), rot(p),
                                        Eigen::Vector2d(y[s], y[s + 1]), nullptr);
    x = r.x, c = r.c, L = r_[p], stick = (pin ? pin_stick_ : plate_stick_)[p];
  }
  return (stick ? -x : x + kHysteresis * c) / L + kRootOffset;
}

void System::frictionRoots(double t, const double* y, double* g) const {
  int k = 0;
  for (std::size_t c = 0; c < ci_.size(); ++c) g[k++] = frictionRoot({RootKind::PairFriction, int(c)}, t, y);
  if (pin_law_.empty()) return;
  for (int p = 0; p < numParticles(); ++p) g[k++] = frictionRoot({RootKind::PinFriction, p}, t, y);
  for (int p = 0; p < numParticles(); ++p) g[k++] = frictionRoot({RootKind::PlateFriction, p}, t, y);
}

bool System::toggleFriction(const RootId& r) {
  char& f = r.kind == RootKind::PairFriction ? pair_stick_[r.index]
            : r.kind == RootKind::PinFriction ? pin_stick_[r.index]
                                              : plate_stick_[r.index];
  f = !f;
  return f;
}

std::vector<std::pair<RootId, bool>> System::syncFrictionModes(double t, const double* y) {
  std::vector<std::pair<RootId, bool>> changed;
  if (!friction_) return changed;
  for (const RootId& r : roots_) {
    if (r.kind != RootKind::PairFriction && r.kind != RootKind::PinFriction && r.kind != RootKind::PlateFriction)
      continue;
    // Decided by the cone itself: stick iff x < 0.
    char& f = r.kind == RootKind::PairFriction ? pair_stick_[r.index]
              : r.kind == RootKind::PinFriction ? pin_stick_[r.index]
                                                : plate_stick_[r.index];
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
    TangentialReference& ref = pair_tref_[k];
    const auto before = pairTangential<double>(ref, r_[i], r_[j], pos(i), rot(i), pos(j), rot(j));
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
  }
  for (std::size_t p = 0; p < pin_tref_.size(); ++p)
    for (int wall = 0; wall < 2; ++wall) {
      TangentialReference& ref = (wall == 0 ? pin_tref_ : plate_tref_)[p];
      const double nz = wall == 0 ? 1.0 : -1.0;
      const auto before = wallTangential<double>(ref, r_[p], nz, pos(int(p)), rot(int(p)));
      ref.ct_i = Vec3::UnitX(), ref.cs_i = Vec3::UnitY(), ref.a.setZero();
      const auto raw = wallTangential<double>(ref, r_[p], nz, pos(int(p)), Vec3::Zero());
      ref.a = raw.u - before.u;
    }
}

}  // namespace ibond
