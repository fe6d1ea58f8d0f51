// Normal-law model of the System's contacts and its discrete contact states (normal_contact.hpp): construction
// from [contact], the switch and bridge root functions, the toggles at their events and the synchronisation of the
// flags with the state; and the largest contact stiffness k = dF/d(delta) ~ (F(delta + e) - F(delta - e)) / (2e) at
// the current overlaps (the explicit integrator's step bound).
//
// Root functions (one per contact and kind; L = r_i + r_j for a pair, r for a wall; eps = 1e-9 as the contact roots):
//   jkr        detached: g = eps - delta / L        (attach on approach at delta = 0)
//              attached: g = eps + (delta_c - delta) / L   (detach at the end of the stable branch, delta = delta_c)
//   thornton_ning loading:   g = rate / L for delta > 0, 1 otherwise   (rate = d(delta)/dt; the turning point)
//              unloading: g = (delta - delta_max) / L - eps            (reload reaches delta_max)
//   dmt with a tail cut at D_max: g = (-delta - D_max) / L            (stateless; the force jumps there)
//   bridge     none:     g = eps - delta / L        (forms at contact)
//              exists:   g = (-delta - S_c) / L     (rupture, Lian et al. 1993)
// Each toggle makes the new function start away from zero, so one transition fires one event.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/linear_spring_dashpot.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

using Map3 = Eigen::Map<const Vec3>;
constexpr double kEps = 1e-9;

NormalModel normalModelOf(const std::string& name) {
  if (name == "hertz" || name == "hertz_mindlin") return NormalModel::Hertz;
  if (name == "linear_spring_dashpot") return NormalModel::LinearSpringDashpot;
  if (name == "dmt") return NormalModel::Dmt;
  if (name == "jkr") return NormalModel::Jkr;
  if (name == "thornton_ning") return NormalModel::ThorntonNing;
  throw std::invalid_argument("SystemConfig::contact: unknown contact model '" + name + "'");
}

}  // namespace

void System::buildNormalModel(const SystemConfig& cfg) {
  const ModelParams& c = cfg.contact;
  NormalContactModel& m = ncm_;
  m.model = normalModelOf(c.model);
  switch (m.model) {
    case NormalModel::LinearSpringDashpot:
      if (c.has("stiffness_modulus_Pa")) {  // k_n = E_lin 2 r_a r_b / (r_a + r_b), a wall r_b = r_a (HertzLaw::Rlin)
        m.E_lin = c["stiffness_modulus_Pa"];
        for (const auto* laws : {&pin_law_, &plate_law_, &pair_law_})
          for (const HertzLaw& h : *laws)
            if (!(h.Rlin > 0)) throw std::invalid_argument("contact.stiffness_modulus_Pa: a contact without Rlin");
      } else {
        m.kn = c["normal_stiffness_N_per_m"];
      }
      m.zeta_lsd = mode_ == SolverMode::Inertial ? linearDampingRatioForRestitution(c["restitution_coefficient"]) : 0;
      break;
    case NormalModel::Dmt:
      m.W = c["work_of_adhesion_J_per_m2"], m.D0 = c["vdw_cutoff_distance_m"], m.Dmax = c["vdw_range_m"];
      if (m.D0 > 0 && m.Dmax <= m.D0)
        throw std::invalid_argument("contact.vdw_range_m = " + std::to_string(m.Dmax) +
                                    " m must exceed contact.vdw_cutoff_distance_m = " + std::to_string(m.D0) + " m");
      break;
    case NormalModel::Jkr:
      m.W = c["work_of_adhesion_J_per_m2"];
      break;
    case NormalModel::ThorntonNing:
      m.py = c["yield_pressure_Pa"];
      break;
    case NormalModel::Hertz:
      break;
  }
  m.V = c.has("liquid_bridge_volume_m3") ? c["liquid_bridge_volume_m3"] : 0.0;
  m.bridge = m.V > 0;
  if (m.bridge) {
    m.gamma = c["liquid_surface_tension_N_per_m"], m.theta = c["liquid_contact_angle_rad"];
    // Willett et al.'s fit covers V / R^3 <= 0.1 with R = 2 R* (liquid_bridge.hpp); the smallest R* sets the limit.
    double Rmin = HUGE_VAL;
    for (const HertzLaw& h : pair_law_) Rmin = std::min(Rmin, h.Rstar);
    for (const HertzLaw& h : plate_law_) Rmin = std::min(Rmin, h.Rstar);
    const double Vmax = 0.1 * std::pow(2 * Rmin, 3);
    if (m.V > Vmax)
      throw std::invalid_argument("contact.liquid_bridge_volume_m3 = " + std::to_string(m.V) +
                                  " m^3 is outside the range of Willett et al.'s fit, V <= 0.1 (2 R*)^3 = " +
                                  std::to_string(Vmax) + " m^3 for the smallest contact here");
  }
  pin_cs_.assign(pin_law_.size(), {});
  plate_cs_.assign(plate_law_.size(), {});
  pair_cs_.assign(ci_.size(), {});
}

