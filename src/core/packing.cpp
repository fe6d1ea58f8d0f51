// Random dense packing of spheres in a sphere / ellipsoid ("grow and relax") and the bond gap rule.
//
// Radii:   r_k = r_mean f_k,  f_k = 1 + spread (2 U_k - 1),  U_k = (u_k >> 11) 2^-53 from mt19937_64(seed);
//          r_mean from  sum_k 4/3 pi r_k^3 = phi V,  V = 4/3 pi a b c  (the sample sum of f^3 is used,
//          so phi is met exactly). Centres: uniform in the shape (rejection from the bounding box).
// Packing: radii s r_k, s grown from s_0 = 0.5 by s -> s (1 + ds). After each step, Gauss-Seidel sweeps
//          (pairs from a Verlet list built with a cell list): an overlap  d_ij = s (r_i + r_j) - |x_j - x_i|
//          > 0  moves both centres apart by omega d_ij / 2 along the centre line; then each sphere is
//          projected into the shape: sphere: |x| + s r <= R; ellipsoid: clearance c(x) (distance of x to
//          the surface, Eberly's closest-point root) >= s r, else x -> p - s r n (p closest surface point,
//          n outward normal; checked, and pulled towards the centre if s r exceeds the smallest radius of
//          curvature a_min^2 / a_max). Steps are accepted once all d_ij < 0.1 s r_min; a failed step returns
//          to the last accepted configuration with ds halved; ds < ds_min (or the sweep budget spent) =
//          jammed -> InputError naming solid_fraction and the fraction reached, phi s_accepted^3.
//          Growth ends at s = 1 + eps (eps = 1e-3); sweeps continue there until every overlap at s = 1
//          is below 1e-4 r_min (shrinking by eps lowers each d_ij by eps (r_i + r_j) >= 2 eps r_min).
// Gap rule: bond i-j when |x_j - x_i| - r_i - r_j < gap_ratio (r_i + r_j), R_b = ratio min(r_i, r_j).
#include "core/packing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <string>

#include "core/errors.hpp"
#include "core/neighbour_list.hpp"

