// Construction of the ODE system: particle and bond constants, contact candidates, state layout, Jacobian
// pattern and root table (equations in system.hpp).
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/neighbour_list.hpp"
#include "models/model_specs.hpp"
#include "models/rotation.hpp"
#include "models/strength_scatter.hpp"
#include "models/yade_bond.hpp"
#include "solver/system.hpp"
#include "solver/system_slots.hpp"

namespace ibond {

System::System(const Agglomerate& a, const SystemConfig& cfg)
    : mode_(cfg.mode), D_(cfg.mode == SolverMode::QuasiStatic ? 6 : 12), plate_z0_(cfg.plate_z0_m), pin_(cfg.pin) {
  const int np = static_cast<int>(a.particles.size());
  const bool inertial = mode_ == SolverMode::Inertial;
  const double rho = cfg.material.density_kg_m3, Ep = cfg.material.youngs_modulus_Pa, nup = cfg.material.poisson_ratio;
  // Tsuji dashpot ratio of the Hertz-type laws (linear_spring_dashpot has its own c_n: normal_contact.hpp)
  const double zeta_c = inertial && cfg.contact.model != "linear_spring_dashpot" ? hertzDampingRatio(cfg.contact) : 0.0;
  const double Estar_pin = effectiveModulus(Ep, nup, cfg.pin.youngs_modulus_Pa, cfg.pin.poisson_ratio);
  const double Estar_plate = effectiveModulus(Ep, nup, cfg.plate.youngs_modulus_Pa, cfg.plate.poisson_ratio);
  const double Estar_pp = effectiveModulus(Ep, nup, Ep, nup);
  clump_ = !a.clumps.empty();
  if (clump_) checkClumpConfig(a, cfg);  // system_clump.cpp
  for (const Particle& p : a.particles) {
    ids_.push_back(p.id);
    r_.push_back(p.radius);
    x0_.push_back(p.x);
    if (clump_) {  // a rigid multi-sphere body: mass properties of the union, one wall contact per member
      addClumpBody(a.clumps[ids_.size() - 1], rho, Estar_pin, Estar_plate, zeta_c);
      continue;
    }
    const double m = rho * 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius, 3);
    m_.push_back(m);
    inertia_.push_back(0.4 * m * p.radius * p.radius);
    pin_law_.push_back({Estar_pin, p.radius, m, zeta_c, p.radius});
    plate_law_.push_back({Estar_plate, p.radius, m, zeta_c, p.radius});
  }
  if (!cfg.walls) pin_law_.clear(), plate_law_.clear();
  flow_ = !inertial && cfg.drag_frame == DragFrame::Affine && cfg.walls && pin_.top_z_m.has_value();
  auto perParticle = [np](const auto& v, const char* what) {
    if (!v.empty() && static_cast<int>(v.size()) != np)
      throw std::invalid_argument(std::string("SystemConfig::") + what + ": one entry per particle expected");
    return v;
  };
  prescribed_ = perParticle(cfg.prescribed, "prescribed");
  pv_ = perParticle(cfg.prescribed_velocity, "prescribed_velocity");
  pw_ = perParticle(cfg.prescribed_angular_velocity, "prescribed_angular_velocity");
  fext_ = perParticle(cfg.external_force, "external_force");
  text_ = perParticle(cfg.external_torque, "external_torque");
  if (!prescribed_.empty()) pv_.resize(np, Vec3::Zero()), pw_.resize(np, Vec3::Zero());

  // Bonds: reference vectors at creation (t0 is any normal of the bond axis), law constants, w offsets.
  ModelParams bondParams = cfg.bond;
  if (!inertial) bondParams.values["damping_ratio"] = 0.0;  // quasi-static: the drag dissipates
  bond_zeta_ = bondParams.has("damping_ratio") ? bondParams["damping_ratio"] : 0.0;
  for (const BondSpec& b : a.bonds) {
    const Vec3 d = a.particles[b.j].x - a.particles[b.i].x;
    BondReference ref;
    ref.L0 = d.norm();
    ref.cn_i = ref.cn_j = d / ref.L0;
    ref.ct_i = ref.ct_j = anyNormal(ref.cn_i);
    const double mi = m_[b.i], mj = m_[b.j], Ii = inertia_[b.i], Ij = inertia_[b.j];
    const double meff = mi * mj / (mi + mj), Ieff = Ii * Ij / (Ii + Ij);
    bi_.push_back(b.i);
    bj_.push_back(b.j);
    if (bondParams.model == "yade_cohfrict") {  // Yade's law: own stiffnesses, shear arms r_i, r_j (yade_bond.hpp)
      const double ri = a.particles[b.i].radius, rj = a.particles[b.j].radius;
      setYadeShearArms(ref, ri, rj);
      law_.push_back(makeYadeBondLaw(bondParams, b.values, ri, rj, b.radius, ref.L0, meff, Ieff));
    } else {
      law_.push_back(makeBondLaw(bondParams, b.radius, ref.L0, meff, Ieff));
    }
    ref_.push_back(ref);
    alive_.push_back(1);
    if (law_.back().model == BondModel::ElasticPlastic) plastic_.push_back(static_cast<int>(law_.size()) - 1);
  }
  applyStrengthScatter(law_, cfg.bond);  // Weibull sigma_max, tau_max per bond (off by default)

