// Rolling resistance of the Hertz–Mindlin contact (option rolling_friction_coefficient mu_r > 0 of "hertz_mindlin"):
// the elastic–plastic spring–dashpot model, type C ("EPSD") of Ai, Chen, Rotter & Ooi (2011), Powder Technology
// 206, 269–282, written in total (objective) form like the tangential spring of hertz_mindlin_contact.hpp.
//
// Ai et al. type C: rolling stiffness k_r, spring moment increment dM^k = -k_r dtheta_r with |M^k| <= M^m =
// mu_r R_r F_n (the fully mobilised moment), viscous moment M^d = -C_r omega_r while the spring is not at its limit
// (their f = 0 choice: no damping at full mobilisation), C_r = eta_r 2 sqrt(I_r k_r),
// I_r = (1 / (I_i + m_i r_i^2) + 1 / (I_j + m_j r_j^2))^-1 (walls: I + m r^2), rolling radius R_r = R*.
// Here: k_r = k_t R*^2 with k_t the Mindlin stiffness of hertz_mindlin_contact.hpp (so k_r follows the overlap and
// vanishes at the contact onset), eta_r = zeta (the contact's damping ratio, inertial mode only).
//
// Rolling measure (length, = R* times the relative rolling rotation; body-fixed t_k, s_k of TangentialReference,
// n = (x_j - x_i) / |x_j - x_i|):
//   pair:  u_r = R* (n . (t_j - t_i), n . (s_j - s_i)) - a_r
//   wall:  u_r = R* (n_w . t_p, n_w . s_p) - a_r        (n_w = +e_z pin face, -e_z plate; R* = r)
// To first order du_r = R* ((dtheta_i - dtheta_j) . s, -(dtheta_i - dtheta_j) . t): the tangential components of
// the relative rotation (the twist about n and common rotations do not enter; rigid rotations of the pair leave
// u_r unchanged: objective). B_r = du_r/dq (q as in hertz_mindlin_contact.hpp, theta virtual world rotations;
// d(n . t)/dtheta = t x n, dn/dd = (I - n n^T) / |d|):
//   pair row 1: R* [-(P dt / L)^T, -(t_i x n)^T, (P dt / L)^T, (t_j x n)^T],  dt = t_j - t_i, P = I - n n^T
//   wall row 1: R* [0, (t_p x n_w)^T]                                         (row 2 with s)
// With theta_e = e_r / R*, e_r = u_r - w_r (w_r: plastic rolling, a state like the slip w):
//   M_r = k_r theta_e = R* (psi k_t e_r),  U_r = 1/2 k_r theta_e^2 = 1/2 psi k_t |e_r|^2,
//   |M_r| <= mu_r R* F_n  <=>  psi k_t |e_r| <= mu_r F_n,
//   C_r omega_r = R* c_r de_r/dt with c_r = C_r / R*^2 = 2 zeta sqrt(m_r psi k_t), m_r = I_r / R*^2.
// So the rolling spring is the tangential law of hertz_mindlin_contact.hpp with u -> u_r, mu -> mu_r and
// m* -> m_r: the same regularised rate-independent plastic flow dw_r/dt = s(x_r) e_r / (|e_r| tau_s) (slip time
// tau_s, C^1 onset ramp), the same loads Q = -(B_r^T f_r + 1/2 |e_r|^2 (psi k_t' ddelta/dq + k_t dpsi/dq)), the
// same root functions (hold <-> roll, system_friction.cpp). F_n in the limit is F_el + 1/2 psi k_t' |e_r|^2 (the
// elastic Hertz force plus the normal push of the rolling spring's own energy). Dissipation: plastic rolling
// psi k_t e_r . dw_r/dt (booked with the slip power), dashpot c_r de_r/dt . du_r/dt (with the dashpots).
// Analytic consequences (tests/verification/test_rolling_resistance.cpp): a sphere on a wall under F_n and an
// applied torque T < mu_r R* F_n holds at the rolling angle T / k_r; above, the moment stays at mu_r R* F_n and a
// sphere rolling without slip accelerates by (I + m r^2) domega/dt = T - mu_r r F_n; with T = 0 it decelerates at
// dv/dt = -mu_r r^2 F_n / (I + m r^2) (= -5/7 mu_r F_n / m for a solid sphere).
#pragma once
#include "models/hertz_mindlin_contact.hpp"

namespace ibond {

/// Law of the rolling spring: the Mindlin law with mu = mu_r and m* = I_r / R*^2 (header).
inline MindlinLaw rollingLaw(const MindlinLaw& tangential, double mu_r, double I_r) {
  MindlinLaw m = tangential;
  m.mu = mu_r;
  m.mstar = I_r / (tangential.Rstar * tangential.Rstar);
  return m;
}

/// Equivalent rolling inertia I_r of Ai et al. (2011) for spheres i, j [kg m^2]; a wall: pass mj = 0.
inline double rollingInertia(double Ii, double mi, double ri, double Ij, double mj, double rj) {
  const double a = Ii + mi * ri * ri;
  if (mj <= 0) return a;
  const double b = Ij + mj * rj * rj;
  return a * b / (a + b);
}

/// Sphere–sphere rolling measure (q = (x_i, theta_i, x_j, theta_j)); offsets ref.ar.
template <class S>
TangentialKinematics<S, 12> pairRolling(const TangentialReference& ref, double Rstar,
                                        const V3<S>& xi, const V3<S>& gi, const V3<S>& xj, const V3<S>& gj) {
  const V3<S> ti = rotateByGibbs<S>(gi, lift<S>(ref.ct_i)), si = rotateByGibbs<S>(gi, lift<S>(ref.cs_i));
  const V3<S> tj = rotateByGibbs<S>(gj, lift<S>(ref.ct_j)), sj = rotateByGibbs<S>(gj, lift<S>(ref.cs_j));
  const V3<S> d = xj - xi;
  const S L = d.norm();
  const V3<S> n = d / L;
  const V3<S> dt = tj - ti, ds = sj - si;
  TangentialKinematics<S, 12> k;
  k.u << Rstar * n.dot(dt) - ref.ar[0], Rstar * n.dot(ds) - ref.ar[1];
  const V3<S> pt = (dt - n * n.dot(dt)) / L, ps = (ds - n * n.dot(ds)) / L;
  const V3<S> rows[2][4] = {{-pt, -ti.cross(n), pt, tj.cross(n)}, {-ps, -si.cross(n), ps, sj.cross(n)}};
  for (int r = 0; r < 2; ++r)
    for (int b = 0; b < 4; ++b) k.B.template block<1, 3>(r, 3 * b) = (Rstar * rows[r][b]).transpose();
  return k;
}

/// Sphere–wall rolling measure (q = (x, theta)); nz = +1 for the pin face, -1 for the plate; Rstar = r.
template <class S>
TangentialKinematics<S, 6> wallRolling(const TangentialReference& ref, double Rstar, double nz, const V3<S>& g) {
  const V3<S> t = rotateByGibbs<S>(g, lift<S>(ref.ct_i)), s = rotateByGibbs<S>(g, lift<S>(ref.cs_i));
  const V3<S> nw(S(0.0), S(0.0), S(nz));
  TangentialKinematics<S, 6> k;
  k.u << Rstar * nz * t.z() - ref.ar[0], Rstar * nz * s.z() - ref.ar[1];
  k.B.setZero();
  k.B.template block<1, 3>(0, 3) = (Rstar * t.cross(nw)).transpose();
  k.B.template block<1, 3>(1, 3) = (Rstar * s.cross(nw)).transpose();
  return k;
}

}  // namespace ibond
