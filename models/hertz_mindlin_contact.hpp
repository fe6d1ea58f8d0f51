// Hertz–Mindlin contact: the Hertz normal law of hertz_contact.hpp plus a Mindlin no-slip tangential spring with
// a Coulomb limit, split into elastic, slip (friction) and damping parts. Pure functions of the scalar type S.
// Optional rolling resistance (Ai et al. 2011 type C, the same spring law on a rolling measure):
// rolling_resistance.hpp.
//
// Tangential measure (total, objective; cf. the bond shear measure of bond_kinematics.hpp). Each contact carries
// body-fixed unit vectors t_k, s_k (k = i, j; world vectors R(g_k) c) set normal to the contact normal when it is
// anchored (at every rebase, see System::rebase) and two offsets a:
//   sphere–sphere (d = x_j - x_i, alpha = r_i / (r_i + r_j), beta = 1 - alpha):
//     u = (d . (alpha t_i + beta t_j), d . (alpha s_i + beta s_j)) - a
//   sphere–wall (wall normal n_w = +e_z pin face, -e_z plate; wall tangents t_w = e_x, s_w = e_y):
//     u = (t_w . x + r n_w . t_p,  s_w . x + r n_w . s_p) - a
// To first order u is the relative tangential displacement of the two material points at the contact (sliding and
// rolling distinguished: rolling without slip gives du = 0). B = du/dq with q = (x_i, theta_i, x_j, theta_j) (or
// (x, theta) for a wall), theta a virtual world-frame rotation:
//   pair: B = [-tb^T, alpha (t_i x d)^T, tb^T, beta (t_j x d)^T] (row 1; row 2 with s),   wall: B = [t_w^T, r (t_p x n_w)^T]
// Elastic part (Mindlin 1949; Johnson, Contact Mechanics, eq. 7.32, no-slip stiffness), e = u - w:
//   k_t(delta) = 8 G* sqrt(R*) delta^(5/4) / (delta + delta_0)^(3/4) ~ 8 G* sqrt(R* delta) (1 - 3 delta_0 / (4 delta))
//   (delta_0 = 1e-8 R*),  G* = 1 / ((2 - nu_1)/G_1 + (2 - nu_2)/G_2).
//   The regularisation makes the contact onset continuous: k_t' -> 0 at delta = 0 (k_t' ~ delta^(1/4)), so the
//   normal push 1/2 k_t' |e|^2 of the tangential energy vanishes there, while the cone radius mu F_el / k_t ~
//   delta^(1/4) still -> 0, so the slip rate is continuous with the out-of-contact one (w follows u). With the
//   earlier delta / sqrt(delta + delta_0) (k_t'(0+) = 8 G* sqrt(R* / delta_0)) the push jumped by ~1e-8 N at
//   every contact onset (for |e| ~ tau_s |du/dt| ~ 1e-11 m on titania spheres): a discontinuity of the rhs.
//   stored energy U_t = 1/2 psi k_t |e|^2 with a weight psi (1; on the rim of the pin psi = n_z^2, so that the
//   friction of the pin's face fades continuously to zero on its side); loads Q = -dU_t/dq:
//   Q = -(psi k_t B^T e + 1/2 |e|^2 (psi k_t' ddelta/dq + k_t dpsi/dq))     (exactly conservative while sticking)
// Slip part (Coulomb limit psi k_t |e| <= mu F_n; regularised rate-independent slip). F_n is the normal force the
// contact exerts without its dashpot: the elastic Hertz force plus the normal part of Q, 1/2 psi k_t' |e|^2 (so
// that a sliding contact carries exactly mu F_n; with the Hertz force alone it carried ~2 % less, measured):
//   excess x = |e| - mu F_n / (psi k_t) [m],   dw/dt = s(x) e / (|e| tau_s)
// stick for x <= 0 (dw/dt = 0, exact), slip otherwise. s is a C^1 ramp: s = x^2 / (2a) for 0 < x < a, x - a/2
// above, a = 0.01 c (c = mu F_el / (psi k_t), the cone radius). A slowly sliding contact sits at the kink of the
// plain max(0, x) law (x = tau_s |dw/dt| ~ 0), where Newton iterates that cross x = 0 see the Jacobian jump
// between stick and slip; with the ramp it is continuous. The price: a contact sliding at rate v carries the
// excess x = sqrt(2 a tau_s v) (instead of tau_s v) while tau_s v < a/2, i.e. sqrt(0.02 tau_s v / c) of mu F_n,
// and tau_s v + a/2 above (tau_s the slip time; overstress psi k_t x). Out of contact (and while a
// bonded pair's bond holds) c = 0: w follows u, so a contact always starts with e ~ tau_s du/dt ~ 0.
// Slip power (dissipated): psi k_t e . dw/dt >= 0.
// Damping part (inertial mode): f_d = c_t de/dt = c_t (du/dt - dw/dt), c_t = 2 zeta sqrt(m* psi k_t) (Tsuji-type,
// vanishes at onset; in series with the slip, so that a sliding contact carries mu F_n and no viscous extra).
// Dashpot power f_d . du/dt.
// Linear variant (linear_spring_dashpot with friction_coefficient > 0; Yade's Law2_ScGeom_FrictPhys_CundallStrack
// with kn, ks = r_t kn): MindlinLaw::kn_lin > 0 replaces the Hertz elastic force by F_el = kn delta and the Mindlin
// stiffness by k_t = kt delta^2 / (delta + delta_0)^2 (kt = r_t kn, delta_0 = 1e-4 R*), i.e. the constant ks of the
// linear law with the same C^1 onset (k_t' -> 0 at delta = 0, so the normal push 1/2 k_t' |e|^2 starts at zero;
// k_t is within 1 % of kt from delta = 200 delta_0 = 0.02 R* ... 1e-6 m here, below the overlaps that carry load).
// Everything else (measures, slip law, cone, roots, energy) is shared.
#pragma once
#include <cmath>

