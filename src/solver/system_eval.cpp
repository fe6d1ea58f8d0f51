// Hot paths of the ODE system: right-hand side, analytic Jacobian, root functions, energy rates
// (equations in system.hpp; force laws in models/).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <system_error>
#include <thread>
#include <vector>

#include "models/rigid_body.hpp"
#include "models/rotation.hpp"
#include "solver/system.hpp"
#include "solver/system_slots.hpp"

namespace ibond {
namespace {

using Map3 = Eigen::Map<const Vec3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat6x12 = Eigen::Matrix<double, 6, 12>;

/// Optional accumulators of one load pass (energies and powers for outputs and quadratures).
struct Tally {
  double plate_force = 0, pin_force = 0, bond_energy = 0, contact_energy = 0;
  double maxwell_power = 0, damping_power = 0, friction_power = 0;
  int contacts = 0;
  System::PassRoots* roots = nullptr;  // if set: the roots computed along (System::PassRoots), sized
};
/// The stored energies only (rhsWithPotential, the merit of every event-relaxation trial): the power terms, which
/// evaluate the internal rates a second time per bond, are skipped.
struct PotentialTally : Tally {};

}  // namespace

// Particle load accumulators start from the external loads.
void System::resetLoads() {
  for (std::size_t p = 0; p < F_.size(); ++p) F_[p].setZero(), T_[p].setZero();
  for (std::size_t p = 0; p < fext_.size(); ++p) F_[p] += fext_[p];
  for (std::size_t p = 0; p < text_.size(); ++p) T_[p] += text_[p];
}

// One pass over all interactions: particle loads into F_, T_; Maxwell rates into ydot (if given); tallies.
template <class Tl>
void System::accumulateLoads(double t, const double* y, double* ydot, Tl& tally) {
  constexpr bool kTally = !std::is_same_v<Tl, std::nullptr_t>;
  constexpr bool kPowers = kTally && !std::is_same_v<Tl, PotentialTally>;
  const bool inertial = D_ == 12;
  const int np = numParticles();
  resetLoads();
  auto vel = [&](int p) { return Map3(y + Index(p) * D_ + 6); };
  auto omg = [&](int p) { return Map3(y + Index(p) * D_ + 9); };

  const int nb = numBonds();
  for (int b = 0; b < nb; ++b) {
    if (!alive_[b]) {
      if constexpr (kTally)
        if (tally.roots) tally.roots->bonds[b] = tally.roots->bonds[nb + b] = 1.0;
      continue;
    }
    const int i = bi_[b], j = bj_[b];
    const double *yi = y + Index(i) * D_, *yj = y + Index(j) * D_;
    const auto kin = bondKinematics<double>(ref_[b], Map3(yi), Map3(yi + 3), Map3(yj), Map3(yj + 3));
    const VecW w = internalState(b, y);
    const Vec6 fel = elasticForces<double>(law_[b], kin.u, w);
    if constexpr (kTally)
      if (tally.roots) bondBreakageRoots(b, fel, tally.roots->bonds.data());
    Vec12 V;
    if (inertial) V << vel(i), omg(i), vel(j), omg(j);
    const Vec12 Q = bondLoads<double>(law_[b], kin, fel, inertial ? &V : nullptr);
    F_[i] += Q.segment<3>(0), T_[i] += Q.segment<3>(3), F_[j] += Q.segment<3>(6), T_[j] += Q.segment<3>(9);
    const int nw = law_[b].nw;
    if (ydot && nw > 0) {
      const VecW r = internalRates(law_[b], kin.u, w);
      std::copy(r.data(), r.data() + nw, ydot + woff_[b]);
    }
    if constexpr (kTally) {
      tally.bond_energy += bondStoredEnergy(law_[b], kin.u, w);
      if constexpr (kPowers) {
        if (nw > 0) tally.maxwell_power += internalDissipation(law_[b], kin.u, w, internalRates(law_[b], kin.u, w));
        if (inertial) tally.damping_power += (law_[b].C.array() * (kin.B * V).array().square()).sum();
      }
    }
  }

  pin_fz_ = 0;
  // vs: velocity of the sphere's centre (inertial mode); arm: its offset from the body's centroid (clumps) or null
  auto wallLoad = [&](int p, const HertzLaw& law, const ContactState& st, const ContactGeometry<double>& c,
                      const Vec3& vs, double wall_vz, bool is_pin, const Vec3* arm) {
    if (!(c.delta > -contactReach(ncm_, law, st))) return;
    const double rate = inertial ? -c.normal.dot(vs - Vec3(0, 0, wall_vz)) : 0.0;
    const double F = normalForce<double>(ncm_, law, st, c.delta, rate);
    F_[p] += F * c.normal;
    if (arm) T_[p] += arm->cross(F * c.normal);
    if (is_pin) pin_fz_ += F * c.normal.z();
    if constexpr (kTally) {
      (is_pin ? tally.pin_force : tally.plate_force) += is_pin ? F * c.normal.z() : F;
      tally.contact_energy += normalEnergy(ncm_, law, st, c.delta);
      if constexpr (kPowers) tally.damping_power += normalDampingPower(ncm_, law, c.delta, rate);
      tally.contacts += (c.delta > 0 || F != 0.0);
    }
  };
  if (!pin_law_.empty() && !clump_) {
    const double zp = plateZ(t), zt = pinTopZ(y);
    for (int p = 0; p < np; ++p) {
      if (isRemoved(p)) continue;
      const Map3 x(y + Index(p) * D_);
      const Vec3 v = inertial ? Vec3(vel(p)) : Vec3::Zero();
      wallLoad(p, pin_law_[p], pin_cs_[p],
               pinContact<double>(x, r_[p], pin_.center_x_m, pin_.center_y_m, pin_.radius_m, zt), v, 0.0, true,
               nullptr);
      wallLoad(p, plate_law_[p], plate_cs_[p], plateContact<double>(x, r_[p], zp), v, -plate_.v, false, nullptr);
    }
  } else if (clump_) {  // every member sphere of a clump, its force through the member centre (rigid_body.hpp)
    const double zp = plateZ(t), zt = pinTopZ(y);
    for (int k = 0; k < numWallContacts(); ++k) {
      const int p = mbody_[k];
      const Vec3 arm = memberArm<double>(Map3(y + Index(p) * D_ + 3), marm_[k]);
      const Vec3 x = Map3(y + Index(p) * D_) + arm;
      const Vec3 v = inertial ? Vec3(vel(p) + omg(p).cross(arm)) : Vec3::Zero();
      wallLoad(p, pin_law_[k], pin_cs_[k],
               pinContact<double>(x, mr_[k], pin_.center_x_m, pin_.center_y_m, pin_.radius_m, zt), v, 0.0, true,
               &arm);
      wallLoad(p, plate_law_[k], plate_cs_[k], plateContact<double>(x, mr_[k], zp), v, -plate_.v, false, &arm);
    }
  }

  for (std::size_t k = 0; k < ci_.size(); ++k) {
    if (!pairInteracts(int(k))) continue;
    const int i = ci_[k], j = cj_[k];
    const Vec3 d = Map3(y + Index(j) * D_) - Map3(y + Index(i) * D_);
    const double L = d.norm(), delta = r_[i] + r_[j] - L;
    if (!(delta > -contactReach(ncm_, pair_law_[k], pair_cs_[k]))) continue;
    const Vec3 n = d / L;
    const double rate = inertial ? -n.dot(vel(j) - vel(i)) : 0.0;
    const double F = normalForce<double>(ncm_, pair_law_[k], pair_cs_[k], delta, rate);
    F_[j] += F * n, F_[i] -= F * n;
    if constexpr (kTally) {
      tally.contact_energy += normalEnergy(ncm_, pair_law_[k], pair_cs_[k], delta);
      if constexpr (kPowers) tally.damping_power += normalDampingPower(ncm_, pair_law_[k], delta, rate);
      tally.contacts += (delta > 0 || F != 0.0);
    }
  }

  if (friction_) {
    FrictionTally ft;
    double* friction_roots = nullptr;
    if constexpr (kTally)
      if (tally.roots) friction_roots = tally.roots->friction.data();
    frictionLoads(t, y, ydot, kTally ? &ft : nullptr, friction_roots);
    if constexpr (kTally) {
      tally.contact_energy += ft.energy;
      tally.friction_power += ft.slip_power;
      tally.damping_power += ft.damping_power;
      tally.pin_force += ft.pin_fz;
      tally.plate_force += ft.plate_fz;
    }
  }
}

void System::rhs(double t, const double* y, double* ydot) {
  std::nullptr_t none;
  rhsPass(t, y, ydot, none);
}

void System::rhsWithQuadratures(double t, const double* y, double* ydot, double* q, PassRoots* pass) {
  Tally tl;
  if (pass) {  // (no allocation while the bonds and candidates stay)
    pass->bonds.resize(2 * Index(numBonds()));
    pass->friction.resize(friction_ ? numFrictionRoots() : 0);
  }
  tl.roots = pass;
  rhsPass(t, y, ydot, tl);
  quadraturesFromTally(t, tl, y, q);
}

double System::rhsWithPotential(double t, const double* y, double* ydot) {
  PotentialTally tl;
  rhsPass(t, y, ydot, tl);
  double U = tl.bond_energy + tl.contact_energy;
  if (rig_ >= 0) U += rigEnergy(rig_law_, y[rig_]);
  for (std::size_t p = 0; p < fext_.size(); ++p) U -= fext_[p].dot(Map3(y + Index(p) * D_));
  return U;
}

bool System::hasPotential() const {
  return !friction_ && std::all_of(text_.begin(), text_.end(), [](const Vec3& T) { return T.isZero(0.0); });
}

template <class Tl>
void System::rhsPass(double t, const double* y, double* ydot, Tl& tally) {
  for (int b = 0; b < numBonds(); ++b)
    if (woff_[b] >= 0 && !alive_[b]) std::fill(ydot + woff_[b], ydot + woff_[b] + law_[b].nw, 0.0);
  accumulateLoads(t, y, ydot, tally);
  for (int p = 0; p < numParticles(); ++p) {
    const double* s = y + Index(p) * D_;
    double* f = ydot + Index(p) * D_;
    const Vec3 g = Map3(s + 3);
    auto out = [f](int k) { return Eigen::Map<Vec3>(f + k); };
    if (!prescribed_.empty() && prescribed_[p]) {
      out(0) = pv_[p];
      out(3) = 0.5 * gibbsRateMatrix(g) * pw_[p];
      if (D_ == 12) out(6).setZero(), out(9).setZero();
    } else if (D_ == 6) {
      out(0) = F_[p] / c_[p];
      out(3) = 0.5 * gibbsRateMatrix(g) * T_[p] / cr_[p];
    } else {
      out(0) = Map3(s + 6);
      out(3) = 0.5 * gibbsRateMatrix(g) * Map3(s + 9);
      out(6) = F_[p] / m_[p];
      out(9) = T_[p] / inertia_[p];
    }
  }
  if (clump_ && D_ == 12) clumpEulerRates(y, ydot);  // Euler's equations with the full inertia tensor
  if (flow_) addBackgroundFlow(t, y, ydot, 1.0);
  if (rig_ >= 0) ydot[rig_] = rigRate(rig_law_, y[rig_], pin_fz_);
}

double System::backgroundStrainRate(double t) const {
  if (!flow_) return 0.0;
  const double gap = plateZ(t) - *pin_.top_z_m;  // > 0 while the agglomerate is between pin and plate
  return gap > 0 ? -plate_.v / gap : 0.0;
}

Vec3 System::backgroundVelocity(double t, const Vec3& x) const {
  if (!flow_) return Vec3::Zero();  // (and no pin face height may be set: walls = false)
  return Vec3(0, 0, backgroundStrainRate(t) * (x.z() - *pin_.top_z_m));
}

void System::addBackgroundFlow(double t, const double* y, double* ydot, double sign) const {
  if (!flow_ || plate_.v == 0) return;
  for (int p = 0; p < numParticles(); ++p)
    if (!isPrescribed(p)) ydot[Index(p) * D_ + 2] += sign * backgroundVelocity(t, Map3(y + Index(p) * D_)).z();
}

void System::addBackgroundFlowJacobian(double t, double* values, double sign) const {
  if (!flow_ || plate_.v == 0) return;
  const double rate = sign * backgroundStrainRate(t);
  for (int p = 0; p < numParticles(); ++p)
    if (!isPrescribed(p)) values[diag_slots_[Index(p) * D_ + 2] + 2] += rate;
}

namespace {
/// The bond loop of System::jacobian takes a second thread from this many bonds per thread on (broken ones count; a
/// bond's blocks cost ~4 us at N = 1 000, a thread's start and the summing of its buffer ~0.1 ms there).
constexpr int kMinBondsPerThread = 100;
/// The most threads the bond loop uses (solver.assembly_threads allows 1-8).
constexpr int kMaxAssemblyThreads = 8;
}  // namespace

void System::bondJacobian(int b0, int b1, const double* y, double* vals, Vec3* F, Vec3* T,
                          bool freeze_internal) const {
  using AD12 = AD<12>;
  const bool inertial = D_ == 12;
  const int rowOff = inertial ? 6 : 0;  // rows of the force/torque balance: dx/dt, dg/dt (QS) or dv/dt, dw/dt
  auto vel = [&](int p) { return Map3(y + Index(p) * D_ + 6); };
  auto omg = [&](int p) { return Map3(y + Index(p) * D_ + 9); };
  for (int b = b0; b < b1; ++b) {
    if (!alive_[b]) continue;
    const int ends[2] = {bi_[b], bj_[b]};
    const double *yi = y + Index(ends[0]) * D_, *yj = y + Index(ends[1]) * D_;
    const auto kin = bondKinematics<AD12>(ref_[b], seed<12>(Map3(yi), 0), seed<12>(Map3(yi + 3), 3),
                                          seed<12>(Map3(yj), 6), seed<12>(Map3(yj + 3), 9));
    const BondLaw& law = law_[b];
    const int nw = law.nw;
    const VecW w = internalState(b, y);
    const auto fel = elasticForces<AD12>(law, kin.u, w);
    Vec12 V;
    if (inertial) V << vel(ends[0]), omg(ends[0]), vel(ends[1]), omg(ends[1]);
    const auto Q = bondLoads<AD12>(law, kin, fel, inertial ? &V : nullptr);
    Eigen::Matrix<double, 12, 12> dQ;
    Mat6x12 Bv;
    for (int r = 0; r < 12; ++r) dQ.row(r) = Q[r].derivatives().transpose();
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 12; ++c) Bv(r, c) = kin.B(r, c).value();
    for (int a = 0; a < 2; ++a) {
      for (int k = 0; k < 3; ++k) F[ends[a]][k] += Q[6 * a + k].value(), T[ends[a]][k] += Q[6 * a + 3 + k].value();
    }
    // dQ/dw_k = -B^T df/dw_k = B^T a_m e_m for mode m = k % 6 (springForceWeights)
    const Eigen::Matrix<double, 12, 6> dQdw = Bv.transpose() * springForceWeights(law).asDiagonal();
    Eigen::Matrix<double, 12, 12> dQdV;
    if (inertial) dQdV = -(Bv.transpose() * law.C.asDiagonal() * Bv);
    const Index* s = &slots_[Index(b) * kSlotStride];
    for (int a = 0; a < 2; ++a) {
      const Mat6 S = rowScale(ends[a], y);
      const Mat6x12 Ss = S * dQ.middleRows<6>(6 * a);
      for (int bb = 0; bb < 2; ++bb)
        for (int c = 0; c < 6; ++c)
          for (int r = 0; r < 6; ++r) vals[s[slotPair(a, bb, c)] + rowOff + r] += Ss(r, 6 * bb + c);
      if (inertial) {
        const Mat6x12 Sv = S * dQdV.middleRows<6>(6 * a);
        for (int bb = 0; bb < 2; ++bb)
          for (int c = 0; c < 6; ++c)
            for (int r = 0; r < 6; ++r) vals[s[slotPair(a, bb, 6 + c)] + rowOff + r] += Sv(r, 6 * bb + c);
      }
      if (nw > 0) {
        const Mat6 Sw = S * dQdw.middleRows<6>(6 * a);
        for (int k = 0; k < nw; ++k)
          for (int r = 0; r < 6; ++r) vals[s[slotWCol(a, k)] + rowOff + r] += Sw(r, k % 6);
      }
    }
    if (nw > 0 && !freeze_internal) {
      // dw/dt = phi(u, w): rows d(phi)/du du/dq; the internal block d(phi)/dw on its diagonal and couplings.
      Vec6 u;
      Mat6x12 du;
      for (int k = 0; k < 6; ++k) u[k] = kin.u[k].value(), du.row(k) = kin.u[k].derivatives().transpose();
      InternalRateJacobian P;
      internalRateJacobian(law, u, w, P);
      for (int k = 0; k < nw; ++k) {
        const Eigen::Matrix<double, 1, 12> Pdu = P.du.row(k) * du;
        for (int bb = 0; bb < 2; ++bb)
          for (int c = 0; c < 6; ++c) vals[s[slotWRow(bb, c)] + k] += Pdu(6 * bb + c);
        vals[s[slotWDiag(k)]] += P.dw(k, k);
      }
      int q = 0;
      for (const InternalEntry& e : internalCouplings(law.model)) vals[s[slotWOff(q++)]] += P.dw(e.row, e.col);
    }
  }
}

