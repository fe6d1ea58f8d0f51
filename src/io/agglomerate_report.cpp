// The build-agglomerate report and output files (agglomerate_report.hpp).
#include "io/agglomerate_report.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/packing.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace ibond {
namespace {

constexpr double kPi = 3.14159265358979323846;

nlohmann::json boxJson(const Box& b) {
  return {{"min", {b.lo.x(), b.lo.y(), b.lo.z()}},
          {"max", {b.hi.x(), b.hi.y(), b.hi.z()}},
          {"size", {b.size().x(), b.size().y(), b.size().z()}}};
}

/// Fraction of sum of particle volumes whose points lie outside the shape (m points per particle).
double volumeOutside(const Shape& shape, const std::vector<Particle>& ps, std::uint64_t seed, int m) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  double out = 0, total = 0;
  for (const Particle& p : ps) {
    int miss = 0;
    for (int k = 0; k < m;) {
      const Vec3 u(2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1);
      if (u.squaredNorm() > 1) continue;
      ++k;
      miss += !shape.inside(p.x + p.radius * u);
    }
    const double v = p.radius * p.radius * p.radius;
    out += v * miss / m;
    total += v;
  }
  return total > 0 ? out / total : 0;
}

}  // namespace

nlohmann::json summaryStats(std::vector<double> v) {
  if (v.empty()) return {{"min", 0}, {"p10", 0}, {"p50", 0}, {"p90", 0}, {"max", 0}, {"mean", 0}};
  std::sort(v.begin(), v.end());
  const auto q = [&](double f) { return v[std::min(v.size() - 1, static_cast<size_t>(f * v.size()))]; };
  return {{"min", v.front()}, {"p10", q(0.1)}, {"p50", q(0.5)}, {"p90", q(0.9)}, {"max", v.back()},
          {"mean", std::accumulate(v.begin(), v.end(), 0.0) / v.size()}};
}

nlohmann::json shapeReport(const Shape& shape, const std::string& description) {
  const double v = shape.volume(), a = shape.surfaceArea();
  return {{"kind", shape.kind()},
          {"description", description},
          {"volume_m3", v},
          {"surface_area_m2", a},
          {"surface_area_method", shape.surfaceAreaMethod()},
          {"equivalent_volume_diameter_m", std::cbrt(6 * v / kPi)},
          {"sphericity", std::cbrt(kPi) * std::pow(6 * v, 2.0 / 3.0) / a},
          {"bounding_box_m", boxJson(shape.boundingBox())}};
}

nlohmann::json agglomerateReport(const Shape& shape, const std::string& description, const BuildParams& p,
                                 const BuildResult& r) {
  const Agglomerate& ag = r.agglomerate;
  const auto n = static_cast<long>(ag.particles.size());
  std::vector<double> radii, bond_radii;
  double solid = 0;
  Box box{ag.particles.at(0).x, ag.particles.at(0).x};
  for (const Particle& q : ag.particles) {
    radii.push_back(q.radius);
    solid += 4.0 / 3.0 * kPi * q.radius * q.radius * q.radius;
    box.lo = box.lo.cwiseMin(q.x - Vec3::Constant(q.radius));
    box.hi = box.hi.cwiseMax(q.x + Vec3::Constant(q.radius));
  }
  for (const BondSpec& b : ag.bonds) bond_radii.push_back(b.radius);
  nlohmann::json j;
  j["shape"] = shapeReport(shape, description);
  j["particles"] = n;
  j["bonds"] = ag.bonds.size();
  j["target_porosity"] = p.porosity;
  j["porosity"] = 1 - solid / shape.volume();
  j["solid_volume_m3"] = solid;
  j["coordination_number"] = n > 0 ? 2.0 * static_cast<double>(ag.bonds.size()) / static_cast<double>(n) : 0.0;
  j["primary_radius_m"] = summaryStats(radii);
  j["bond_radius_m"] = summaryStats(bond_radii);
  j["agglomerate_bounding_box_m"] = boxJson(box);
  j["cluster_filter"] = {{"packed_particles", r.packed_particles},
                         {"clusters", r.clusters.size()},
                         {"largest_cluster_fraction", static_cast<double>(n) / r.packed_particles},
                         {"removed_particles", r.packed_particles - n},
                         {"removed_clusters", r.clusters.empty() ? 0 : r.clusters.size() - 1}};
  j["particle_volume_outside_shape_fraction"] = volumeOutside(shape, ag.particles, p.seed, 64);
  j["packing"] = {{"container", r.exact_container ? "exact sphere / ellipsoid" : "signed distance field"},
                  {"distance_field_spacing_m", r.field_spacing_m},
                  {"seed", p.seed},
                  {"primary_radius_target_m", p.primary_radius_m},
                  {"radius_spread", p.radius_spread},
                  {"bond_radius_ratio", p.bond_radius_ratio},
                  {"bond_gap_ratio", p.bond_gap_ratio}};
  return j;
}

void writeBuiltAgglomerate(const std::filesystem::path& dir, const Agglomerate& a, const nlohmann::json& report) {
  std::filesystem::create_directories(dir);
  writeFileAtomic(dir / "particles.csv", particlesCsvText(a.particles));
  writeFileAtomic(dir / "bonds.csv", bondsCsvText(a));
  writeFileAtomic(dir / "report.json", report.dump(2) + "\n");
}

}  // namespace ibond