  // Quasi-static drag, mass-proportional: c_p = m_p / t_d, c_r,p = I_p / t_d with t_d = (m_min / K_max) / t_relax,
  // so the stiffest bond mode between the lightest particles relaxes in t_relax = relaxation_time_s.
  const double td = explicitCriticalStep() * explicitCriticalStep() / cfg.relaxation_time_s;
  for (int p = 0; p < np; ++p) c_.push_back(m_[p] / td), cr_.push_back(inertia_[p] / td);

  // Sphere–sphere contact candidates: every bonded pair (active once broken), then the neighbour list of the
  // unbonded pairs with surface gap < skin (system_neighbours.cpp; rebuilt at the NeighbourRebuild root).
  if (cfg.assembly_threads < 1) throw std::invalid_argument("SystemConfig::assembly_threads: must be >= 1");
  assembly_threads_ = cfg.assembly_threads;
  if (!(cfg.neighbour_skin_ratio > 0) || !std::isfinite(cfg.neighbour_skin_ratio))
    throw std::invalid_argument("SystemConfig::neighbour_skin_ratio: must be > 0 and finite");
  double rsum = 0;
  for (double r : r_) rsum += r;
  skin_ = np > 0 ? cfg.neighbour_skin_ratio * rsum / np : 0.0;
  estar_pp_ = Estar_pp, zeta_pp_ = zeta_c;
  for (int b = 0; b < numBonds(); ++b) {
    ci_.push_back(bi_[b]), cj_.push_back(bj_[b]), cbond_.push_back(b);
    bonded_pairs_.emplace_back(std::min(bi_[b], bj_[b]), std::max(bi_[b], bj_[b]));
  }
  std::sort(bonded_pairs_.begin(), bonded_pairs_.end());
  x_built_ = x0_;
  if (!clump_)  // no clump–clump contacts (README, multi-sphere clumps)
    for (const auto& [i, j] : pairsWithGapBelowDistance(x0_, r_, skin_))
      if (!std::binary_search(bonded_pairs_.begin(), bonded_pairs_.end(), std::make_pair(i, j)))
        ci_.push_back(i), cj_.push_back(j), cbond_.push_back(-1);
  for (std::size_t k = 0; k < ci_.size(); ++k) pair_law_.push_back(pairLaw(ci_[k], cj_[k]));
  buildNormalModel(cfg);
  if (newContactRange() >= skin_)
    throw std::invalid_argument("SystemConfig::neighbour_skin_ratio: the skin " + std::to_string(skin_) +
                                " m must exceed the range of the dmt tail, contact.vdw_range_m = " +
                                std::to_string(newContactRange()) + " m");

  // State layout (buildLayout): particles, contact slip states (friction), rig, bond internal variables.
  friction_ = cfg.contact.model == "hertz_mindlin" ||
              (cfg.contact.model == "linear_spring_dashpot" && cfg.contact["friction_coefficient"] > 0);
  if (friction_) buildFriction(cfg);
  if (cfg.rig_compliance_m_per_N > 0) {  // machine compliance: the pin face displacement z_r (fast, slaved)
    if (inertial)
      throw std::invalid_argument("SystemConfig::rig_compliance_m_per_N: the inertial mode keeps the rig rigid");
    if (friction_)
      throw std::invalid_argument("SystemConfig::rig_compliance_m_per_N: not available with hertz_mindlin contacts");
    if (!cfg.walls) throw std::invalid_argument("SystemConfig::rig_compliance_m_per_N: needs the pin (walls)");
    if (!std::isfinite(cfg.rig_compliance_m_per_N))
      throw std::invalid_argument("SystemConfig::rig_compliance_m_per_N: must be finite");
    rig_ = 0;  // placed by buildLayout
    rig_law_ = {cfg.rig_compliance_m_per_N, cfg.relaxation_time_s};
  }
  buildLayout();
  buildPattern();
  buildRoots();
  touching_.assign(2 * Index(numWallContacts()) + Index(ci_.size()), 0);  // set from the state by syncContacts
  F_.resize(np);
  T_.resize(np);
  std::vector<double> y0(n_);
  initialState(y0.data());
  syncContactStates(0.0, y0.data(), false);  // contacts in overlap at t = 0 are attached / bridged
}