void System::jacobian(double t, const double* y, double* vals, bool freeze_internal) {
  using AD6 = AD<6>;
  using AD3 = AD<3>;
  const bool inertial = D_ == 12;
  const int rowOff = inertial ? 6 : 0;  // rows of the force/torque balance: dx/dt, dg/dt (QS) or dv/dt, dw/dt
  const int np = numParticles();
  std::fill(vals, vals + pattern_.nnz(), 0.0);
  resetLoads();  // the totals are needed by the own terms below

  auto vel = [&](int p) { return Map3(y + Index(p) * D_ + 6); };
  auto omg = [&](int p) { return Map3(y + Index(p) * D_ + 9); };

  // Bonds: 12 x 12 blocks on (i, j) and their internal variables; in assembly_threads_ equal ranges, each extra
  // thread into its own buffers, summed in thread order afterwards (deterministic for a given thread count).
  {
    const int nb = numBonds();
    const int nt = std::clamp(nb / kMinBondsPerThread, 1, std::min(assembly_threads_, kMaxAssemblyThreads));
    if (nt == 1) {
      bondJacobian(0, nb, y, vals, F_.data(), T_.data(), freeze_internal);
    } else {
      thread_vals_.resize(nt - 1), thread_F_.resize(nt - 1), thread_T_.resize(nt - 1);
      const auto range = [&](int k) { return int(std::int64_t(nb) * k / nt); };
      const auto share = [&, y, freeze_internal](int k) {  // range k into buffers k - 1 (no allocation after the first)
        std::vector<double>& v = thread_vals_[k - 1];
        std::vector<Vec3>& F = thread_F_[k - 1];
        std::vector<Vec3>& T = thread_T_[k - 1];
        v.assign(pattern_.nnz(), 0.0);
        F.assign(F_.size(), Vec3::Zero());
        T.assign(T_.size(), Vec3::Zero());
        bondJacobian(range(k), range(k + 1), y, v.data(), F.data(), T.data(), freeze_internal);
      };
      std::array<std::thread, kMaxAssemblyThreads - 1> pool;  // no allocation but the threads' own
      for (int k = 1; k < nt; ++k) {
        try {
          pool[k - 1] = std::thread(share, k);
        } catch (const std::system_error&) {  // no thread to be had: this one does the share
          share(k);
        }
      }
      bondJacobian(0, range(1), y, vals, F_.data(), T_.data(), freeze_internal);
      for (std::thread& th : pool)
        if (th.joinable()) th.join();
      for (int k = 0; k + 1 < nt; ++k) {
        const std::vector<double>& v = thread_vals_[k];
        for (Index e = 0; e < pattern_.nnz(); ++e) vals[e] += v[e];
        for (std::size_t p = 0; p < F_.size(); ++p) F_[p] += thread_F_[k][p], T_[p] += thread_T_[k][p];
      }
    }
  }

  // Wall contacts: 3x3 blocks on the particle's own rows.
  // With a compliant rig the pin contact depends on z_r through z - (top_z + z_r) only: d/dz_r = -d/dz.
  double dFpin_dz = 0;  // d F_pin / d z_r
  auto wallBlock = [&](int p, const HertzLaw& law, const ContactState& st, const ContactGeometry<AD3>& c,
                       double wall_vz, bool is_pin) {
    if (!(c.delta.value() > -contactReach(ncm_, law, st))) return;
    const AD3 rate = inertial ? AD3(-c.normal.dot((vel(p) - Vec3(0, 0, wall_vz)).cast<AD3>())) : AD3(0.0);
    const AD3 F = normalForce<AD3>(ncm_, law, st, c.delta, rate);
    const V3<AD3> Fv = F * c.normal;
    Mat3 dF;
    for (int r = 0; r < 3; ++r) dF.row(r) = Fv[r].derivatives().transpose(), F_[p][r] += Fv[r].value();
    const double sc = 1.0 / (inertial ? m_[p] : c_[p]);
    const Index* d = &diag_slots_[Index(p) * D_];
    for (int cc = 0; cc < 3; ++cc)
      for (int r = 0; r < 3; ++r) vals[d[cc] + rowOff + r] += sc * dF(r, cc);
    if (is_pin && rig_ >= 0) {
      for (int r = 0; r < 3; ++r) vals[rig_col_slots_[p] + r] -= sc * dF(r, 2);
      for (int cc = 0; cc < 3; ++cc) vals[rig_row_slots_[3 * Index(p) + cc]] += rigRateDF(rig_law_) * dF(2, cc);
      dFpin_dz -= dF(2, 2);
    }
    const double cd = inertial ? normalDampingCoefficient(ncm_, law, c.delta.value()) : 0.0;
    if (cd > 0) {
      const Vec3 n(c.normal[0].value(), c.normal[1].value(), c.normal[2].value());
      const Mat3 dFv = -cd * n * n.transpose();
      for (int cc = 0; cc < 3; ++cc)
        for (int r = 0; r < 3; ++r) vals[d[6 + cc] + rowOff + r] += sc * dFv(r, cc);
    }
  };
  if (clump_) {
    clumpWallJacobian(t, y, vals);
  } else if (!pin_law_.empty()) {
    const double zp = plateZ(t), zt = pinTopZ(y);
    for (int p = 0; p < np; ++p) {
      if (isRemoved(p)) continue;
      const auto x = seed<3>(Map3(y + Index(p) * D_), 0);
      wallBlock(p, pin_law_[p], pin_cs_[p],
                pinContact<AD3>(x, r_[p], pin_.center_x_m, pin_.center_y_m, pin_.radius_m, zt), 0.0, true);
      wallBlock(p, plate_law_[p], plate_cs_[p], plateContact<AD3>(x, r_[p], zp), -plate_.v, false);
    }
  }
  if (rig_ >= 0) vals[rig_diag_slot_] += rigRateDz(rig_law_) + rigRateDF(rig_law_) * dFpin_dz;

  // Sphere–sphere contacts: blocks on (i, j).
  for (std::size_t k = 0; k < ci_.size(); ++k) {
    if (!pairInteracts(int(k))) continue;
    const int ends[2] = {ci_[k], cj_[k]};
    const V3<AD6> d = seed<6>(Map3(y + Index(ends[1]) * D_), 3) - seed<6>(Map3(y + Index(ends[0]) * D_), 0);
    const AD6 L = d.norm(), delta = r_[ends[0]] + r_[ends[1]] - L;
    if (!(delta.value() > -contactReach(ncm_, pair_law_[k], pair_cs_[k]))) continue;
    const V3<AD6> n = d / L;
    const AD6 rate = inertial ? AD6(-n.dot((vel(ends[1]) - vel(ends[0])).cast<AD6>())) : AD6(0.0);
    const V3<AD6> Fv = normalForce<AD6>(ncm_, pair_law_[k], pair_cs_[k], delta, rate) * n;  // on j; -Fv on i
    Eigen::Matrix<double, 3, 6> dF;
    for (int r = 0; r < 3; ++r) {
      dF.row(r) = Fv[r].derivatives().transpose();
      F_[ends[1]][r] += Fv[r].value(), F_[ends[0]][r] -= Fv[r].value();
    }
    Mat3 dFv = Mat3::Zero();
    const double cd = inertial ? normalDampingCoefficient(ncm_, pair_law_[k], delta.value()) : 0.0;
    if (cd > 0) {
      const Vec3 nv(n[0].value(), n[1].value(), n[2].value());
      dFv = -cd * nv * nv.transpose();
    }
    const Index* s = &slots_[(bi_.size() + k) * kSlotStride];
    // A candidate without pattern blocks (joined at a rebuild that kept the pattern) within its range: its blocks
    // are left out until the run rebuilds the pattern (hasUnpatternedContact; system_neighbours.cpp).
    if (s[slotPair(0, 1, 0)] < 0) continue;
    for (int a = 0; a < 2; ++a) {
      const double sign = a == 1 ? 1.0 : -1.0, sc = sign / (inertial ? m_[ends[a]] : c_[ends[a]]);
      for (int bb = 0; bb < 2; ++bb)
        for (int cc = 0; cc < 3; ++cc) {
          for (int r = 0; r < 3; ++r) vals[s[slotPair(a, bb, cc)] + rowOff + r] += sc * dF(r, 3 * bb + cc);
          if (inertial)
            for (int r = 0; r < 3; ++r)
              vals[s[slotPair(a, bb, 6 + cc)] + rowOff + r] += sc * (bb == 1 ? 1.0 : -1.0) * dFv(r, cc);
        }
    }
  }

  if (friction_) frictionJacobian(t, y, vals);

  // Prescribed particles: their rows do not depend on forces (cleared), dg/dt = 1/2 W(g) omega_p.
  if (!prescribed_.empty()) {
    const auto& rows = pattern_.rowIdx();
    const Index nrows = Index(np) * D_;
    for (Index k = 0; k < pattern_.nnz(); ++k)
      if (rows[k] < nrows && prescribed_[rows[k] / D_]) vals[k] = 0.0;
  }
  // Own terms of each particle: d(1/2 W(g) a)/dg with a = T / c_r (QS) or omega; dx/dt = v (inertial).
  for (int p = 0; p < np; ++p) {
    const Index* d = &diag_slots_[Index(p) * D_];
    const Vec3 g = Map3(y + Index(p) * D_ + 3);
    if (!prescribed_.empty() && prescribed_[p]) {
      const Mat3 G = 0.5 * gibbsRateDerivative(g, pw_[p]);
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) vals[d[3 + c] + 3 + r] += G(r, c);
    } else if (!inertial) {
      const Mat3 G = 0.5 * gibbsRateDerivative(g, T_[p] / cr_[p]);
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) vals[d[3 + c] + 3 + r] += G(r, c);
    } else {
      const Mat3 G = 0.5 * gibbsRateDerivative(g, omg(p)), W = 0.5 * gibbsRateMatrix(g);
      for (int c = 0; c < 3; ++c) {
        vals[d[6 + c] + c] += 1.0;
        for (int r = 0; r < 3; ++r) vals[d[3 + c] + 3 + r] += G(r, c), vals[d[9 + c] + 3 + r] += W(r, c);
      }
    }
  }
  if (clump_ && inertial) clumpEulerJacobian(y, vals);  // d(domega/dt)/d(g, omega) at fixed torque
  if (flow_) addBackgroundFlowJacobian(t, vals, 1.0);
}