namespace ibond {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------- helpers

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

void require(bool ok, const std::string& message) {
  if (!ok) throw InputError("packing: " + message);
}

void validateCounts(int count, double radius_spread, double solid_fraction) {
  require(count >= 1, "count = " + std::to_string(count) + " is out of range (allowed: count >= 1)");
  require(radius_spread >= 0 && radius_spread < 1,
          "radius_spread = " + num(radius_spread) + " is out of range (allowed: 0 <= radius_spread < 1)");
  require(solid_fraction > 0 && solid_fraction <= 0.64,
          "solid_fraction = " + num(solid_fraction) + " is out of range (allowed: 0 < solid_fraction <= 0.64)");
}

void validateAxes(const PackingParams& p) {
  const int axes = p.shape == PackingShape::Sphere ? 1 : 3;
  for (int k = 0; k < axes; ++k) {
    require(std::isfinite(p.semi_axes[k]) && p.semi_axes[k] > 0,
            "semi_axes[" + std::to_string(k) + "] = " + num(p.semi_axes[k]) +
                " m is out of range (allowed: finite and > 0)");
  }
}

// ------------------------------------------------------------------- closest point on an ellipsoid
// D. Eberly, "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid" (his case split;
// the root is found by monotone Newton instead of bisection). Semi-axes e sorted descending, point y >= 0
// componentwise; works inside and outside.

using A3 = std::array<double, 3>;

/// Root s > -1 of the convex, decreasing  F(s) = sum_k (r_k z_k / (s + r_k))^2 - 1  (r_k >= r_{n-1} = 1,
/// g = F(0) != 0). Newton started left of the root rises monotonically to it (convexity). Start: s = 0
/// when g > 0; else the tangent root at 0, s = g / (2 sum z_k^2 / r_k), clamped to z_{n-1} - 1 (F >= 0).
double ellipsoidRoot(const double* r, const double* z, int n, double g) {
  double slope0 = 0;
  for (int k = 0; k < n; ++k) slope0 += 2 * z[k] * z[k] / r[k];
  double s = g > 0 ? 0 : std::max(z[n - 1] - 1, g / slope0);
  for (int it = 0; it < 100; ++it) {
    double f = -1, df = 0;
    for (int k = 0; k < n; ++k) {
      const double q = r[k] * z[k] / (s + r[k]);
      f += q * q;
      df -= 2 * q * q / (s + r[k]);
    }
    const double step = f > 0 ? -f / df : 0.0;
    s += step;
    if (!(step > 1e-15 * (s + 1))) break;
  }
  return s;
}

std::array<double, 2> closestOnEllipse(double e0, double e1, double y0, double y1) {
  if (y1 > 0) {
    if (y0 <= 0) return {0, e1};
    const double z[2] = {y0 / e0, y1 / e1}, g = z[0] * z[0] + z[1] * z[1] - 1;
    if (g == 0) return {y0, y1};
    const double r[2] = {(e0 / e1) * (e0 / e1), 1};
    const double s = ellipsoidRoot(r, z, 2, g);
    return {r[0] * y0 / (s + r[0]), y1 / (s + 1)};
  }
  const double numer = e0 * y0, denom = e0 * e0 - e1 * e1;
  if (numer < denom) {
    const double q = numer / denom;
    return {e0 * q, e1 * std::sqrt(1 - q * q)};
  }
  return {e0, 0};
}

A3 closestOnSortedEllipsoid(const A3& e, const A3& y) {
  if (y[2] > 0) {
    if (y[1] <= 0 && y[0] <= 0) return {0, 0, e[2]};
    if (y[1] <= 0) { const auto q = closestOnEllipse(e[0], e[2], y[0], y[2]); return {q[0], 0, q[1]}; }
    if (y[0] <= 0) { const auto q = closestOnEllipse(e[1], e[2], y[1], y[2]); return {0, q[0], q[1]}; }
    const double z[3] = {y[0] / e[0], y[1] / e[1], y[2] / e[2]};
    const double g = z[0] * z[0] + z[1] * z[1] + z[2] * z[2] - 1;
    if (g == 0) return y;
    const double r[3] = {(e[0] / e[2]) * (e[0] / e[2]), (e[1] / e[2]) * (e[1] / e[2]), 1};
    const double s = ellipsoidRoot(r, z, 3, g);
    return {r[0] * y[0] / (s + r[0]), r[1] * y[1] / (s + r[1]), y[2] / (s + 1)};
  }
  const double d0 = e[0] * e[0] - e[2] * e[2], d1 = e[1] * e[1] - e[2] * e[2];
  const double n0 = e[0] * y[0], n1 = e[1] * y[1];
  if (n0 < d0 && n1 < d1) {
    const double q0 = n0 / d0, q1 = n1 / d1, discr = 1 - q0 * q0 - q1 * q1;
    if (discr > 0) return {e[0] * q0, e[1] * q1, e[2] * std::sqrt(discr)};
  }
  const auto q = closestOnEllipse(e[0], e[1], y[0], y[1]);
  return {q[0], q[1], 0};
}

// ------------------------------------------------------------------------------------------- container

/// The sphere or ellipsoid the particles must fit in. "Clearance" = distance of a centre to the surface.
class Container final : public PackingContainer {
 public:
  explicit Container(const PackingParams& p)
      : sphere_(p.shape == PackingShape::Sphere),
        e_(sphere_ ? Vec3::Constant(p.semi_axes.x()) : Vec3(p.semi_axes)) {
    std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return e_[a] > e_[b]; });
    rho_min_ = e_.minCoeff() * e_.minCoeff() / e_.maxCoeff();
  }

  double volume() const override { return 4.0 / 3.0 * kPi * e_.prod(); }
  double largestBallRadius() const override { return e_.minCoeff(); }
  std::string largestBallName() const override { return "smallest semi-axis"; }

  /// Uniform in the unit ball (rejection), scaled by the semi-axes.
  Vec3 randomPoint(std::mt19937_64& rng) const override {
    for (;;) {
      const Vec3 u(2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1);
      if (u.squaredNorm() <= 1) return u.cwiseProduct(e_);
    }
  }

  /// Distance of c to the surface, positive inside, negative outside.
  double clearance(const Vec3& c) const override {
    if (sphere_) return e_.x() - c.norm();
    const double dist = (closest(c) - c).norm();
    return c.cwiseQuotient(e_).squaredNorm() <= 1 ? dist : -dist;
  }

  /// True iff the sphere (c, r) lies fully inside (clearance >= r), with a cheap sufficient pre-test.
  bool holds(const Vec3& c, double r) const override {
    if (sphere_) return c.norm() + r <= e_.x();
    return surelyHolds(c, r) || clearance(c) >= r;
  }

  /// c itself if its sphere of radius r (< min semi-axis) lies inside, else a centre near c that does:
  /// x = p - r n (p closest surface point, n outward normal), exact when r <= the smallest radius of
  /// curvature a_min^2 / a_max (a ball that small rolls freely inside), else checked and pulled inwards.
  Vec3 pushInside(const Vec3& c, double r) const override {
    const double rr = r * (1 + 1e-9);
    if (sphere_) {
      const double n = c.norm();
      return n + r <= e_.x() || n == 0 ? c : Vec3(c * ((e_.x() - rr) / n));
    }
    if (surelyHolds(c, r)) return c;
    const Vec3 p = closest(c);
    if (c.cwiseQuotient(e_).squaredNorm() <= 1 && (p - c).norm() >= r) return c;
    const Vec3 q = p - rr * p.cwiseQuotient(e_.cwiseProduct(e_)).normalized();
    return rr <= rho_min_ || holds(q, r) ? q : radialPull(q, r);
  }

 private:
  /// |D^-1 (c + r u)| <= |D^-1 c| + r / a_min <= 1 for every unit u.
  bool surelyHolds(const Vec3& c, double r) const { return c.cwiseQuotient(e_).norm() <= 1 - r / e_.minCoeff(); }

  /// Closest surface point to y (ellipsoid).
  Vec3 closest(const Vec3& y) const {
    A3 es, ys;
    for (int k = 0; k < 3; ++k) {
      es[k] = e_[order_[k]];
      ys[k] = std::abs(y[order_[k]]);
    }
    const A3 xs = closestOnSortedEllipsoid(es, ys);
    Vec3 x;
    for (int k = 0; k < 3; ++k) x[order_[k]] = std::copysign(xs[k], y[order_[k]]);
    return x;
  }

  /// Largest t q (t in [0, 1], bisection) that holds; the inner parallel body is convex and holds 0.
  Vec3 radialPull(const Vec3& q, double r) const {
    double t0 = 0, t1 = 1;
    for (int it = 0; it < 60; ++it) {
      const double t = 0.5 * (t0 + t1);
      (holds(t * q, r) ? t0 : t1) = t;
    }
    return t0 * q;
  }

  bool sphere_;
  Vec3 e_;
  std::array<int, 3> order_{0, 1, 2};  ///< axes by decreasing length
  double rho_min_ = 0;                 ///< smallest radius of curvature of the surface
};