HertzLaw System::pairLaw(int i, int j) const {
  const double ri = r_[i], rj = r_[j], mi = m_[i], mj = m_[j];
  return {estar_pp_, ri * rj / (ri + rj), mi * mj / (mi + mj), zeta_pp_, 2 * ri * rj / (ri + rj)};
}

void System::buildLayout() {
  // particles, contact slip states (friction: fs_ per pair candidate, then 2 fs_ per particle for pin and plate;
  // fs_ = 2 slip states, 4 with the rolling states),
  // rig state, bond internal variables (law.nw per bond: 0 elastic, 12 burgers, 6 the other models)
  Index next = Index(numParticles()) * D_;
  if (friction_) {
    pair_soff_ = next;
    next += fs_ * Index(ci_.size());
    wall_soff_ = next;
    if (!pin_law_.empty()) next += 2 * fs_ * Index(numParticles());
  }
  if (rig_ >= 0) rig_ = next++;
  fast_ = next;
  woff_.clear();
  for (int b = 0; b < numBonds(); ++b) {
    const int nw = law_[b].nw;
    woff_.push_back(nw > 0 ? next : -1);
    next += nw;
  }
  n_ = next;
}

void System::buildRoots() {
  const int np = numParticles(), nc = numPairCandidates();
  const bool walls = !pin_law_.empty();
  roots_.clear();
  for (int b = 0; b < numBonds(); ++b) roots_.push_back({RootKind::BondTensile, b});
  for (int b = 0; b < numBonds(); ++b) roots_.push_back({RootKind::BondShear, b});
  const int nwc = numWallContacts();  // per particle, or per clump member; 0 without walls
  for (int p = 0; p < nwc; ++p) roots_.push_back({RootKind::PinContact, p});
  for (int p = 0; p < nwc; ++p) roots_.push_back({RootKind::PlateContact, p});
  for (int k = 0; k < nc; ++k) roots_.push_back({RootKind::PairContact, k});
  for (int p = 0; p < np; ++p) roots_.push_back({RootKind::Rebase, p});
  roots_.push_back({RootKind::NeighbourRebuild, 0});
  for (int b : plastic_) {
    for (int g = 0; g < 4; ++g) roots_.push_back({RootKind::BondYield, 4 * b + g});
    roots_.push_back({RootKind::BondPlasticFailure, b});
  }
  if (friction_) {
    for (int k = 0; k < nc; ++k) roots_.push_back({RootKind::PairFriction, k});
    if (walls) {
      for (int p = 0; p < np; ++p) roots_.push_back({RootKind::PinFriction, p});
      for (int p = 0; p < np; ++p) roots_.push_back({RootKind::PlateFriction, p});
    }
    if (rolling_) {
      for (int k = 0; k < nc; ++k) roots_.push_back({RootKind::PairRolling, k});
      if (walls) {
        for (int p = 0; p < np; ++p) roots_.push_back({RootKind::PinRolling, p});
        for (int p = 0; p < np; ++p) roots_.push_back({RootKind::PlateRolling, p});
      }
    }
  }
  auto contactRootSet = [&](RootKind pair, RootKind pin, RootKind plate) {
    for (int k = 0; k < nc; ++k) roots_.push_back({pair, k});
    for (int p = 0; p < nwc; ++p) roots_.push_back({pin, p});
    for (int p = 0; p < nwc; ++p) roots_.push_back({plate, p});
  };
  if (ncm_.hasSwitch()) contactRootSet(RootKind::PairSwitch, RootKind::PinSwitch, RootKind::PlateSwitch);
  if (ncm_.bridge) contactRootSet(RootKind::PairBridge, RootKind::PinBridge, RootKind::PlateBridge);
}

