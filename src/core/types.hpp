// Basic geometric types of ibond. All quantities in SI units (m, kg, s, N, Pa).
#pragma once
#include <Eigen/Dense>
#include <optional>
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

/// Per-bond stiffnesses and strengths of bonds.csv (columns kn_N_per_m, ks_N_per_m, kr_Nm_per_rad,
/// ktw_Nm_per_rad, normal_strength_N, shear_strength_N; Yade's CohFrictPhys values, used by the yade_cohfrict model).
struct BondValues {
  double kn_N_per_m = 0, ks_N_per_m = 0, kr_Nm_per_rad = 0, ktw_Nm_per_rad = 0;
  double normal_strength_N = 0, shear_strength_N = 0;
};

/// A solid bond as read from bonds.csv or made by the gap rule.
struct BondSpec {
  int i = 0;          ///< index (not id) of the first particle in the particle vector
  int j = 0;          ///< index of the second particle
  double radius = 0;  ///< bond (cylinder) radius R_b [m]
  std::optional<BondValues> values = std::nullopt;  ///< from bonds.csv when it has all six value columns
};

/// A rigid multi-sphere body (core/clump.hpp): member spheres at t = 0 (world frame) and the mass properties of
/// their union per unit density.
struct Clump {
  std::vector<Vec3> centres;      ///< member centres at t = 0 [m]
  std::vector<double> radii;      ///< member radii [m]
  double volume_m3 = 0;           ///< volume of the union [m^3]
  Vec3 centroid{0, 0, 0};         ///< centroid of the union at t = 0 [m]
  Mat3 second_moment_m5 = Mat3::Zero();  ///< J = integral of (|r|^2 I - r r^T) dV about the centroid [m^5]; I = rho J
};

/// Primary particles and their bonds at t = 0 (stress-free reference configuration).
/// With clumps (the multisphere representation), particles[k] is clump k's body: id, x = its centroid, radius =
/// its bounding radius (outputs only); there are no bonds.
struct Agglomerate {
  std::vector<Particle> particles;
  std::vector<BondSpec> bonds;
  std::vector<Clump> clumps;  ///< empty: every particle is a plain sphere
};

}  // namespace ibond
