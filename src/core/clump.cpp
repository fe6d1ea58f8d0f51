// Mass properties, validation and envelope fill of multi-sphere clumps (equations in clump.hpp).
#include "core/clump.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/errors.hpp"

namespace ibond {

Clump unionMassProperties(const std::vector<Vec3>& c, const std::vector<double>& r, int n) {
  Clump out;
  out.centres = c;
  out.radii = r;
  Vec3 lo = Vec3::Constant(HUGE_VAL), hi = -lo;
  for (std::size_t m = 0; m < c.size(); ++m)
    lo = lo.cwiseMin(c[m] - Vec3::Constant(r[m])), hi = hi.cwiseMax(c[m] + Vec3::Constant(r[m]));
  const double hx = (hi.x() - lo.x()) / n, hy = (hi.y() - lo.y()) / n, A = hx * hy;
  // moments about the origin: V, S_k = int x_k, P_kl = int x_k x_l
  double V = 0;
  Vec3 S = Vec3::Zero();
  Mat3 P = Mat3::Zero();
  std::vector<std::pair<double, double>> iv;
  for (int i = 0; i < n; ++i) {
    const double x = lo.x() + (i + 0.5) * hx;
    for (int j = 0; j < n; ++j) {
      const double y = lo.y() + (j + 0.5) * hy;
      iv.clear();
      for (std::size_t m = 0; m < c.size(); ++m) {
        const double q = r[m] * r[m] - (x - c[m].x()) * (x - c[m].x()) - (y - c[m].y()) * (y - c[m].y());
        if (q > 0) iv.emplace_back(c[m].z() - std::sqrt(q), c[m].z() + std::sqrt(q));
      }
      if (iv.empty()) continue;
      std::sort(iv.begin(), iv.end());
      double L = 0, Z1 = 0, Z2 = 0, a = iv[0].first, b = iv[0].second;
      auto close = [&] { L += b - a, Z1 += (b * b - a * a) / 2, Z2 += (b * b * b - a * a * a) / 3; };
      for (std::size_t k = 1; k < iv.size(); ++k) {
        if (iv[k].first > b) close(), a = iv[k].first, b = iv[k].second;
        else b = std::max(b, iv[k].second);
      }
      close();
      V += A * L;
      S += A * Vec3(x * L, y * L, Z1);
      P(0, 0) += A * x * x * L, P(1, 1) += A * y * y * L, P(2, 2) += A * Z2;
      P(0, 1) += A * x * y * L, P(0, 2) += A * x * Z1, P(1, 2) += A * y * Z1;
    }
  }
  P(1, 0) = P(0, 1), P(2, 0) = P(0, 2), P(2, 1) = P(1, 2);
  out.volume_m3 = V;
  out.centroid = S / V;
  const Mat3 Pc = P - V * out.centroid * out.centroid.transpose();  // int r r^T about the centroid
  out.second_moment_m5 = Pc.trace() * Mat3::Identity() - Pc;
  return out;
}

void validateClump(const std::vector<Vec3>& c, const std::vector<double>& r, const std::string& where) {
  if (c.empty()) throw InputError(where + ": a clump needs at least one member sphere");
  for (std::size_t m = 0; m < c.size(); ++m) {
    if (!c[m].allFinite()) throw InputError(fmt::format("{}: member {}: centre is not finite", where, m + 1));
    if (!(r[m] > 0) || !std::isfinite(r[m]))
      throw InputError(fmt::format("{}: member {}: radius_m = {} (allowed: (0, inf) m)", where, m + 1, r[m]));
  }
  // connectivity of the overlap graph (union-find)
  std::vector<std::size_t> parent(c.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      if ((c[j] - c[i]).norm() < r[i] + r[j]) parent[root(j)] = root(i);
  for (std::size_t m = 1; m < c.size(); ++m)
    if (root(m) != root(0))
      throw InputError(fmt::format("{}: member {} does not overlap the body of member 1 (the members must overlap "
                                   "into one connected body: |c_i - c_j| < r_i + r_j along a chain)",
                                   where, m + 1));
}

Clump clumpFillingShape(const PackingParams& p, int n, int grid) {
  const Vec3 e = p.shape == PackingShape::Sphere ? Vec3::Constant(p.semi_axes.x()) : p.semi_axes;
  const double h = 2 * e.maxCoeff() / grid;
  int cells[3];
  for (int k = 0; k < 3; ++k) cells[k] = std::max(2, 2 * int(std::ceil(e[k] / h)));
  std::vector<Vec3> pts;  // cell-centred grid points inside the shape, and their clearance
  std::vector<double> clear;
  for (int i = 0; i < cells[0]; ++i)
    for (int j = 0; j < cells[1]; ++j)
      for (int k = 0; k < cells[2]; ++k) {
        const Vec3 x((i + 0.5 - cells[0] / 2) * h, (j + 0.5 - cells[1] / 2) * h, (k + 0.5 - cells[2] / 2) * h);
        const double d = shapeClearance(p, x);
        if (d > 0) pts.push_back(x), clear.push_back(d);
      }
  std::vector<char> covered(pts.size(), 0);
  std::vector<Vec3> centres;
  std::vector<double> radii;
  for (int s = 0; s < n; ++s) {
    std::size_t best = 0;
    long best_gain = -1;
    for (std::size_t q = 0; q < pts.size(); ++q) {
      long gain = 0;
      const double r2 = clear[q] * clear[q];
      for (std::size_t u = 0; u < pts.size(); ++u) gain += !covered[u] && (pts[u] - pts[q]).squaredNorm() <= r2;
      if (gain > best_gain) best_gain = gain, best = q;
    }
    if (best_gain <= 0) break;  // the grid is covered
    centres.push_back(pts[best]);
    radii.push_back(clear[best]);
    for (std::size_t u = 0; u < pts.size(); ++u)
      if ((pts[u] - pts[best]).squaredNorm() <= clear[best] * clear[best]) covered[u] = 1;
  }
  validateClump(centres, radii, "clumpFillingShape");
  return unionMassProperties(centres, radii);
}

Agglomerate clumpAgglomerate(const Clump& c) {
  Agglomerate a;
  double R = 0;
  for (std::size_t m = 0; m < c.centres.size(); ++m) R = std::max(R, (c.centres[m] - c.centroid).norm() + c.radii[m]);
  a.particles.push_back({0, c.centroid, R});
  a.clumps.push_back(c);
  return a;
}

}  // namespace ibond