void System::buildPattern() {
  pattern_ = SparsePattern(n_);
  const int np = numParticles();
  for (int p = 0; p < np; ++p) pattern_.addBlock(Index(p) * D_, D_, Index(p) * D_, D_);
  auto addPair = [&](int i, int j, Index woff, int nw) {
    for (int a : {i, j}) {
      for (int b : {i, j}) pattern_.addBlock(Index(a) * D_, D_, Index(b) * D_, D_);
      if (woff >= 0) {
        pattern_.addBlock(Index(a) * D_, D_, woff, nw);
        pattern_.addBlock(woff, nw, Index(a) * D_, D_);
      }
    }
  };
  for (int b = 0; b < numBonds(); ++b) {
    addPair(bi_[b], bj_[b], woff_[b], law_[b].nw);
    if (woff_[b] < 0) continue;  // the (w_k, w_k) diagonal is always in the pattern
    for (const InternalEntry& e : internalCouplings(law_[b].model))
      pattern_.addBlock(woff_[b] + e.row, 1, woff_[b] + e.col, 1);
  }
  for (std::size_t k = 0; k < ci_.size(); ++k)
    if (cbond_[k] < 0) addPair(ci_[k], cj_[k], -1, 0);
  if (friction_) {  // slip (and rolling) states s (fs_): rows of the particles x columns of s, rows of s x (particles, s)
    auto addSlip = [&](Index s, int p) {
      pattern_.addBlock(Index(p) * D_, D_, s, fs_);
      pattern_.addBlock(s, fs_, Index(p) * D_, D_);
      pattern_.addBlock(s, fs_, s, fs_);
    };
    for (std::size_t k = 0; k < ci_.size(); ++k)
      addSlip(pair_soff_ + fs_ * Index(k), ci_[k]), addSlip(pair_soff_ + fs_ * Index(k), cj_[k]);
    if (!pin_law_.empty())
      for (int p = 0; p < np; ++p)
        addSlip(wall_soff_ + 2 * fs_ * Index(p), p), addSlip(wall_soff_ + 2 * fs_ * Index(p) + fs_, p);
  }
  if (rig_ >= 0)  // the pin force on every particle depends on z_r, and dz_r/dt on every particle position
    for (int p = 0; p < np; ++p) pattern_.addBlock(Index(p) * D_, D_, rig_, 1), pattern_.addBlock(rig_, 1, Index(p) * D_, D_);
  pattern_.finalize();
  buildSlots();
}

void System::buildSlots() {
  const int np = numParticles();
  // Slots: bonds first, then pair candidates (a bonded candidate reuses its bond's particle blocks; one that
  // joined at a rebuild that kept the pattern has none: -1).
  const std::size_t ninter = bi_.size() + ci_.size();
  slots_.assign(ninter * kSlotStride, -1);
  auto fill = [&](Index* s, int i, int j, Index woff, int nw) {
    const int ends[2] = {i, j};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < D_; ++c)
          s[slotPair(a, b, c)] = pattern_.slot(Index(ends[a]) * D_, Index(ends[b]) * D_ + c);
    if (woff < 0) return;
    for (int a = 0; a < 2; ++a) {
      for (int k = 0; k < nw; ++k) s[slotWCol(a, k)] = pattern_.slot(Index(ends[a]) * D_, woff + k);
      for (int c = 0; c < D_; ++c) s[slotWRow(a, c)] = pattern_.slot(woff, Index(ends[a]) * D_ + c);
    }
    for (int k = 0; k < nw; ++k) s[slotWDiag(k)] = pattern_.slot(woff + k, woff + k);
  };
  for (int b = 0; b < numBonds(); ++b) {
    Index* s = &slots_[b * kSlotStride];
    fill(s, bi_[b], bj_[b], woff_[b], law_[b].nw);
    if (woff_[b] < 0) continue;
    int q = 0;
    for (const InternalEntry& e : internalCouplings(law_[b].model))
      s[slotWOff(q++)] = pattern_.slot(woff_[b] + e.row, woff_[b] + e.col);
  }
  for (std::size_t k = 0; k < ci_.size(); ++k)
    if (pattern_.has(Index(ci_[k]) * D_, Index(cj_[k]) * D_))
      fill(&slots_[(bi_.size() + k) * kSlotStride], ci_[k], cj_[k], -1, 0);
  diag_slots_.resize(Index(np) * D_);
  for (int p = 0; p < np; ++p)
    for (int c = 0; c < D_; ++c) diag_slots_[Index(p) * D_ + c] = pattern_.slot(Index(p) * D_, Index(p) * D_ + c);
  if (friction_) buildFrictionSlots();
  if (rig_ >= 0) {
    rig_col_slots_.resize(np);
    rig_row_slots_.resize(3 * Index(np));
    for (int p = 0; p < np; ++p) {
      rig_col_slots_[p] = pattern_.slot(Index(p) * D_, rig_);
      for (int k = 0; k < 3; ++k) rig_row_slots_[3 * Index(p) + k] = pattern_.slot(rig_, Index(p) * D_ + k);
    }
    rig_diag_slot_ = pattern_.slot(rig_, rig_);
  }
}