bool System::contactOnsetDiscontinuous() const {
  return (ncm_.model == NormalModel::LinearSpringDashpot && mode_ == SolverMode::Inertial && ncm_.zeta_lsd > 0) ||
         (ncm_.model == NormalModel::Dmt && ncm_.D0 == 0);
}

std::pair<double, double> System::contactDeltaRate(const RootId& r, double t, const double* y,
                                                    const double* ydot) const {
  const bool inertial = D_ == 12;
  auto vel = [&](int p) { return inertial ? Vec3(Map3(y + Index(p) * D_ + 6)) : Vec3(Map3(ydot + Index(p) * D_)); };
  const bool want_rate = inertial || ydot;  // (wallSphere: the same rates for the wall contacts)
  switch (r.kind) {
    case RootKind::PairSwitch:
    case RootKind::PairBridge: {
      const int i = ci_[r.index], j = cj_[r.index];
      const Vec3 d = Map3(y + Index(j) * D_) - Map3(y + Index(i) * D_);
      const double L = d.norm();
      return {r_[i] + r_[j] - L, want_rate ? -(d / L).dot(vel(j) - vel(i)) : 0.0};
    }
    case RootKind::PinSwitch:
    case RootKind::PinBridge: {
      const auto [x, v] = wallSphere(r.index, y, ydot);
      const auto c = pinContact<double>(x, pin_law_[r.index].Rstar, pin_.center_x_m, pin_.center_y_m, pin_.radius_m,
                                        *pin_.top_z_m);
      return {c.delta, want_rate ? -c.normal.dot(v) : 0.0};
    }
    default: {  // plate
      const auto [x, v] = wallSphere(r.index, y, ydot);
      const auto c = plateContact<double>(x, plate_law_[r.index].Rstar, plateZ(t));
      return {c.delta, want_rate ? -c.normal.dot(v - Vec3(0, 0, -plate_.v)) : 0.0};
    }
  }
}

double System::maxContactStiffness(double t, const double* y) const {
  double kmax = 0;
  auto stiffness = [&](const RootId& id, const HertzLaw& h, const ContactState& s, double L) {
    const double delta = contactDeltaRate(id, t, y, nullptr).first;
    if (!(delta > -contactReach(ncm_, h, s))) return;
    const double e = 1e-6 * std::max(std::abs(delta), 1e-6 * L);
    const double dF = normalForce<double>(ncm_, h, s, delta + e, 0.0) - normalForce<double>(ncm_, h, s, delta - e, 0.0);
    kmax = std::max(kmax, dF / (2 * e));
  };
  for (int k = 0; k < numPairCandidates(); ++k)
    if (pairInteracts(k))
      stiffness({RootKind::PairSwitch, k}, pair_law_[k], pair_cs_[k], r_[ci_[k]] + r_[cj_[k]]);
  for (std::size_t p = 0; p < pin_law_.size(); ++p) {
    if (isRemoved(wallBody(int(p)))) continue;
    stiffness({RootKind::PinSwitch, int(p)}, pin_law_[p], pin_cs_[p], r_[p]);
    stiffness({RootKind::PlateSwitch, int(p)}, plate_law_[p], plate_cs_[p], r_[p]);
  }
  return kmax;
}

void System::contactRoots(double t, const double* y, double* g) const {
  const bool sw = ncm_.hasSwitch();
  if (!sw && !ncm_.bridge) return;
  const double* ydot = nullptr;
  if (sw && ncm_.model == NormalModel::ThorntonNing && D_ == 6) {
    // quasi-static: the approach rates are the overdamped particle rates F / c (one rhs pass into scratch)
    rate_scratch_.resize(n_);
    const_cast<System*>(this)->rhs(t, y, rate_scratch_.data());
    ydot = rate_scratch_.data();
  }
  const int nwc = numWallContacts();
  auto eachContact = [&](RootKind pair, RootKind pin, RootKind plate, auto&& fn) {
    for (int k = 0; k < numPairCandidates(); ++k) {
      *g++ = !pairInteracts(k) ? 1.0 : fn(RootId{pair, k}, pair_law_[k], pair_cs_[k], r_[ci_[k]] + r_[cj_[k]]);
    }
    for (int p = 0; p < nwc; ++p)
      *g++ = isRemoved(wallBody(p)) ? 1.0 : fn(RootId{pin, p}, pin_law_[p], pin_cs_[p], pin_law_[p].Rstar);
    for (int p = 0; p < nwc; ++p)
      *g++ = isRemoved(wallBody(p)) ? 1.0 : fn(RootId{plate, p}, plate_law_[p], plate_cs_[p], plate_law_[p].Rstar);
  };
  if (sw)
    eachContact(RootKind::PairSwitch, RootKind::PinSwitch, RootKind::PlateSwitch,
                [&](const RootId& id, const HertzLaw& h, const ContactState& s, double L) {
                  const auto [delta, rate] = contactDeltaRate(id, t, y, ydot);
                  switch (ncm_.model) {
                    case NormalModel::Jkr:
                      return s.attached ? kEps + (jkrLaw(ncm_, h).detachmentOverlap() - delta) / L : kEps - delta / L;
                    case NormalModel::ThorntonNing:
                      return s.unloading ? (delta - s.delta_max) / L - kEps : delta > 0 ? rate / L : 1.0;
                    default:  // dmt tail cut
                      return (-delta - ncm_.Dmax) / L;
                  }
                });
  if (ncm_.bridge)
    eachContact(RootKind::PairBridge, RootKind::PinBridge, RootKind::PlateBridge,
                [&](const RootId& id, const HertzLaw& h, const ContactState& s, double L) {
                  const double delta = contactDeltaRate(id, t, y, nullptr).first;
                  return s.bridged ? (-delta - bridgeLaw(ncm_, h).ruptureDistance()) / L : kEps - delta / L;
                });
}