// Contact roots, with a flag per contact (touching or not) and a band against chattering (delta the overlap, L the
// radius or the sum of the radii):
//   apart:     g = kContactRootOffset - delta / L   fires once delta > 1e-9 L             (contact_on)
//   touching:  g = kContactReleaseBand + delta / L  fires once delta < -kContactReleaseBand L (contact_off)
// The force is continuous at delta = 0 and does not depend on the flag; the flag only makes one event per
// transition. Without it a contact grazing at delta ~ 0 (a fragment sliding along a neighbour under no normal
// load) crossed zero back and forth at every step, each crossing a root stop: measured on the 5 % variant of the
// default case with friction, 600 on/off events of one pair in 1e-11 s of simulated time at steps of 1e-13 s. The
// offset also keeps g away from an identically zero value for bodies that touch exactly and stay so (CVODE
// rejects such roots).
constexpr double kContactRootOffset = 1e-9;
constexpr double kContactReleaseBand = 1e-7;

double System::contactRoot(int slot, double delta_over_L) const {
  return touching_[slot] ? kContactReleaseBand + delta_over_L : kContactRootOffset - delta_over_L;
}

void System::bondBreakageRoots(int b, const Vec6& spring_forces, double* g) const {
  const int nb = numBonds();
  const auto st = bondStresses(law_[b], spring_forces);
  g[b] = 1.0 - st[0] / law_[b].sigma_max;
  g[nb + b] = 1.0 - st[1] / law_[b].tau_max;
}

