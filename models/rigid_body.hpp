// Kinematics and Euler's equations of a rigid multi-sphere body (clump) with orientation R = R(g) R_ref
// (rotation.hpp; g the Gibbs vector since the last rebase).
//   member centre      x_m = x + R(g) c_m,  c_m = R_ref s_m (body-frame offset s_m from the centroid, rotated to the
//                      world at the last rebase);  its velocity v_m = v + omega x R(g) c_m
//   torque of a force  F applied on the line through x_m (frictionless sphere contacts): T = (x_m - x) x F
//   world inertia      I_w = R(g) I_ref R(g)^T,  I_ref = R_ref I_body R_ref^T;  I_w^-1 = R(g) I_ref^-1 R(g)^T
//   Euler              domega/dt = I_w^-1 (T - omega x I_w omega)       (world-frame angular velocity omega)
// R(g)^T v = R(-g) v. Templates on the scalar type (AD gives the exact Jacobian; tests/unit/test_rigid_body.cpp).
#pragma once
#include "models/rotation.hpp"

namespace ibond {

/// Offset R(g) c of a member from the body's centroid (world frame).
template <class S>
V3<S> memberArm(const V3<S>& g, const Eigen::Vector3d& c) {
  return rotateByGibbs<S>(g, c.cast<S>().eval());
}

/// I_w(g) a = R(g) I_ref R(g)^T a, for a symmetric matrix M_ref (the inertia or its inverse at the last rebase).
template <class S>
V3<S> rotatedTensorTimes(const Eigen::Matrix3d& M_ref, const V3<S>& g, const V3<S>& a) {
  const V3<S> gm = -g;
  const V3<S> body = M_ref.cast<S>() * rotateByGibbs<S>(gm, a);
  return rotateByGibbs<S>(g, body);
}

/// Euler's equations: domega/dt = I_w^-1 (T - omega x I_w omega).
template <class S>
V3<S> eulerAngularAcceleration(const Eigen::Matrix3d& I_ref, const Eigen::Matrix3d& I_ref_inv, const V3<S>& g,
                               const V3<S>& omega, const V3<S>& T) {
  const V3<S> L = rotatedTensorTimes<S>(I_ref, g, omega);
  const V3<S> net = T - omega.cross(L);
  return rotatedTensorTimes<S>(I_ref_inv, g, net);
}

/// Rotational kinetic energy 1/2 omega . I_w omega [J].
inline double rotationalKineticEnergy(const Eigen::Matrix3d& I_ref, const Eigen::Vector3d& g,
                                      const Eigen::Vector3d& omega) {
  return 0.5 * omega.dot(rotatedTensorTimes<double>(I_ref, g, omega));
}

/// World angular velocity from the Gibbs rate: omega = 2 (I + [g]x) dg/dt / (1 + g.g)  (the inverse of W(g)/2).
inline Eigen::Vector3d angularVelocityFromGibbsRate(const Eigen::Vector3d& g, const Eigen::Vector3d& gdot) {
  return 2.0 * (gdot + g.cross(gdot)) / (1.0 + g.squaredNorm());
}

}  // namespace ibond
