// Volume fit of a clump: insertion in the gaps, then L-BFGS on the smoothed symmetric difference (clump_fit.hpp).
#include "geometry/clump_fit.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geometry/distance_field.hpp"

namespace ibond {
namespace {

constexpr double kCut = -8;  // z below which a ball is ignored (softplus < 3.4e-4)

double softplus(double z) { return z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z)); }
double sigmoid(double z) { return 1 / (1 + std::exp(-z)); }

/// The problem on the subgrid in its own grid units (point (i, j, k) at coordinates (i, j, k)); a sphere is
/// q = (cx, cy, cz, r).
struct Problem {
  std::array<int, 3> n{};
  std::vector<std::uint8_t> target;  // I(p)
  std::vector<double> S, G;
  double eps = 1;
  int evaluations = 0;

  long index(int i, int j, int k) const { return (static_cast<long>(k) * n[1] + j) * n[0] + i; }

  /// Calls f(point, z, d, p - c) for the points of sphere q with z >= cut.
  template <class F>
  void forPoints(const double* q, double cut, F&& f) const {
    const double reach = q[3] - cut * eps;
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(0, static_cast<int>(std::floor(q[a] - reach)));
      hi[a] = std::min(n[a] - 1, static_cast<int>(std::ceil(q[a] + reach)));
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const double dx = i - q[0], dy = j - q[1], dz = k - q[2], d = std::sqrt(dx * dx + dy * dy + dz * dz);
          const double z = (q[3] - d) / eps;
          if (z >= cut) f(index(i, j, k), z, d, dx, dy, dz);
        }
  }

  double evaluate(unsigned nq, const double* q, double* grad) {
    ++evaluations;
    const int m = static_cast<int>(nq / 4);
    std::fill(S.begin(), S.end(), 0.0);
    for (int s = 0; s < m; ++s)
      forPoints(q + 4 * s, kCut, [&](long p, double z, double, double, double, double) { S[p] += softplus(z); });
    double loss = 0;
    for (std::size_t p = 0; p < S.size(); ++p) {
      const double e = std::exp(-S[p]), res = 1 - e - target[p];
      loss += res * res;
      G[p] = 2 * res * e;
    }
    if (grad) {
      std::fill(grad, grad + nq, 0.0);
      for (int s = 0; s < m; ++s) {
        double* g = grad + 4 * s;
        forPoints(q + 4 * s, kCut, [&](long p, double z, double d, double dx, double dy, double dz) {
          const double dLdz = G[p] * sigmoid(z) / eps;  // dz/dr = 1/eps, dz/dc = (p - c) / (d eps)
          g[3] += dLdz;
          if (d > 0) {
            g[0] += dLdz * dx / d;
            g[1] += dLdz * dy / d;
            g[2] += dLdz * dz / d;
          }
        });
      }
    }
    return loss;
  }

  /// Adds `add` spheres, one at a time, at the deepest point of the shape not covered by the hard union of q.
  void insert(std::vector<double>& q, int add, double rmin) const {
    std::vector<std::uint8_t> feature(target.size());
    for (std::size_t p = 0; p < target.size(); ++p) feature[p] = !target[p];
    auto cover = [&](const double* s) {
      forPoints(s, 0.0, [&](long p, double, double, double, double, double) { feature[p] = 1; });
    };
    for (std::size_t s = 0; s < q.size(); s += 4) cover(&q[s]);
    for (int a = 0; a < add; ++a) {
      const std::vector<double> d2 = squaredDistanceTransform(feature, n);
      long best = -1;
      for (long p = 0; p < static_cast<long>(d2.size()); ++p)
        if (!feature[p] && (best < 0 || d2[p] > d2[best])) best = p;
      double s[4];
      if (best < 0) {  // everything covered: a small ball at the first inside point
        best = std::find(target.begin(), target.end(), 1) - target.begin();
        s[3] = rmin;
      } else {
        s[3] = std::max(std::sqrt(d2[best]) - 0.5, rmin);  // the gap's surface lies half a cell before the feature
      }
      s[0] = static_cast<double>(best % n[0]);
      s[1] = static_cast<double>((best / n[0]) % n[1]);
      s[2] = static_cast<double>(best / (static_cast<long>(n[0]) * n[1]));
      q.insert(q.end(), s, s + 4);
      cover(s);
    }
  }
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  return static_cast<Problem*>(data)->evaluate(n, x, grad);
}

