// report.json of `ibond build-agglomerate` (SI units in the key names), and the atomic writing of the built
// agglomerate: particles.csv (id,x_m,y_m,z_m,radius_m), bonds.csv (i,j,radius_m) and report.json.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "geometry/agglomerate_builder.hpp"
#include "geometry/shape.hpp"

namespace ibond {

/// Shape block: kind, description, volume_m3, surface_area_m2 (+ method), equivalent_volume_diameter_m
/// = (6 V / pi)^(1/3), sphericity = pi^(1/3) (6 V)^(2/3) / A, bounding_box_m.
nlohmann::json shapeReport(const Shape& shape, const std::string& description);

/// The whole report: shape block, N, bonds, porosity (1 - sum 4/3 pi r^3 / V_shape) and its target,
/// coordination number 2 N_b / N, primary and bond radius min / quantiles / max, agglomerate bounding box,
/// cluster filter (largest cluster fraction, removed particles and clusters), and the fraction of particle
/// volume outside the shape (Monte Carlo, 64 points per particle, seeded).
nlohmann::json agglomerateReport(const Shape& shape, const std::string& description, const BuildParams& p,
                                 const BuildResult& r);

/// {min, p10, p50, p90, max, mean} of the values (nearest-rank quantiles); all zero for an empty set.
nlohmann::json summaryStats(std::vector<double> v);

/// Creates dir, then writes particles.csv, bonds.csv and report.json (each to a temporary name + rename).
void writeBuiltAgglomerate(const std::filesystem::path& dir, const Agglomerate& a, const nlohmann::json& report);

}  // namespace ibond