// --------------------------------------------------------------------------------------------- packing

struct PackState {
  std::vector<Vec3> x;
  std::vector<double> r;  ///< target radii (scale 1)
  double s = 1;           ///< current radius scale
  double r_min = 0, r_max = 0;
};

/// Radii with  sum 4/3 pi r^3 = phi V,  then centres uniform inside the shape.
PackState initialState(int count, double radius_spread, double solid_fraction, const PackingContainer& box,
                       std::mt19937_64& rng) {
  PackState st;
  double sum_f3 = 0;
  for (int k = 0; k < count; ++k) {
    const double f = 1 + radius_spread * (2 * uniform01(rng) - 1);
    st.r.push_back(f);
    sum_f3 += f * f * f;
  }
  const double r_mean = std::cbrt(solid_fraction * box.volume() / (4.0 / 3.0 * kPi * sum_f3));
  for (double& r : st.r) r *= r_mean;
  st.r_min = *std::min_element(st.r.begin(), st.r.end());
  st.r_max = *std::max_element(st.r.begin(), st.r.end());
  while (static_cast<int>(st.x.size()) < count) st.x.push_back(box.randomPoint(rng));
  return st;
}

struct NeighbourList {
  std::vector<std::pair<int, int>> pairs;
  std::vector<Vec3> x_built;
  double s_built = -1;
  double skin = 0;
};