std::string System::toggleContactState(const RootId& r, double t, const double* y) {
  ContactState* s = nullptr;
  switch (r.kind) {
    case RootKind::PairSwitch: case RootKind::PairBridge: s = &pair_cs_[r.index]; break;
    case RootKind::PinSwitch: case RootKind::PinBridge: s = &pin_cs_[r.index]; break;
    case RootKind::PlateSwitch: case RootKind::PlateBridge: s = &plate_cs_[r.index]; break;
    default: throw std::logic_error("toggleContactState: not a contact-state root");
  }
  const double delta = contactDeltaRate(r, t, y, nullptr).first;
  if (r.kind == RootKind::PairBridge || r.kind == RootKind::PinBridge || r.kind == RootKind::PlateBridge) {
    s->bridged = !s->bridged;
    return s->bridged ? "bridge_on" : "bridge_off";
  }
  switch (ncm_.model) {
    case NormalModel::Jkr:
      s->attached = !s->attached;
      return s->attached ? "attach" : "detach";
    case NormalModel::ThorntonNing:
      s->unloading = !s->unloading;
      if (s->unloading) s->delta_max = std::max(s->delta_max, delta);
      return s->unloading ? "unload" : "reload";
    default:
      return delta > -ncm_.Dmax ? "tail_on" : "tail_off";
  }
}

std::vector<std::pair<RootId, std::string>> System::syncContactStates(double t, const double* y, bool reversals) {
  std::vector<std::pair<RootId, std::string>> changed;
  const bool tn = ncm_.model == NormalModel::ThorntonNing, jkr = ncm_.model == NormalModel::Jkr;
  if (!tn && !jkr && !ncm_.bridge) return changed;
  std::vector<double> ydot;
  const bool tn_switch = tn && reversals;
  if (tn_switch && D_ == 6) ydot.resize(n_), rhs(t, y, ydot.data());
  // A switch that the integrator could not see: a contact in overlap (jkr attached, bridge formed silently: its
  // force is the attached one anyway), or a sign change at a re-initialisation (the plate reverses at a segment
  // boundary: thornton_ning unloads; a jump of the state beyond delta_c or S_c: detach, rupture).
  auto sync = [&](RootKind sw, RootKind br, int index, const HertzLaw& h, ContactState& s) {
    const auto [delta, rate] = contactDeltaRate({sw, index}, t, y, ydot.empty() ? nullptr : ydot.data());
    if (jkr) {
      if (delta > 0) s.attached = 1;
      else if (s.attached && delta < jkrLaw(ncm_, h).detachmentOverlap()) changed.push_back({{sw, index}, toggleContactState({sw, index}, t, y)});
    }
    if (tn_switch && !s.unloading && delta > 0 && rate < 0) changed.push_back({{sw, index}, toggleContactState({sw, index}, t, y)});
    if (tn_switch && s.unloading && delta > s.delta_max) changed.push_back({{sw, index}, toggleContactState({sw, index}, t, y)});
    if (ncm_.bridge) {
      if (delta > 0) s.bridged = 1;
      else if (s.bridged && -delta >= bridgeLaw(ncm_, h).ruptureDistance())
        changed.push_back({{br, index}, toggleContactState({br, index}, t, y)});
    }
  };
  for (int k = 0; k < numPairCandidates(); ++k)
    if (pairInteracts(k)) sync(RootKind::PairSwitch, RootKind::PairBridge, k, pair_law_[k], pair_cs_[k]);
  for (std::size_t p = 0; p < pin_cs_.size(); ++p) {
    if (isRemoved(wallBody(int(p)))) continue;
    sync(RootKind::PinSwitch, RootKind::PinBridge, int(p), pin_law_[p], pin_cs_[p]);
    sync(RootKind::PlateSwitch, RootKind::PlateBridge, int(p), plate_law_[p], plate_cs_[p]);
  }
  return changed;
}

}  // namespace ibond
