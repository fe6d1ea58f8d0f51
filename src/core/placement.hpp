// Placement of an agglomerate on the loading pin ([agglomerate.placement] of a case file), before the settling
// under the plate preload (solver/settle.hpp), in SI units:
//   given (CT registration): x' = R(axis, angle) x + t, R by Rodrigues' formula (rotation about the origin of the
//     particle file's coordinates, right-handed, angle in rad), t the translation [m];
//   rest_on_pin (found): after the given transform, the agglomerate is turned so that its smallest width
//     w(n) = max_i (n.x_i + r_i) - min_i (n.x_i - r_i) lies along z (the orientation of least height: under a
//     plate that presses it onto the pin, a rigid body turns towards it, as its potential is preload x height),
//     the flatter of the two sides down (more particles within a quarter of the mean radius of the lowest
//     plane), and moved horizontally so that its centroid (particle-volume weighted) lies on the pin axis. The
//     direction is found on 2 000 Fibonacci directions and refined by Nelder–Mead (NLopt LN_NELDERMEAD) in the
//     two polar angles. The settling then finds the equilibrium between pin (face and rim) and plate;
//   offset_x_m (a misplacement, e.g. the `placement` effect): last, the agglomerate is translated by
//     (offset_x_m, 0, 0); after rest_on_pin its centroid then lies offset_x_m off the pin axis.
// pinFirstContactZ is the pin face height at which the pin, raised from below, first touches a particle: a
// particle over the face (rho <= R_pin) touches at z - r, one beyond the rim (R_pin < rho < R_pin + r) at
// z - sqrt(r^2 - (rho - R_pin)^2) (on the rim), one farther out never.
#pragma once
#include <optional>

#include "core/types.hpp"

namespace ibond {

struct PlacementInput {
  std::optional<Vec3> rotation_axis;  ///< unit-free, normalised here; absent: no rotation
  double rotation_angle_rad = 0;
  std::optional<Vec3> translation_m;
  bool rest_on_pin = false;
  double offset_x_m = 0;  ///< final translation along +x [m] (header)
};

/// What applyPlacement did, for placement.json.
struct PlacementRecord {
  Mat3 rotation = Mat3::Identity();  ///< total rotation applied (given, then the resting one)
  Vec3 translation_m{0, 0, 0};       ///< total translation: x' = rotation x + translation
  double height_before_m = 0, height_after_m = 0;  ///< z extent after the given transform / at the end
  int support_particles = 0;  ///< rest_on_pin: particles within a quarter mean radius of the lowest plane
};

/// Rotation matrix of `angle` about `axis` (any non-zero length).
Mat3 axisAngleRotation(const Vec3& axis, double angle);

/// Applies the placement to the particle positions (bonds unchanged). pin_x, pin_y: the pin axis [m].
PlacementRecord applyPlacement(Agglomerate& a, const PlacementInput& p, double pin_x_m, double pin_y_m);

/// The pin face height of first contact (header); the lowest particle bottom when no particle is over the pin.
double pinFirstContactZ(const Agglomerate& a, double pin_x_m, double pin_y_m, double pin_radius_m);

}  // namespace ibond