/// Rebuilds the Verlet list when a pair outside it could have come into contact since the last build.
void refresh(NeighbourList& nl, const PackState& st) {
  double max_move2 = 0;
  for (size_t i = 0; i < st.x.size() && nl.s_built >= 0; ++i)
    max_move2 = std::max(max_move2, (st.x[i] - nl.x_built[i]).squaredNorm());
  if (nl.s_built >= 0 && 2 * std::sqrt(max_move2) + 2 * st.r_max * (st.s - nl.s_built) < nl.skin) return;
  std::vector<double> reach(st.r.size());
  for (size_t i = 0; i < reach.size(); ++i) reach[i] = st.s * st.r[i];
  nl.pairs = pairsWithinReach(st.x, reach, nl.skin);
  nl.x_built = st.x;
  nl.s_built = st.s;
}

/// One Gauss-Seidel sweep (pairs pushed apart by omega * overlap, then wall projection).
/// Returns the largest overlap met.
double sweep(PackState& st, NeighbourList& nl, const PackingContainer& box, double omega) {
  refresh(nl, st);
  double worst = 0;
  for (const auto& [i, j] : nl.pairs) {
    const Vec3 d = st.x[j] - st.x[i];
    const double contact = st.s * (st.r[i] + st.r[j]), dist2 = d.squaredNorm();
    if (dist2 >= contact * contact) continue;
    const double dist = std::sqrt(dist2), overlap = contact - dist;
    worst = std::max(worst, overlap);
    const Vec3 n = dist > 0 ? Vec3(d / dist) : Vec3::UnitX();
    st.x[i] -= 0.5 * omega * overlap * n;
    st.x[j] += 0.5 * omega * overlap * n;
  }
  for (size_t i = 0; i < st.x.size(); ++i) st.x[i] = box.pushInside(st.x[i], st.s * st.r[i]);
  return worst;
}

/// Largest overlap r_i + r_j - |x_j - x_i| at the target radii (fresh cell list), 0 if none.
double maxOverlap(const std::vector<Vec3>& x, const std::vector<double>& r) {
  double worst = 0;
  for (const auto& [i, j] : pairsWithinReach(x, r, 0))
    worst = std::max(worst, r[i] + r[j] - (x[j] - x[i]).norm());
  return worst;
}

/// Largest scale t <= s at which the spheres (x_i, t r_i) neither overlap nor leave the shape.
double overlapFreeScale(const PackState& st, const PackingContainer& box) {
  std::vector<double> reach(st.r.size());
  for (size_t i = 0; i < reach.size(); ++i) reach[i] = st.s * st.r[i];
  double t = st.s;
  for (const auto& [i, j] : pairsWithinReach(st.x, reach, 0))
    t = std::min(t, (st.x[j] - st.x[i]).norm() / (st.r[i] + st.r[j]));
  for (size_t i = 0; i < st.x.size(); ++i) t = std::min(t, std::max(0.0, box.clearance(st.x[i])) / st.r[i]);
  return t;
}

struct GrowthSchedule {
  double s_start = 0.5;       ///< start scale of the radii (solid fraction phi / 8)
  double overshoot = 1e-3;    ///< growth ends at s = 1 + overshoot
  double ds_start = 0.02;     ///< largest relative growth per step
  double ds_min = 1e-5;       ///< jammed when the step has to shrink below this
  double grow_tol = 0.1;      ///< while growing: relax until overlaps < grow_tol s r_min ...
  int sweeps_per_step = 200;  ///< ... within this many sweeps, else back off
  double omega = 1.5;         ///< over-relaxation of the push-apart
  double work = 4e7;          ///< sweep budget work / N, clamped to [min_sweeps, max_sweeps]
  long min_sweeps = 20000, max_sweeps = 60000;
  int check_every = 20;       ///< settling: sweeps between overlap checks
};

/// Relaxes at the current scale until the largest overlap met in a sweep is below tol (true), or gives up
/// after max_sweeps. Counts the sweeps.
bool relax(PackState& st, NeighbourList& nl, const PackingContainer& box, double tol, long max_sweeps, double omega,
           long& sweeps) {
  for (long k = 0; k < max_sweeps; ++k, ++sweeps)
    if (sweep(st, nl, box, omega) < tol) return true;
  return false;
}