void System::roots(double t, const double* y, double* g, const PassRoots* pass) const {
  const int nb = numBonds(), np = numParticles();
  if (pass)
    std::copy(pass->bonds.begin(), pass->bonds.end(), g);
  else
    for (int b = 0; b < nb; ++b) {
      if (alive_[b])
        bondBreakageRoots(b, bondSpringForces(b, y), g);
      else
        g[b] = g[nb + b] = 1.0;
    }
  int k = 2 * nb;
  const int nwc = numWallContacts();
  if (clump_) {
    const double zp = plateZ(t);
    for (int m = 0; m < nwc; ++m) {
      const Vec3 x = wallSphere(m, y, nullptr).first;
      g[k + m] = contactRoot(
          m, pinContact<double>(x, mr_[m], pin_.center_x_m, pin_.center_y_m, pin_.radius_m, pinTopZ(y)).delta / mr_[m]);
      g[k + nwc + m] = contactRoot(nwc + m, plateContact<double>(x, mr_[m], zp).delta / mr_[m]);
    }
    k += 2 * nwc;
  } else if (!pin_law_.empty()) {
    const double zp = plateZ(t);
    for (int p = 0; p < np; ++p) {
      if (isRemoved(p)) {  // apart for good (removeParticle cleared the flags)
        g[k + p] = g[k + np + p] = 1.0;
        continue;
      }
      const Map3 x(y + Index(p) * D_);
      g[k + p] = contactRoot(
          p, pinContact<double>(x, r_[p], pin_.center_x_m, pin_.center_y_m, pin_.radius_m, pinTopZ(y)).delta /
                 r_[p]);
      g[k + np + p] = contactRoot(np + p, plateContact<double>(x, r_[p], zp).delta / r_[p]);
    }
    k += 2 * np;
  }
  const int pair0 = 2 * nwc;  // flag slot of pair candidate 0
  for (std::size_t c = 0; c < ci_.size(); ++c, ++k) {
    if (!pairInteracts(int(c))) {
      g[k] = 1.0;
      continue;
    }
    const int i = ci_[c], j = cj_[c];
    const double L = (Map3(y + Index(j) * D_) - Map3(y + Index(i) * D_)).norm();
    g[k] = contactRoot(pair0 + int(c), (r_[i] + r_[j] - L) / (r_[i] + r_[j]));
  }
  for (int p = 0; p < np; ++p, ++k) g[k] = 1.0 - Map3(y + Index(p) * D_ + 3).squaredNorm() / rebase_g2_;
  g[k++] = neighbourRoot(y);
  // elastic_plastic bonds: yield onset / end per mode group (kinks of the rhs) and the plastic failure strain.
  for (int b : plastic_) {
    if (!alive_[b]) {
      for (int q = 0; q < 5; ++q) g[k++] = 1.0;
      continue;
    }
    const VecW w = internalState(b, y);
    const Vec6 e = bondSpringForces(b, y).cwiseQuotient(law_[b].K);  // f = K (u - w)
    for (int q = 0; q < 4; ++q) g[k++] = yieldRoot(law_[b], e, q);
    g[k++] = 1.0 - plasticStrain(law_[b], w) / law_[b].eps_fail;
  }
  if (friction_) {
    if (pass)
      std::copy(pass->friction.begin(), pass->friction.end(), g + k);
    else
      frictionRoots(t, y, g + k);
    k += int(numFrictionRoots());
  }
  contactRoots(t, y, g + k);
}

