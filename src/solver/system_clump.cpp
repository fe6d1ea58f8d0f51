// Multi-sphere clumps in the System: a body p is rigid, made of member spheres k (radius r_k, arm c_k = R_ref s_k
// from the centroid), each with its own pin and plate contact (the normal law of [contact] model, normal_contact.hpp).
//   member centre x_k = x_p + R(g_p) c_k, velocity v_k = v_p + omega_p x R(g_p) c_k        (models/rigid_body.hpp)
//   loads on the body: F_p += F_k n_k, T_p += R(g_p) c_k x F_k n_k (frictionless: the force passes through x_k)
//   inertial mode: dv/dt = F / m, domega/dt = I_w^-1 (T - omega x I_w omega), I_w = R(g) I_ref R(g)^T
//   quasi-static mode: dx/dt = F / c, dg/dt = 1/2 W(g) T / c_r with the scalar drags c = m / t_d and
//     c_r = (tr I / 3) / t_d (the drag only sets how fast the slaved coordinates relax, not the equilibrium)
//   mass m = rho V and I_body = rho J of the union of the members (core/clump.hpp); the wall contacts' m* = m.
// Not supported with clumps (constructor errors): bonds, hertz_mindlin friction, machine compliance; clumps do not
// touch each other (no pair candidates).
// Jacobian: forward AD over (x, g, v, omega) of each member contact (its dependence on g through R(g) c_k), and of
// Euler's equations over (g, omega) at fixed torque (the torque's own dependence is in the contact blocks).
#include <stdexcept>

#include "models/rigid_body.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {
using Map3 = Eigen::Map<const Vec3>;
}  // namespace

void System::checkClumpConfig(const Agglomerate& a, const SystemConfig& cfg) const {
  auto no = [](const std::string& what) { throw std::invalid_argument("multi-sphere clumps: " + what); };
  if (a.clumps.size() != a.particles.size()) no("one clump per particle (body) expected");
  if (!a.bonds.empty()) no("bonds between clumps are not supported");
  if (cfg.contact.model == "hertz_mindlin") no("contact.model = hertz_mindlin (friction) is not supported yet");
  if (cfg.contact.model == "linear_spring_dashpot" && cfg.contact["friction_coefficient"] > 0)
    no("contact.friction_coefficient > 0 (friction) is not supported yet");
  if (cfg.rig_compliance_m_per_N > 0) no("rig.compliance_m_per_N > 0 is not supported");
}

void System::addClumpBody(const Clump& c, double rho, double Estar_pin, double Estar_plate, double zeta) {
  const int p = static_cast<int>(m_.size());
  const double m = rho * c.volume_m3;
  const Mat3 I = rho * c.second_moment_m5;
  m_.push_back(m);
  inertia_.push_back(I.trace() / 3);
  Iref_.push_back(I);
  Iinv_.push_back(I.inverse());
  x0_.back() = c.centroid;
  for (std::size_t k = 0; k < c.centres.size(); ++k) {
    mbody_.push_back(p);
    mr_.push_back(c.radii[k]);
    marm_.push_back(c.centres[k] - c.centroid);
    pin_law_.push_back({Estar_pin, c.radii[k], m, zeta, c.radii[k]});
    plate_law_.push_back({Estar_plate, c.radii[k], m, zeta, c.radii[k]});
  }
}

void System::rebaseClumps(const double* y) {
  for (std::size_t k = 0; k < mbody_.size(); ++k)
    marm_[k] = memberArm<double>(Map3(y + Index(mbody_[k]) * D_ + 3), marm_[k]);
  for (std::size_t p = 0; p < Iref_.size(); ++p) {
    const Mat3 R = gibbsRotation(Map3(y + Index(p) * D_ + 3));
    Iref_[p] = R * Iref_[p] * R.transpose();
    Iinv_[p] = R * Iinv_[p] * R.transpose();
  }
}

Mat3 System::inertiaTensor(int p, const double* y) const {
  if (!clump_) return inertia_[p] * Mat3::Identity();
  const Mat3 R = gibbsRotation(Map3(y + Index(p) * D_ + 3));
  return R * Iref_[p] * R.transpose();
}

std::pair<Vec3, Vec3> System::wallSphere(int k, const double* y, const double* ydot) const {
  const bool inertial = D_ == 12;
  const int p = wallBody(k);
  const double* s = y + Index(p) * D_;
  if (!clump_) {
    const Vec3 v = inertial ? Vec3(Map3(s + 6)) : ydot ? Vec3(Map3(ydot + Index(p) * D_)) : Vec3::Zero();
    return {Map3(s), v};
  }
  const Vec3 g = Map3(s + 3), arm = memberArm<double>(g, marm_[k]);
  Vec3 v = Vec3::Zero();
  if (inertial) v = Map3(s + 6) + Map3(s + 9).cross(arm);
  else if (ydot) {
    const double* f = ydot + Index(p) * D_;
    v = Map3(f) + angularVelocityFromGibbsRate(g, Map3(f + 3)).cross(arm);
  }
  return {Map3(s) + arm, v};
}

