// Exact Euclidean distance transform (Felzenszwalb-Huttenlocher, separable) and the signed distance field.
#include "geometry/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ibond {
namespace {

constexpr double kFar = 1e20;

/// 1D squared distance transform of f (lower envelope of parabolas), in place, n values with stride.
void transform1d(double* f, int n, long stride, std::vector<double>& buf, std::vector<int>& v, std::vector<double>& z) {
  buf.resize(n);
  v.resize(n);
  z.resize(n + 1);
  for (int q = 0; q < n; ++q) buf[q] = f[q * stride];
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  const auto cut = [&](int q, int p) { return ((buf[q] + double(q) * q) - (buf[p] + double(p) * p)) / (2.0 * (q - p)); };
  for (int q = 1; q < n; ++q) {
    double s = cut(q, v[k]);
    while (s <= z[k]) s = cut(q, v[--k]);  // z[0] = -inf ends the loop
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double d = q - v[k];
    f[q * stride] = d * d + buf[v[k]];
  }
}

}  // namespace

std::vector<double> squaredDistanceTransform(const std::vector<std::uint8_t>& feature, const std::array<int, 3>& n) {
  std::vector<double> f(feature.size());
  for (size_t k = 0; k < f.size(); ++k) f[k] = feature[k] ? 0.0 : kFar;
  std::vector<double> buf, z;
  std::vector<int> v;
  const long sx = 1, sy = n[0], sz = static_cast<long>(n[0]) * n[1];
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j) transform1d(&f[k * sz + j * sy], n[0], sx, buf, v, z);
  for (int k = 0; k < n[2]; ++k)
    for (int i = 0; i < n[0]; ++i) transform1d(&f[k * sz + i], n[1], sy, buf, v, z);
  for (int j = 0; j < n[1]; ++j)
    for (int i = 0; i < n[0]; ++i) transform1d(&f[j * sy + i], n[2], sz, buf, v, z);
  return f;
}

SignedDistanceField::SignedDistanceField(const Shape& shape, double h) {
  const Box b = shape.boundingBox();
  g_.h = h;
  g_.origin = b.lo - Vec3::Constant(2 * h);
  for (int d = 0; d < 3; ++d) g_.n[d] = static_cast<int>(std::ceil(b.size()[d] / h)) + 5;
  in_ = shape.insideOnGrid(g_);
  std::vector<std::uint8_t> out(in_.size());
  for (size_t k = 0; k < in_.size(); ++k) out[k] = !in_[k];
  const std::vector<double> to_out = squaredDistanceTransform(out, g_.n);
  const std::vector<double> to_in = squaredDistanceTransform(in_, g_.n);
  d_.resize(in_.size());
  max_value_ = -1e300;
  for (size_t k = 0; k < d_.size(); ++k) {
    d_[k] = in_[k] ? h * (std::sqrt(to_out[k]) - 0.5) : -h * (std::sqrt(std::min(to_in[k], 1e12)) - 0.5);
    if (d_[k] > max_value_) {
      max_value_ = d_[k];
      const long i = k % g_.n[0], j = (k / g_.n[0]) % g_.n[1], kk = k / (static_cast<long>(g_.n[0]) * g_.n[1]);
      deepest_ = g_.point(i, j, kk);
    }
  }
}

double SignedDistanceField::value(const Vec3& p) const {
  Vec3 u = (p - g_.origin) / g_.h;
  const Vec3 top(g_.n[0] - 1, g_.n[1] - 1, g_.n[2] - 1);
  const Vec3 uc = u.cwiseMax(Vec3::Zero()).cwiseMin(top);
  const double beyond = g_.h * (u - uc).norm();
  int i0[3];
  double t[3];
  for (int d = 0; d < 3; ++d) {
    i0[d] = std::min(static_cast<int>(uc[d]), g_.n[d] - 2);
    t[d] = uc[d] - i0[d];
  }
  double v = 0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const double w = (dx ? t[0] : 1 - t[0]) * (dy ? t[1] : 1 - t[1]) * (dz ? t[2] : 1 - t[2]);
    v += w * d_[g_.index(i0[0] + dx, i0[1] + dy, i0[2] + dz)];
  }
  return v - beyond;
}

Vec3 SignedDistanceField::gradient(const Vec3& p) const {
  const double s = 0.5 * g_.h;
  Vec3 grad;
  for (int d = 0; d < 3; ++d) {
    Vec3 e = Vec3::Zero();
    e[d] = s;
    grad[d] = (value(p + e) - value(p - e)) / (2 * s);
  }
  return grad;
}

}  // namespace ibond