/// Grows s from s_start to s_end, relaxing to overlaps below grow_tol s r_min after each step. A failed
/// relaxation returns to the last relaxed configuration and retries with half the step. Returns false
/// when jammed (step below ds_min or sweep budget spent); st is then the last relaxed configuration.
bool grow(PackState& st, NeighbourList& nl, const PackingContainer& box, const GrowthSchedule& g, double s_end,
          long budget, long& sweeps) {
  st.s = g.s_start;
  if (!relax(st, nl, box, g.grow_tol * st.s * st.r_min, budget, g.omega, sweeps)) return false;
  PackState ok = st;  // last relaxed configuration
  for (double ds = g.ds_start; ok.s < s_end;) {
    st.s = std::min(s_end, ok.s * (1 + ds));
    if (relax(st, nl, box, g.grow_tol * st.s * st.r_min, g.sweeps_per_step, g.omega, sweeps)) {
      ok = st;
      ds = std::min(g.ds_start, 1.5 * ds);
    } else {
      st = ok;
      ds *= 0.5;
    }
    if (ds < g.ds_min || sweeps > budget) return false;
  }
  return true;
}

/// Relaxes at the current scale until no overlap above 1e-4 r_min is left at s = 1 (checked every few
/// sweeps), or the sweep budget is spent.
bool settle(PackState& st, NeighbourList& nl, const PackingContainer& box, const GrowthSchedule& g, long budget,
            long& sweeps) {
  for (;;) {
    relax(st, nl, box, 0, g.check_every, g.omega, sweeps);
    if (maxOverlap(st.x, st.r) < 1e-4 * st.r_min) return true;
    if (sweeps > budget) return false;
  }
}

std::string notReached(double phi, size_t n) {
  return "packing: solid_fraction = " + num(phi) + " is not reachable with " + std::to_string(n) +
         " particles in this shape: ";
}

/// Grows to s = 1 + overshoot and settles; shrinking to s = 1 then leaves no overlap above 1e-4 r_min.
/// Throws InputError (naming solid_fraction and the fraction reached) when the packing jams.
void growAndRelax(PackState& st, const PackingContainer& box, double phi, const GrowthSchedule& g) {
  NeighbourList nl;
  nl.skin = 0.3 * st.r_min;
  const long budget = std::clamp(static_cast<long>(g.work / static_cast<double>(st.x.size())), g.min_sweeps,
                                 g.max_sweeps);
  long sweeps = 0;
  if (!grow(st, nl, box, g, 1 + g.overshoot, budget, sweeps))
    throw InputError(notReached(phi, st.x.size()) + "the random packing jammed at solid fraction " +
                     num(phi * st.s * st.s * st.s) + " (use a lower solid_fraction or more particles)");
  if (!settle(st, nl, box, g, budget, sweeps)) {
    const double t = std::min(1.0, overlapFreeScale(st, box));
    throw InputError(notReached(phi, st.x.size()) + "overlaps remain, the overlap-free solid fraction reached is " +
                     num(phi * t * t * t) + " (use a lower solid_fraction or more particles)");
  }
  st.s = 1;
}

}  // namespace

// ------------------------------------------------------------------------------------------ public API

std::unique_ptr<PackingContainer> makeEllipsoidContainer(const PackingParams& p) {
  validateAxes(p);
  return std::make_unique<Container>(p);
}

double shapeClearance(const PackingParams& p, const Vec3& c) { return Container(p).clearance(c); }

std::vector<Particle> generatePacking(const PackingParams& p) {
  validateCounts(p.count, p.radius_spread, p.solid_fraction);
  return generatePacking(*makeEllipsoidContainer(p), p.count, p.radius_spread, p.solid_fraction, p.seed);
}

std::vector<Particle> generatePacking(const PackingContainer& box, int count, double radius_spread,
                                      double solid_fraction, std::uint64_t seed) {
  validateCounts(count, radius_spread, solid_fraction);
  std::mt19937_64 rng(seed);
  PackState st = initialState(count, radius_spread, solid_fraction, box, rng);
  if (st.r_max >= box.largestBallRadius())
    throw InputError(notReached(solid_fraction, st.r.size()) + "the largest particle (radius " + num(st.r_max) +
                     " m) does not fit in the shape (" + box.largestBallName() + " " + num(box.largestBallRadius()) +
                     " m)");
  growAndRelax(st, box, solid_fraction, GrowthSchedule{});
  std::vector<Particle> out(st.x.size());
  for (size_t k = 0; k < out.size(); ++k) out[k] = Particle{static_cast<long>(k), st.x[k], st.r[k]};
  return out;
}

