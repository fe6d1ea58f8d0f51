// Basic geometric types of ibond. All quantities in SI units (m, kg, s, N, Pa).
#pragma once
#include <Eigen/Dense>
#include <vector>

namespace ibond {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// A primary particle as read from particles.csv or made by the generator.
struct Particle {
  long id = 0;        ///< user id (particles.csv `id`)
  Vec3 x{0, 0, 0};    ///< centre [m]
  double radius = 0;  ///< radius [m]
};

/// A solid bond as read from bonds.csv or made by the gap rule.
struct BondSpec {
  int i = 0;          ///< index (not id) of the first particle in the particle vector
  int j = 0;          ///< index of the second particle
  double radius = 0;  ///< bond (cylinder) radius R_b [m]
};

/// Primary particles and their bonds at t = 0 (stress-free reference configuration).
struct Agglomerate {
  std::vector<Particle> particles;
  std::vector<BondSpec> bonds;
};

}  // namespace ibond
