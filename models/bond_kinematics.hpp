// Objective, path-independent deformation measures of a solid bond (total form, cf. LAMMPS bpm/rotational)
// and their virtual-work matrix B = du/dq.
//
// Each particle carries two body-fixed unit vectors of the bond, stored as world vectors c_n, c_t at the last
// rebase (see rotation.hpp); currently n_k = R(g_k) c_n,k, t_k = R(g_k) c_t,k, s_k = n_k x t_k (k = i, j).
// At bond creation n_i = n_j = n0 (the bond axis) and t_i = t_j = t0 (a normal of n0).
// With d = x_j - x_i, L = |d|, n = d / L, tb = (t_i + t_j)/2, sb = (s_i + s_j)/2 the six measures are
//   u_n  = L - L0                                normal stretch [m]
//   u_s1 = n.(a_i t_i + a_j t_j),  u_s2 = n.(a_i s_i + a_j s_j)   shear displacement [m]; with the default arms
//                                                a_i = a_j = L0/2 these are L0 n.tb, L0 n.sb (midpoint of the bond)
//   u_t  = (t_j.s_i - t_i.s_j)/2                  twist = sin(relative rotation about n) [rad]
//   u_b1 = (n_i.s_j - n_j.s_i)/2                  bending about t [rad]
//   u_b2 = (n_j.t_i - n_i.t_j)/2                  bending about s [rad]
// All are dot products of vectors that co-rotate under a rigid motion, so a rigid translation or rotation by any
// angle leaves them unchanged (objectivity). Linearised, they are the Potyondy & Cundall (2004) measures:
// u_s = relative displacement of the two bond halves at the midpoint, (u_t, u_b) = relative rotation.
// The shear arms a_i, a_j (BondReference::arm_i, arm_j; 0 = L0/2) are the lever arms of the particle rotations in
// the shear measure: a rotation dtheta_i moves the shear point by a_i dtheta_i x n, a relative translation dx
// perpendicular to n by (a_i + a_j)/L dx. yade_cohfrict uses a = (r_i, r_j), Yade's ScGeom contact point
// (relative velocity v_j - v_i (r_i + r_j)/L + w_j x (-r_j n) - w_i x (r_i n), Yade's avoidGranularRatcheting form).
// B is the derivative with respect to q = (x_i, theta_i, x_j, theta_j), theta a virtual world-frame rotation
// (delta(R c) = delta_theta x R c). Generalised forces f conjugate to u give particle forces/torques
// Q = -B^T f (virtual work), so the stored energy 1/2 sum K_k (u_k - w_k)^2 is exactly consistent with them.
#pragma once
#include "models/rotation.hpp"

namespace ibond {

/// Reference data of one bond (doubles, constant between rebases).
struct BondReference {
  Eigen::Vector3d cn_i, ct_i, cn_j, ct_j;  ///< body vectors at the last rebase, world frame
  double L0 = 0;                           ///< centre distance at creation [m]
  double arm_i = 0, arm_j = 0;             ///< shear lever arms [m]; 0 = L0/2 (the bond midpoint)
};

template <class S>
struct BondKinematics {
  Eigen::Matrix<S, 6, 1> u;    ///< (u_n, u_s1, u_s2, u_t, u_b1, u_b2)
  Eigen::Matrix<S, 6, 12> B;   ///< du/dq, q = (x_i, theta_i, x_j, theta_j)
};

template <class S>
BondKinematics<S> bondKinematics(const BondReference& ref, const V3<S>& xi, const V3<S>& gi, const V3<S>& xj,
                                 const V3<S>& gj) {
  const V3<S> ni = rotateByGibbs<S>(gi, lift<S>(ref.cn_i)), ti = rotateByGibbs<S>(gi, lift<S>(ref.ct_i));
  const V3<S> nj = rotateByGibbs<S>(gj, lift<S>(ref.cn_j)), tj = rotateByGibbs<S>(gj, lift<S>(ref.ct_j));
  const V3<S> si = ni.cross(ti), sj = nj.cross(tj);
  const V3<S> d = xj - xi;
  const S L = d.norm();
  const V3<S> n = d / L;
  const bool midpoint = !(ref.arm_i > 0) && !(ref.arm_j > 0);  // default arms L0/2 (the original expressions)
  const S L0(ref.L0), ai(midpoint ? 0.5 * ref.L0 : ref.arm_i), aj(midpoint ? 0.5 * ref.L0 : ref.arm_j);
  const V3<S> tb = S(0.5) * (ti + tj), sb = S(0.5) * (si + sj);
  const V3<S> ta = ai * ti + aj * tj, sa = ai * si + aj * sj;  // = L0 tb, L0 sb for the default arms

  BondKinematics<S> k;
  k.u << L - L0, midpoint ? S(L0 * n.dot(tb)) : S(n.dot(ta)), midpoint ? S(L0 * n.dot(sb)) : S(n.dot(sa)),
      S(0.5) * (tj.dot(si) - ti.dot(sj)), S(0.5) * (ni.dot(sj) - nj.dot(si)), S(0.5) * (nj.dot(ti) - ni.dot(tj));

  k.B.setZero();
  auto put = [&k](int row, int block, const V3<S>& v) { k.B.template block<1, 3>(row, 3 * block) = v.transpose(); };
  // normal: delta u_n = n . (dx_j - dx_i)
  put(0, 0, -n);
  put(0, 2, n);
  // shear: delta(n.ta) = (P ta / L).(dx_j - dx_i) + a_k dtheta_k.(t_k x n), P = I - n n^T (ta = L0 tb by default)
  const V3<S> Pt = midpoint ? V3<S>((tb - n * n.dot(tb)) * (L0 / L)) : V3<S>((ta - n * n.dot(ta)) / L);
  const V3<S> Ps = midpoint ? V3<S>((sb - n * n.dot(sb)) * (L0 / L)) : V3<S>((sa - n * n.dot(sa)) / L);
  const S hi = midpoint ? S(0.5) * L0 : ai, hj = midpoint ? S(0.5) * L0 : aj;
  put(1, 0, -Pt); put(1, 2, Pt); put(1, 1, hi * ti.cross(n)); put(1, 3, hj * tj.cross(n));
  put(2, 0, -Ps); put(2, 2, Ps); put(2, 1, hi * si.cross(n)); put(2, 3, hj * sj.cross(n));
  // twist: delta(a.b) with a = R_k c: dtheta_k . (c_rot x other)
  const V3<S> tw = S(0.5) * (tj.cross(si) + ti.cross(sj));
  put(3, 1, -tw); put(3, 3, tw);
  put(4, 1, S(0.5) * (ni.cross(sj) - si.cross(nj))); put(4, 3, S(0.5) * (sj.cross(ni) - nj.cross(si)));
  put(5, 1, S(0.5) * (ti.cross(nj) - ni.cross(tj))); put(5, 3, S(0.5) * (nj.cross(ti) - tj.cross(ni)));
  return k;
}

/// A unit vector normal to n (for the body vector t at bond creation).
inline Eigen::Vector3d anyNormal(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(a).normalized();
}

}  // namespace ibond