std::vector<std::pair<int, int>> pairsWithGapBelow(const std::vector<Particle>& particles, double gap_ratio) {
  if (gap_ratio <= -1) return {};  // |x_j - x_i| < (1 + gap_ratio)(r_i + r_j) <= 0 never holds
  std::vector<Vec3> x(particles.size());
  std::vector<double> reach(particles.size());
  for (size_t k = 0; k < particles.size(); ++k) {
    if (!particles[k].x.allFinite() || !std::isfinite(particles[k].radius) || particles[k].radius < 0)
      throw InputError("particle " + std::to_string(particles[k].id) +
                       ": position and radius must be finite, radius >= 0");
    x[k] = particles[k].x;
    reach[k] = (1 + gap_ratio) * particles[k].radius;
  }
  return pairsWithinReach(x, reach, 0);
}

std::vector<BondSpec> bondsByGapRule(const std::vector<Particle>& particles, double gap_ratio,
                                     double bond_radius_ratio) {
  std::vector<BondSpec> bonds;
  for (const auto& [i, j] : pairsWithGapBelow(particles, gap_ratio))
    bonds.push_back(BondSpec{i, j, bond_radius_ratio * std::min(particles[i].radius, particles[j].radius)});
  return bonds;
}

namespace {

int findRoot(std::vector<int>& parent, int k) {
  while (parent[k] != k) {
    parent[k] = parent[parent[k]];  // path halving
    k = parent[k];
  }
  return k;
}

/// Component label (root index) of every particle under the bonds (union-find, path halving).
std::vector<int> componentRoots(const Agglomerate& a) {
  std::vector<int> parent(a.particles.size());
  std::iota(parent.begin(), parent.end(), 0);
  const int n = static_cast<int>(parent.size());
  for (const BondSpec& b : a.bonds) {
    if (b.i < 0 || b.i >= n || b.j < 0 || b.j >= n)
      throw InputError("bond " + std::to_string(b.i) + "-" + std::to_string(b.j) +
                       ": particle index out of range (allowed: 0 .. " + std::to_string(n - 1) + ")");
    const int ri = findRoot(parent, b.i), rj = findRoot(parent, b.j);
    if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
  }
  std::vector<int> root(parent.size());
  for (int k = 0; k < n; ++k) root[k] = findRoot(parent, k);
  return root;
}

}  // namespace

std::vector<int> clusterSizes(const Agglomerate& a) {
  const int n = static_cast<int>(a.particles.size());
  const std::vector<int> root = componentRoots(a);
  std::vector<int> size(n, 0);
  for (int k = 0; k < n; ++k) ++size[root[k]];
  std::vector<int> sizes;
  for (int s : size)
    if (s > 0) sizes.push_back(s);
  std::sort(sizes.rbegin(), sizes.rend());
  return sizes;
}

int keepLargestCluster(Agglomerate& a) {
  const int n = static_cast<int>(a.particles.size());
  if (n == 0) return 0;
  const std::vector<int> root = componentRoots(a);
  std::vector<int> size(n, 0);
  for (int k = 0; k < n; ++k) ++size[root[k]];
  const int keep = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());  // first largest
  std::vector<int> new_index(n, -1);
  std::vector<Particle> kept;
  for (int k = 0; k < n; ++k)
    if (root[k] == keep) {
      new_index[k] = static_cast<int>(kept.size());
      kept.push_back(a.particles[k]);
    }
  std::vector<BondSpec> bonds;
  for (const BondSpec& b : a.bonds)
    if (new_index[b.i] >= 0) bonds.push_back(BondSpec{new_index[b.i], new_index[b.j], b.radius});
  const int removed = n - static_cast<int>(kept.size());
  a.particles = std::move(kept);
  a.bonds = std::move(bonds);
  return removed;
}

}  // namespace ibond