Vec6 System::bondSpringForces(int b, const double* y) const {
  const double *yi = y + Index(bi_[b]) * D_, *yj = y + Index(bj_[b]) * D_;
  const auto kin = bondKinematics<double>(ref_[b], Map3(yi), Map3(yi + 3), Map3(yj), Map3(yj + 3));
  return elasticForces<double>(law_[b], kin.u, internalState(b, y));
}

VecW System::internalState(int b, const double* y) const {
  VecW w = VecW::Zero();
  if (woff_[b] >= 0) std::copy(y + woff_[b], y + woff_[b] + law_[b].nw, w.data());
  return w;
}

void System::quadratureRates(double t, const double* y, double* q) {
  Tally tl;
  accumulateLoads(t, y, nullptr, tl);
  quadraturesFromTally(t, tl, y, q);
}

// The energy rates from the tally of a load pass (F_, T_ and pin_fz_ of that pass); y as in that pass.
template <class Tl>
void System::quadraturesFromTally(double t, const Tl& tl, const double* y, double* q) const {
  q[kPlateWork] = tl.plate_force * plate_.v;
  double drag = 0;
  if (D_ == 6)
    for (int p = 0; p < numParticles(); ++p)
      if (!isPrescribed(p))  // F . dx/dt + T . (rotation rate): the loads' work against the drag (and the flow)
        drag += F_[p].squaredNorm() / c_[p] + T_[p].squaredNorm() / cr_[p] +
                (flow_ ? F_[p].dot(backgroundVelocity(t, Map3(y + Index(p) * D_))) : 0.0);
  if (rig_ >= 0) drag += rigDragPower(rig_law_, rigRate(rig_law_, y[rig_], pin_fz_));
  q[kDragLoss] = drag;
  q[kMaxwellLoss] = tl.maxwell_power;
  q[kDampingLoss] = tl.damping_power;
  q[kFrictionLoss] = tl.friction_power;
}