void System::initialState(double* y) const {
  std::fill(y, y + n_, 0.0);
  for (int p = 0; p < numParticles(); ++p)
    for (int k = 0; k < 3; ++k) y[Index(p) * D_ + k] = x0_[p][k];
}

void System::absoluteTolerances(const SolverInput& s, double* atol) const {
  for (int p = 0; p < numParticles(); ++p) {
    double* a = atol + Index(p) * D_;
    for (int k = 0; k < 3; ++k) {
      a[k] = s.atol_position_m;
      a[3 + k] = s.atol_angle_rad;
      if (D_ == 12) a[6 + k] = s.atol_velocity_m_per_s, a[9 + k] = s.atol_angular_velocity_rad_per_s;
    }
  }
  for (int b = 0; b < numBonds(); ++b)  // w_k of mode k % 6: m (n, s), rad (t, b)
    for (int k = 0; k < law_[b].nw; ++k) atol[woff_[b] + k] = k % 6 < 3 ? s.atol_position_m : s.atol_angle_rad;
  for (Index k = Index(numParticles()) * D_; k < fast_; ++k) atol[k] = s.atol_position_m;  // slip states, rig [m]
}

void System::breakBond(int b) { alive_[b] = 0; }

void System::rebase(double* y) {
  for (int b = 0; b < numBonds(); ++b) {
    const Vec3 gi = Eigen::Map<const Vec3>(y + Index(bi_[b]) * D_ + 3);
    const Vec3 gj = Eigen::Map<const Vec3>(y + Index(bj_[b]) * D_ + 3);
    BondReference& r = ref_[b];
    r.cn_i = rotateByGibbs<double>(gi, r.cn_i);
    r.ct_i = rotateByGibbs<double>(gi, r.ct_i);
    r.cn_j = rotateByGibbs<double>(gj, r.cn_j);
    r.ct_j = rotateByGibbs<double>(gj, r.ct_j);
  }
  if (friction_) reanchorFriction(y);  // needs the orientations before the reset
  if (clump_) rebaseClumps(y);
  for (int p = 0; p < numParticles(); ++p)
    for (int k = 3; k < 6; ++k) y[Index(p) * D_ + k] = 0.0;
}

double System::explicitCriticalStep() const {
  double mmin = HUGE_VAL, kmax = 0;
  for (double m : m_) mmin = std::min(mmin, m);
  for (const BondLaw& l : law_) {
    const Vec6 k = instantaneousStiffness(l);
    kmax = std::max({kmax, k[0], k[1]});
  }
  if (kmax == 0)  // no bonds: the Hertz stiffness of a wall contact at 1 % overlap of the smallest particle
    for (const HertzLaw& h : plate_law_)  // R* = the sphere's (member's) radius
      kmax = std::max(kmax, 2 * h.Estar * std::sqrt(h.Rstar * 0.01 * h.Rstar));
  return std::sqrt(mmin / kmax);
}

double System::maxDampingRatio() const {
  double z = std::max(bond_zeta_, ncm_.zeta_lsd);
  for (const auto* laws : {&pin_law_, &plate_law_, &pair_law_})
    for (const HertzLaw& h : *laws) z = std::max(z, h.zeta);
  return z;
}

std::vector<int> System::rootDirections() const {
  std::vector<int> dir;
  for (const RootId& r : roots_)
    dir.push_back(r.kind == RootKind::BondTensile || r.kind == RootKind::BondShear || r.kind == RootKind::Rebase ||
                          r.kind == RootKind::BondPlasticFailure || r.kind == RootKind::NeighbourRebuild
                      ? -1
                      : 0);
  return dir;
}

}  // namespace ibond