void System::clumpWallJacobian(double t, const double* y, double* vals) {
  using AD12 = AD<12>;
  const bool inertial = D_ == 12;
  const double zp = plateZ(t), zt = pinTopZ(y);
  for (int k = 0; k < numWallContacts(); ++k) {
    const int p = mbody_[k];
    const double* s = y + Index(p) * D_;
    const V3<AD12> x = seed<12>(Map3(s), 0), g = seed<12>(Map3(s + 3), 3);
    const V3<AD12> arm = memberArm<AD12>(g, marm_[k]);
    const V3<AD12> xk = x + arm;
    V3<AD12> vk = V3<AD12>::Zero();
    if (inertial) vk = seed<12>(Map3(s + 6), 6) + seed<12>(Map3(s + 9), 9).cross(arm);
    const Vec3 g0 = Map3(s + 3);
    const Index* d = &diag_slots_[Index(p) * D_];
    auto block = [&](const HertzLaw& law, const ContactState& st, const ContactGeometry<AD12>& c, double wall_vz) {
      if (!(c.delta.value() > -contactReach(ncm_, law, st))) return;
      V3<AD12> vrel = vk;
      vrel.z() -= wall_vz;
      const AD12 rate = inertial ? AD12(-c.normal.dot(vrel)) : AD12(0.0);
      const V3<AD12> Fv = normalForce<AD12>(ncm_, law, st, c.delta, rate) * c.normal;
      const V3<AD12> Tv = arm.cross(Fv);
      Eigen::Matrix<double, 3, 12> dF, dT;
      for (int r = 0; r < 3; ++r) {
        dF.row(r) = Fv[r].derivatives().transpose(), dT.row(r) = Tv[r].derivatives().transpose();
        F_[p][r] += Fv[r].value(), T_[p][r] += Tv[r].value();
      }
      // rows: QS dx/dt = F / c, dg/dt = 1/2 W(g) T / c_r; inertial dv/dt = F / m, domega/dt = I_w^-1 T
      Eigen::Matrix<double, 3, 12> rowsF = dF / (inertial ? m_[p] : c_[p]), rowsT;
      if (inertial) {
        const Mat3 R = gibbsRotation(g0);
        rowsT = (R * Iinv_[p] * R.transpose()) * dT;
      } else {
        rowsT = (0.5 / cr_[p]) * gibbsRateMatrix(g0) * dT;
      }
      const int row0 = inertial ? 6 : 0;
      for (int cc = 0; cc < D_; ++cc)
        for (int r = 0; r < 3; ++r) vals[d[cc] + row0 + r] += rowsF(r, cc), vals[d[cc] + row0 + 3 + r] += rowsT(r, cc);
    };
    block(pin_law_[k], pin_cs_[k], pinContact<AD12>(xk, mr_[k], pin_.center_x_m, pin_.center_y_m, pin_.radius_m, zt),
          0.0);
    block(plate_law_[k], plate_cs_[k], plateContact<AD12>(xk, mr_[k], zp), -plate_.v);
  }
}

void System::clumpEulerRates(const double* y, double* ydot) const {
  for (int p = 0; p < numParticles(); ++p) {
    if (isPrescribed(p)) continue;
    const double* s = y + Index(p) * D_;
    Eigen::Map<Vec3>(ydot + Index(p) * D_ + 9) =
        eulerAngularAcceleration<double>(Iref_[p], Iinv_[p], Map3(s + 3), Map3(s + 9), T_[p]);
  }
}

void System::clumpEulerJacobian(const double* y, double* vals) const {
  using AD6 = AD<6>;
  for (int p = 0; p < numParticles(); ++p) {
    if (isPrescribed(p)) continue;
    const double* s = y + Index(p) * D_;
    const V3<AD6> a = eulerAngularAcceleration<AD6>(Iref_[p], Iinv_[p], seed<6>(Map3(s + 3), 0),
                                                    seed<6>(Map3(s + 9), 3), T_[p].cast<AD6>().eval());
    const Index* d = &diag_slots_[Index(p) * D_];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        vals[d[3 + c] + 9 + r] += a[r].derivatives()[c];      // d/dg
        vals[d[9 + c] + 9 + r] += a[r].derivatives()[3 + c];  // d/domega
      }
  }
}

void System::spheres(const double* y, std::vector<int>& body, std::vector<double>& centres,
                     std::vector<double>& radii) const {
  if (!clump_) {
    for (int p = 0; p < numParticles(); ++p) {
      if (isRemoved(p)) continue;
      body.push_back(p);
      centres.insert(centres.end(), y + Index(p) * D_, y + Index(p) * D_ + 3);
      radii.push_back(r_[p]);
    }
    return;
  }
  for (int k = 0; k < static_cast<int>(mbody_.size()); ++k) {
    const Vec3 x = wallSphere(k, y, nullptr).first;  // the member sphere's centre
    body.push_back(mbody_[k]);
    centres.insert(centres.end(), x.data(), x.data() + 3);
    radii.push_back(mr_[k]);
  }
}

}  // namespace ibond