Measures System::measure(double t, const double* y) {
  Tally tl;
  accumulateLoads(t, y, nullptr, tl);
  Measures m;
  m.plate_force_N = tl.plate_force;
  m.pin_force_N = tl.pin_force;
  m.bond_energy_J = tl.bond_energy;
  m.contact_energy_J = tl.contact_energy;
  m.contacts = tl.contacts;
  for (int b = 0; b < numBonds(); ++b) m.intact_bonds += bondIntact(b);
  if (rig_ >= 0) m.rig_energy_J = rigEnergy(rig_law_, y[rig_]), m.rig_deflection_m = -y[rig_];
  if (D_ == 12)
    for (int p = 0; p < numParticles(); ++p)
      m.kinetic_energy_J += 0.5 * m_[p] * Map3(y + Index(p) * D_ + 6).squaredNorm() +
                            (clump_ ? rotationalKineticEnergy(Iref_[p], Map3(y + Index(p) * D_ + 3),
                                                              Map3(y + Index(p) * D_ + 9))
                                    : 0.5 * inertia_[p] * Map3(y + Index(p) * D_ + 9).squaredNorm());
  return m;
}

int System::contactSlot(const RootId& r) const {
  const int nwc = numWallContacts();
  if (r.kind == RootKind::PinContact) return r.index;
  if (r.kind == RootKind::PlateContact) return nwc + r.index;
  return 2 * nwc + r.index;
}

bool System::toggleContact(const RootId& r) {
  char& f = touching_[contactSlot(r)];
  f = !f;
  return f;
}

std::vector<std::pair<RootId, bool>> System::syncContacts(double t, const double* y) {
  std::vector<std::pair<RootId, bool>> changed;
  std::vector<double> g(numRoots());
  roots(t, y, g.data());
  for (std::size_t q = 0; q < roots_.size(); ++q) {
    const RootKind k = roots_[q].kind;
    if (k != RootKind::PinContact && k != RootKind::PlateContact && k != RootKind::PairContact) continue;
    if (g[q] < 0) changed.emplace_back(roots_[q], toggleContact(roots_[q]));
  }
  return changed;
}

}  // namespace ibond
