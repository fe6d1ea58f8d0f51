// Particle orientation as a Gibbs (Rodrigues) vector g relative to a stored reference rotation R_ref:
//   R_body = R(g) R_ref,   R(g) = I + 2/(1 + g.g) ([g]x + [g]x^2)       (rotation by 2 atan|g| about g/|g|)
// R(g) is rational in g (no singularity at g = 0, smooth for every rotation below 180 deg). The solver
// "rebases" (R_ref <- R(g) R_ref, g <- 0) at every re-initialisation and when |g| reaches 1 (90 deg), so any
// large rotation stays representable.
// Kinematics with the world-frame angular velocity w (from dq/dt = 1/2 [0,w] (x) q with q ~ (1, g)):
//   dg/dt = 1/2 W(g) w,   W(g) = I - [g]x + g g^T.
#pragma once
#include "models/autodiff.hpp"

namespace ibond {

/// R(g) applied to a vector c, for any scalar type. Always inlined: the load passes call it 4 times per bond and
/// friction contact, and out of line (GCC's choice at -O3) it took 28 % of an explicit run (perf, peer n1000_short).
template <class S>
[[gnu::always_inline]] inline V3<S> rotateByGibbs(const V3<S>& g, const V3<S>& c) {
  const S k = S(2) / (S(1) + g.dot(g));
  const V3<S> gc = g.cross(c);
  return c + k * (gc + g.cross(gc));
}

/// W(g) = I - [g]x + g g^T.
inline Eigen::Matrix3d gibbsRateMatrix(const Eigen::Vector3d& g) {
  Eigen::Matrix3d W = Eigen::Matrix3d::Identity() + g * g.transpose();
  W(0, 1) += g.z(); W(0, 2) -= g.y();
  W(1, 0) -= g.z(); W(1, 2) += g.x();
  W(2, 0) += g.y(); W(2, 1) -= g.x();
  return W;
}

/// d(W(g) a)/dg for a fixed vector a:  [a]x + (g.a) I + g a^T.
inline Eigen::Matrix3d gibbsRateDerivative(const Eigen::Vector3d& g, const Eigen::Vector3d& a) {
  Eigen::Matrix3d D = g.dot(a) * Eigen::Matrix3d::Identity() + g * a.transpose();
  D(0, 1) -= a.z(); D(0, 2) += a.y();
  D(1, 0) += a.z(); D(1, 2) -= a.x();
  D(2, 0) -= a.y(); D(2, 1) += a.x();
  return D;
}

/// The rotation matrix R(g).
inline Eigen::Matrix3d gibbsRotation(const Eigen::Vector3d& g) {
  Eigen::Matrix3d R;
  for (int k = 0; k < 3; ++k) R.col(k) = rotateByGibbs<double>(g, Eigen::Vector3d::Unit(k));
  return R;
}

}  // namespace ibond