void minimise(Problem& pr, std::vector<double>& q, double rmin) {
  const unsigned nq = static_cast<unsigned>(q.size());
  std::vector<double> lo(nq), hi(nq);
  for (unsigned s = 0; s < nq; s += 4) {
    for (int a = 0; a < 3; ++a) lo[s + a] = 0, hi[s + a] = pr.n[a] - 1;
    lo[s + 3] = rmin;
    hi[s + 3] = *std::max_element(pr.n.begin(), pr.n.end());
  }
  for (double eps : {1.0, 0.5}) {
    pr.eps = eps;
    nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, nq);
    if (!opt) throw std::runtime_error("fitClumpVolume: nlopt_create failed");
    nlopt_set_min_objective(opt, objective, &pr);
    nlopt_set_lower_bounds(opt, lo.data());
    nlopt_set_upper_bounds(opt, hi.data());
    nlopt_set_maxeval(opt, 150);
    nlopt_set_ftol_rel(opt, 1e-6);
    double f = 0;
    const nlopt_result res = nlopt_optimize(opt, q.data(), &f);
    nlopt_destroy(opt);
    // a round-off stop after progress leaves the best point in q
    if (res < 0 && res != NLOPT_ROUNDOFF_LIMITED)
      throw std::runtime_error("fitClumpVolume: NLopt L-BFGS failed with status " + std::to_string(res));
  }
}

}  // namespace

std::vector<std::vector<ClumpSphere>> fitClumpVolume(const GridSpec& g, const std::vector<std::uint8_t>& inside,
                                                     int count, int stride, int first, int* evaluations) {
  stride = std::max(stride, 1);
  Problem pr;
  for (int d = 0; d < 3; ++d) pr.n[d] = (g.n[d] - 1) / stride + 1;
  const long np = static_cast<long>(pr.n[0]) * pr.n[1] * pr.n[2];
  pr.target.resize(np);
  pr.S.resize(np);
  pr.G.resize(np);
  for (int k = 0; k < pr.n[2]; ++k)
    for (int j = 0; j < pr.n[1]; ++j)
      for (int i = 0; i < pr.n[0]; ++i)
        pr.target[pr.index(i, j, k)] = inside[g.index(i * stride, j * stride, k * stride)];
  const double hc = g.h * stride, rmin = 1.0 / stride;  // coarse spacing [m]; one fine cell
  auto spheres = [&](const std::vector<double>& q, double offset) {
    std::vector<ClumpSphere> s;
    for (std::size_t k = 0; k < q.size(); k += 4)
      s.push_back({g.origin + hc * Vec3(q[k], q[k + 1], q[k + 2]), std::max(q[k + 3] + offset, rmin) * hc});
    return s;
  };
  auto hardError = [&](const std::vector<ClumpSphere>& s) {
    ClumpResult r;
    r.spheres = s;
    measureUnion(g, inside, r);
    return r.symmetricDifferenceRelative();
  };
  std::vector<std::vector<ClumpSphere>> stages;
  std::vector<double> q;
  for (int m = std::min(std::max(first, 1), count);; m = std::min(2 * m, count)) {
    pr.insert(q, m - static_cast<int>(q.size() / 4), rmin);
    const std::vector<double> inserted = q;
    minimise(pr, q, rmin);
    // The soft union is fatter than the hard one where balls overlap near their surfaces, so the fitted radii are
    // biased low: one common radius offset (-1 .. +1 subgrid cells, steps of 0.05) is chosen on the hard measure.
    double best_offset = 0, best = hardError(spheres(q, 0));
    for (int k = -20; k <= 20; ++k)
      if (const double e = hardError(spheres(q, 0.05 * k)); e < best) best = e, best_offset = 0.05 * k;
    for (std::size_t k = 3; k < q.size(); k += 4) q[k] = std::max(q[k] + best_offset, rmin);
    // never worse than the previous stage plus the inserted gap balls (which only cover uncovered shape)
    if (hardError(spheres(inserted, 0)) < best) q = inserted;
    std::vector<ClumpSphere> s = spheres(q, 0);
    std::stable_sort(s.begin(), s.end(), [](const ClumpSphere& a, const ClumpSphere& b) { return a.radius > b.radius; });
    stages.push_back(std::move(s));
    if (m == count) break;
  }
  if (evaluations) *evaluations = pr.evaluations;
  return stages;
}

}  // namespace ibond
