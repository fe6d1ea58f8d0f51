// The ray-crossing inside test of a closed mesh with simulation-of-simplicity tie breaking (mesh_shape.hpp).
#include "geometry/mesh_shape.hpp"

#include <algorithm>
#include <cmath>

namespace ibond {
namespace {

/// Sign (+1 / -1) of the edge function of the directed edge a -> b at the point (y, z) moved by
/// (eps, eps^2): orient(a, b, q) = (b - a) x (q - a) in the (y, z) plane. It is evaluated with the endpoints
/// in index order (ia < ib) and negated for the reverse edge, so that both triangles of an edge get the
/// bitwise same value. A zero value is replaced by the sign of the perturbation term:
/// d/dq_y = -(b_z - a_z), then d/dq_z = (b_y - a_y). Also returns the (unperturbed) value in `value`.
int edgeSign(const Vec3& a, int ia, const Vec3& b, int ib, double y, double z, double& value) {
  const bool swap = ib < ia;
  const Vec3& p = swap ? b : a;
  const Vec3& q = swap ? a : b;
  const double dy = q.y() - p.y(), dz = q.z() - p.z();
  double v = dy * (z - p.z()) - dz * (y - p.y());
  int s = v > 0 ? 1 : v < 0 ? -1 : (-dz > 0 ? 1 : -dz < 0 ? -1 : (dy > 0 ? 1 : dy < 0 ? -1 : 0));
  if (swap) {
    v = -v;
    s = -s;
  }
  value = v;
  return s;
}

}  // namespace

MeshShape::MeshShape(TriangleMesh mesh) : mesh_(std::move(mesh)) {
  box_ = ibond::boundingBox(mesh_);
  volume_ = signedVolume(mesh_);
  area_ = ibond::surfaceArea(mesh_);
  nb_ = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(mesh_.triangles.size()) / 2)), 1, 256);
  bh_y_ = std::max(box_.size().y(), 1e-300) / nb_;
  bh_z_ = std::max(box_.size().z(), 1e-300) / nb_;
  buckets_.assign(static_cast<size_t>(nb_) * nb_, {});
  const auto cell = [&](double v, double lo, double h) {
    return std::clamp(static_cast<int>(std::floor((v - lo) / h)), 0, nb_ - 1);
  };
  for (int t = 0; t < static_cast<int>(mesh_.triangles.size()); ++t) {
    Vec3 lo = mesh_.vertices[mesh_.triangles[t][0]], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(mesh_.vertices[mesh_.triangles[t][k]]);
      hi = hi.cwiseMax(mesh_.vertices[mesh_.triangles[t][k]]);
    }
    // one bucket of slack on each side: a point on a bucket boundary may be assigned to either bucket
    const int y0 = std::max(cell(lo.y(), box_.lo.y(), bh_y_) - 1, 0), y1 = std::min(cell(hi.y(), box_.lo.y(), bh_y_) + 1, nb_ - 1);
    const int z0 = std::max(cell(lo.z(), box_.lo.z(), bh_z_) - 1, 0), z1 = std::min(cell(hi.z(), box_.lo.z(), bh_z_) + 1, nb_ - 1);
    for (int cz = z0; cz <= z1; ++cz)
      for (int cy = y0; cy <= y1; ++cy) buckets_[static_cast<size_t>(cz) * nb_ + cy].push_back(t);
  }
}

const std::vector<int>& MeshShape::bucket(double y, double z) const {
  if (!(y >= box_.lo.y() && y <= box_.hi.y() && z >= box_.lo.z() && z <= box_.hi.z())) return empty_;
  const int cy = std::clamp(static_cast<int>(std::floor((y - box_.lo.y()) / bh_y_)), 0, nb_ - 1);
  const int cz = std::clamp(static_cast<int>(std::floor((z - box_.lo.z()) / bh_z_)), 0, nb_ - 1);
  return buckets_[static_cast<size_t>(cz) * nb_ + cy];
}

bool MeshShape::crossing(int t, double y, double z, Crossing& c) const {
  const auto& tri = mesh_.triangles[t];
  const Vec3& a = mesh_.vertices[tri[0]];
  const Vec3& b = mesh_.vertices[tri[1]];
  const Vec3& d = mesh_.vertices[tri[2]];
  double w_ab, w_bd, w_da;  // edge functions; w_bd weights a, w_da weights b, w_ab weights d
  const int s0 = edgeSign(a, tri[0], b, tri[1], y, z, w_ab);
  const int s1 = edgeSign(b, tri[1], d, tri[2], y, z, w_bd);
  const int s2 = edgeSign(d, tri[2], a, tri[0], y, z, w_da);
  if (s0 == 0 || s0 != s1 || s1 != s2) return false;
  const double sum = w_ab + w_bd + w_da;
  c.x = sum != 0 ? (w_bd * a.x() + w_da * b.x() + w_ab * d.x()) / sum : (a.x() + b.x() + d.x()) / 3;
  c.sign = s0;
  return true;
}

bool MeshShape::inside(const Vec3& p) const {
  if (!(p.x() <= box_.hi.x() && p.x() >= box_.lo.x())) return false;
  int winding = 0;
  Crossing c{};
  for (int t : bucket(p.y(), p.z()))
    if (crossing(t, p.y(), p.z(), c) && c.x > p.x()) winding += c.sign;
  return winding != 0;
}

std::vector<std::uint8_t> MeshShape::insideOnGrid(const GridSpec& g) const {
  std::vector<std::uint8_t> in(static_cast<size_t>(g.size()), 0);
  std::vector<Crossing> cs;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j) {
      const Vec3 p0 = g.point(0, j, k);
      cs.clear();
      Crossing c{};
      for (int t : bucket(p0.y(), p0.z()))
        if (crossing(t, p0.y(), p0.z(), c)) cs.push_back(c);
      if (cs.empty()) continue;
      std::sort(cs.begin(), cs.end(), [](const Crossing& a, const Crossing& b) { return a.x < b.x; });
      // winding at x = sum of signs of crossings with c.x > x; walk the grid points from the left
      int winding = 0;
      for (const Crossing& e : cs) winding += e.sign;
      size_t next = 0;
      for (int i = 0; i < g.n[0]; ++i) {
        const double x = p0.x() + g.h * i;
        while (next < cs.size() && !(cs[next].x > x)) winding -= cs[next++].sign;
        in[g.index(i, j, k)] = winding != 0 ? 1 : 0;
      }
    }
  return in;
}

}  // namespace ibond
