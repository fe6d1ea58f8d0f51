// Forward-mode automatic differentiation for the Jacobian blocks of the force laws.
// The force laws are templates on the scalar type: with double they give forces (RHS), with
// AD<N> (Eigen's AutoDiffScalar with a fixed-size derivative vector, no heap allocation) they give forces
// and their exact first derivatives with respect to N seeded state components.
#pragma once
#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

namespace ibond {

template <int N>
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

template <class S>
using V3 = Eigen::Matrix<S, 3, 1>;

/// Value of a double or an AD scalar.
inline double val(double x) { return x; }
template <class D>
double val(const Eigen::AutoDiffScalar<D>& x) { return x.value(); }

/// Seeds an AD vector: component k of the result carries derivative direction offset + k.
template <int N>
V3<AD<N>> seed(const Eigen::Vector3d& v, int offset) {
  V3<AD<N>> r;
  for (int k = 0; k < 3; ++k) r[k] = AD<N>(v[k], N, offset + k);
  return r;
}

/// Lifts a constant double vector to the scalar type S (zero derivatives).
template <class S>
V3<S> lift(const Eigen::Vector3d& v) {
  return V3<S>(S(v[0]), S(v[1]), S(v[2]));
}

}  // namespace ibond
