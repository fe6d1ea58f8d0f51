// Placement of an agglomerate on the pin: given transform, resting orientation, first pin contact (placement.hpp).
#include "core/placement.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace ibond {
namespace {

Vec3 direction(double theta, double phi) {
  return Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
}

double width(const Agglomerate& a, const Vec3& n) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Particle& p : a.particles) {
    const double s = n.dot(p.x);
    lo = std::min(lo, s - p.radius);
    hi = std::max(hi, s + p.radius);
  }
  return hi - lo;
}

double widthObjective(unsigned, const double* x, double*, void* data) {
  return width(*static_cast<const Agglomerate*>(data), direction(x[0], x[1]));
}

/// Particles whose bottom along -n lies within `band` of the lowest one.
int supportCount(const Agglomerate& a, const Vec3& down, double band) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Particle& p : a.particles) lowest = std::min(lowest, -down.dot(p.x) - p.radius);
  int k = 0;
  for (const Particle& p : a.particles) k += -down.dot(p.x) - p.radius <= lowest + band;
  return k;
}

/// Direction of the smallest width: best of 2 000 Fibonacci directions on the upper half sphere, refined by
/// Nelder–Mead in (theta, phi).
Vec3 thinnestDirection(const Agglomerate& a) {
  const int m = 2000;
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  double best = std::numeric_limits<double>::infinity();
  double x[2] = {0, 0};
  for (int k = 0; k < m; ++k) {
    const double z = 1 - (k + 0.5) / m;  // upper half: n and -n have the same width
    const double theta = std::acos(z), phi = std::fmod(golden * k, 2 * std::numbers::pi);
    const double w = width(a, direction(theta, phi));
    if (w < best) best = w, x[0] = theta, x[1] = phi;
  }
  nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, 2);
  if (opt) {
    nlopt_set_min_objective(opt, widthObjective, const_cast<Agglomerate*>(&a));
    const double step[2] = {0.05, 0.05};
    nlopt_set_initial_step(opt, step);
    nlopt_set_xtol_abs1(opt, 1e-9);
    nlopt_set_maxeval(opt, 2000);
    double f = best, y[2] = {x[0], x[1]};
    if (nlopt_optimize(opt, y, &f) > 0 && f < best) x[0] = y[0], x[1] = y[1];
    nlopt_destroy(opt);
  }
  return direction(x[0], x[1]);
}

double zHeight(const Agglomerate& a) { return width(a, Vec3(0, 0, 1)); }

}  // namespace

Mat3 axisAngleRotation(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

PlacementRecord applyPlacement(Agglomerate& a, const PlacementInput& p, double pin_x_m, double pin_y_m) {
  PlacementRecord rec;
  auto transform = [&](const Mat3& R, const Vec3& t) {
    for (Particle& q : a.particles) q.x = R * q.x + t;
    rec.rotation = R * rec.rotation;
    rec.translation_m = R * rec.translation_m + t;
  };
  transform(p.rotation_axis ? axisAngleRotation(*p.rotation_axis, p.rotation_angle_rad) : Mat3::Identity(),
            p.translation_m.value_or(Vec3(0, 0, 0)));
  rec.height_before_m = zHeight(a);
  if (p.rest_on_pin && !a.particles.empty()) {
    const Vec3 n = thinnestDirection(a);
    double rmean = 0;
    for (const Particle& q : a.particles) rmean += q.radius / a.particles.size();
    const int up = supportCount(a, n, 0.25 * rmean), dn = supportCount(a, -n, 0.25 * rmean);
    const Vec3 down = up > dn ? n : -n;  // the flatter side goes down (ties: -n)
    rec.support_particles = std::max(up, dn);
    // rotate `down` onto -z
    transform(Eigen::Quaterniond::FromTwoVectors(down, Vec3(0, 0, -1)).toRotationMatrix(), Vec3(0, 0, 0));
    Vec3 c(0, 0, 0);
    double v = 0;
    for (const Particle& q : a.particles) {
      const double w = q.radius * q.radius * q.radius;
      c += w * q.x;
      v += w;
    }
    c /= v;
    transform(Mat3::Identity(), Vec3(pin_x_m - c.x(), pin_y_m - c.y(), 0));
  }
  if (p.offset_x_m != 0) transform(Mat3::Identity(), Vec3(p.offset_x_m, 0, 0));
  rec.height_after_m = zHeight(a);
  return rec;
}

double pinFirstContactZ(const Agglomerate& a, double pin_x_m, double pin_y_m, double pin_radius_m) {
  double touch = std::numeric_limits<double>::infinity(), bottom = touch;
  for (const Particle& p : a.particles) {
    bottom = std::min(bottom, p.x.z() - p.radius);
    const double rho = std::hypot(p.x.x() - pin_x_m, p.x.y() - pin_y_m), e = rho - pin_radius_m;
    if (e <= 0)
      touch = std::min(touch, p.x.z() - p.radius);
    else if (e < p.radius)
      touch = std::min(touch, p.x.z() - std::sqrt(p.radius * p.radius - e * e));
  }
  return std::isfinite(touch) ? touch : bottom;
}

}  // namespace ibond