#include "models/hertz_contact.hpp"
#include "models/rotation.hpp"

namespace ibond {

struct MindlinLaw {
  double Gstar = 0;        ///< effective shear modulus G* [Pa]
  double mu = 0;           ///< Coulomb friction coefficient [1]
  double inv_tau_slip = 0; ///< 1 / tau_s [1/s]
  double Estar = 0, Rstar = 0, mstar = 0, zeta = 0;  ///< as HertzLaw (zeta: inertial mode only)
  double kn_lin = 0, kt_lin = 0;  ///< linear variant: k_n, k_t [N/m] (0 = Hertz–Mindlin), header comment
};

inline double effectiveShearModulus(double E1, double nu1, double E2, double nu2) {
  const double G1 = E1 / (2 * (1 + nu1)), G2 = E2 / (2 * (1 + nu2));
  return 1.0 / ((2 - nu1) / G1 + (2 - nu2) / G2);
}

template <class S>
using V2 = Eigen::Matrix<S, 2, 1>;

/// Regularisation overlap delta_0 of k_t [m].
inline double mindlinDelta0(const MindlinLaw& law) { return (law.kn_lin > 0 ? 1e-4 : 1e-8) * law.Rstar; }

/// Tangential stiffness k_t(delta) [N/m] (0 for delta <= 0).
template <class S>
S mindlinStiffness(const MindlinLaw& law, const S& delta) {
  using std::sqrt;
  using std::pow;
  if (val(delta) <= 0) return S(0.0);
  if (law.kn_lin > 0) {  // linear variant: kt delta^2 / (delta + delta_0)^2
    const S q = delta / (delta + mindlinDelta0(law));
    return law.kt_lin * q * q;
  }
  return 8 * law.Gstar * std::sqrt(law.Rstar) * pow(delta, 1.25) / pow(delta + mindlinDelta0(law), 0.75);
}

/// dk_t/ddelta [N/m^2].
template <class S>
S mindlinStiffnessSlope(const MindlinLaw& law, const S& delta) {
  using std::sqrt;
  using std::pow;
  if (val(delta) <= 0) return S(0.0);
  if (law.kn_lin > 0) {  // d/ddelta of kt delta^2 / (delta + delta_0)^2 = 2 kt delta delta_0 / (delta + delta_0)^3
    const S q = delta + mindlinDelta0(law);
    return 2 * law.kt_lin * delta * mindlinDelta0(law) / (q * q * q);
  }
  const S q = delta + mindlinDelta0(law);
  return 8 * law.Gstar * std::sqrt(law.Rstar) * pow(delta, 0.25) * (0.5 * delta + 1.25 * mindlinDelta0(law)) /
         pow(q, 1.75);
}

/// Slip criterion in displacement units: x = (psi k_t |e| - mu F_n) / (psi k_t), with the normal force
/// F_n = F_el + 1/2 psi k_t' |e|^2 (elastic Hertz force plus the normal push of the tangential energy, so that a
/// sliding contact carries exactly mu times the normal force it exerts); x <= 0 sticks. Also returns the cone
/// radius c = mu F_el / (psi k_t) [m] (hysteresis scale of the stick/slip roots). Out of contact (or psi = 0):
/// x = |e|, c = 0 (w follows u).
template <class S>
std::pair<S, S> mindlinSlipExcess(const MindlinLaw& law, const S& delta, const S& psi, const V2<S>& e) {
  using std::sqrt;
  const S en = sqrt(e.squaredNorm() + 1e-300);
  if (val(delta) <= 0 || val(psi) <= 0) return {en, S(0.0)};
  const S k = psi * mindlinStiffness(law, delta);
  const S Fel = law.kn_lin > 0 ? S(law.kn_lin * delta) : S((4.0 / 3.0) * law.Estar * std::sqrt(law.Rstar) * delta * sqrt(delta));
  const S Fn = Fel + 0.5 * psi * mindlinStiffnessSlope(law, delta) * e.squaredNorm();
  return {en - law.mu * Fn / k, law.mu * Fel / k};
}

/// Smoothing width of the slip law's onset [m]: a = kSlipOnsetWidth c (c the cone radius).
inline constexpr double kSlipOnsetWidth = 1e-2;

/// Slip part: dw/dt = s(x) e / (|e| tau_s), with the excess x and cone radius c of mindlinSlipExcess and the C^1
/// ramp s(x) = 0 (x <= 0), x^2 / (2a) (0 < x < a), x - a/2 (x >= a), a = kSlipOnsetWidth c.
template <class S>
V2<S> mindlinSlipRate(const MindlinLaw& law, const V2<S>& e, const S& excess, const S& cone) {
  using std::sqrt;
  if (!(val(excess) > 0)) return V2<S>(S(0.0), S(0.0));
  const S a = kSlipOnsetWidth * cone;
  const S s = val(excess) < val(a) ? S(excess * excess / (2 * a)) : S(excess - 0.5 * a);
  return e * (s / sqrt(e.squaredNorm() + 1e-300) * law.inv_tau_slip);  // out of contact (c = 0): e / tau_s
}

/// Tangential kinematics of one contact: the measures u (offsets subtracted) and B = du/dq.
template <class S, int Q>
struct TangentialKinematics {
  V2<S> u;
  Eigen::Matrix<S, 2, Q> B;
};

/// Body-fixed tangent vectors and offsets of one contact (world vectors at the last rebase).
struct TangentialReference {
  Eigen::Vector3d ct_i = Eigen::Vector3d::UnitX(), cs_i = Eigen::Vector3d::UnitY();
  Eigen::Vector3d ct_j = Eigen::Vector3d::UnitX(), cs_j = Eigen::Vector3d::UnitY();
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d ar = Eigen::Vector2d::Zero();  ///< offsets of the rolling measure (rolling_resistance.hpp)
};

/// Sphere–sphere measure (q = (x_i, theta_i, x_j, theta_j)).
template <class S>
TangentialKinematics<S, 12> pairTangential(const TangentialReference& ref, double ri, double rj, const V3<S>& xi,
                                           const V3<S>& gi, const V3<S>& xj, const V3<S>& gj) {
  const double alpha = ri / (ri + rj), beta = 1 - alpha;
  const V3<S> ti = rotateByGibbs<S>(gi, lift<S>(ref.ct_i)), si = rotateByGibbs<S>(gi, lift<S>(ref.cs_i));
  const V3<S> tj = rotateByGibbs<S>(gj, lift<S>(ref.ct_j)), sj = rotateByGibbs<S>(gj, lift<S>(ref.cs_j));
  const V3<S> d = xj - xi;
  const V3<S> tb = alpha * ti + beta * tj, sb = alpha * si + beta * sj;
  TangentialKinematics<S, 12> k;
  k.u << d.dot(tb) - ref.a[0], d.dot(sb) - ref.a[1];
  const V3<S> rows[2][4] = {{-tb, alpha * ti.cross(d), tb, beta * tj.cross(d)},
                            {-sb, alpha * si.cross(d), sb, beta * sj.cross(d)}};
  for (int r = 0; r < 2; ++r)
    for (int b = 0; b < 4; ++b) k.B.template block<1, 3>(r, 3 * b) = rows[r][b].transpose();
  return k;
}

/// Sphere–wall measure (q = (x, theta)); nz = +1 for the pin face, -1 for the plate.
template <class S>
TangentialKinematics<S, 6> wallTangential(const TangentialReference& ref, double r, double nz, const V3<S>& x,
                                          const V3<S>& g) {
  const V3<S> t = rotateByGibbs<S>(g, lift<S>(ref.ct_i)), s = rotateByGibbs<S>(g, lift<S>(ref.cs_i));
  const V3<S> nw(S(0.0), S(0.0), S(nz));
  TangentialKinematics<S, 6> k;
  k.u << x.x() + r * nz * t.z() - ref.a[0], x.y() + r * nz * s.z() - ref.a[1];
  k.B.setZero();
  k.B(0, 0) = S(1.0);
  k.B(1, 1) = S(1.0);
  k.B.template block<1, 3>(0, 3) = (r * t.cross(nw)).transpose();
  k.B.template block<1, 3>(1, 3) = (r * s.cross(nw)).transpose();
  return k;
}

/// Weight psi of a pin contact and dpsi/dx (contact geometry of hertz_contact.hpp: face 1, rim n_z^2, side 0).
/// On the rim n = e / |e| with e = x - (closest rim point); dn_z/dx = (e_z - n_z n) / |e| (the e_phi part of de/dx
/// drops out because e_z - n_z n has none).
template <class S>
std::pair<S, V3<S>> pinFrictionWeight(const ContactGeometry<S>& c, double r) {
  const S nz = c.normal.z();
  if (val(nz) >= 1.0) return {S(1.0), V3<S>(S(0.0), S(0.0), S(0.0))};
  if (val(nz) <= 0.0) return {S(0.0), V3<S>(S(0.0), S(0.0), S(0.0))};
  const S dist = r - c.delta;
  const V3<S> ez(S(0.0), S(0.0), S(1.0));
  return {nz * nz, (ez - c.normal * nz) * (2 * nz / dist)};
}

/// Elastic + damping tangential force f = psi k_t e + c_t de/dt (conjugate to u) [N]; edot = du/dt - dw/dt or
/// nullptr. The dashpot acts on the elastic rate, in series with the slip: a sliding contact (de/dt = 0) carries
/// mu F_n only, a sticking one (dw/dt = 0) is damped by c_t du/dt.
template <class S>
V2<S> mindlinForce(const MindlinLaw& law, const S& delta, const S& psi, const V2<S>& e, const V2<S>* edot) {
  using std::sqrt;
  const S k = psi * mindlinStiffness(law, delta);
  V2<S> f = e * k;
  if (edot && law.zeta > 0 && val(k) > 0) f += *edot * (2 * law.zeta * sqrt(law.mstar * k));
  return f;
}

/// Loads Q = -(B^T f + 1/2 |e|^2 (psi k_t' ddelta/dq + k_t dpsi/dq)) on q.
template <class S, int Q>
Eigen::Matrix<S, Q, 1> mindlinLoads(const MindlinLaw& law, const TangentialKinematics<S, Q>& kin, const V2<S>& f,
                                    const V2<S>& e, const S& delta, const S& psi,
                                    const Eigen::Matrix<S, Q, 1>& ddelta, const Eigen::Matrix<S, Q, 1>& dpsi) {
  const S half = S(0.5) * e.squaredNorm();
  Eigen::Matrix<S, Q, 1> out = -(kin.B.transpose() * f);
  out -= ddelta * (half * psi * mindlinStiffnessSlope(law, delta));
  out -= dpsi * (half * mindlinStiffness(law, delta));
  return out;
}

/// Stored tangential energy 1/2 psi k_t |e|^2 [J].
inline double mindlinEnergy(const MindlinLaw& law, double delta, double psi, const Eigen::Vector2d& e) {
  return 0.5 * psi * mindlinStiffness(law, delta) * e.squaredNorm();
}

}  // namespace ibond
