// `ibond build-clump` (build_clump.hpp).
#include "cli/build_clump.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "geometry/clump_builder.hpp"
#include "io/agglomerate_report.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace ibond {

void BuildClumpCommand::add(CLI::App& parent) {
  addSubcommand(parent, "build-clump",
                "approximate a shape by N spheres (greedy largest inscribed spheres on its distance field, then a fit "
                "of the union's volume) and write clump.csv and report.json");
  app->add_option("--spheres", spheres, "number of spheres N, 1..1000 (default 10)");
  app->add_option("--grid-cells", grid_cells, "distance-field points along the longest side, 16..400 (default 100)");
  app->add_option("--fit", fit,
                  "volume (default: centres and radii fitted to the shape's volume, spheres may leave it) or inscribed "
                  "(the greedy inscribed spheres)");
}

int BuildClumpCommand::run() const {
  const ShapeRequest req = shape.request(*app);
  const auto s = makeShape(req);
  if (fit != "volume" && fit != "inscribed")
    throw InputError("--fit = '" + fit + "' is not known (allowed: volume, inscribed)");
  const ClumpResult c = buildClump(*s, spheres, grid_cells, fit == "volume" ? ClumpFit::Volume : ClumpFit::Inscribed);
  std::vector<std::vector<double>> rows;
  std::vector<double> radii;
  for (const ClumpSphere& q : c.spheres) {
    rows.push_back({q.x.x(), q.x.y(), q.x.z(), q.radius});
    radii.push_back(q.radius);
  }
  const double v = s->volume();
  nlohmann::json j;
  j["shape"] = shapeReport(*s, describe(req));
  j["spheres"] = c.spheres.size();
  j["spheres_requested"] = spheres;
  j["radius_m"] = summaryStats(radii);
  j["grid_spacing_m"] = c.grid_spacing_m;
  j["union_volume_m3"] = c.union_volume_m3;
  j["union_volume_outside_shape_m3"] = c.union_outside_shape_m3;
  j["shape_grid_volume_m3"] = c.shape_grid_volume_m3;
  j["shape_volume_missed_m3"] = c.shape_missed_m3;
  j["fit"] = fit;
  j["fit_evaluations"] = c.fit_evaluations;
  // the clump's volume error: (union outside the shape + shape outside the union) / shape, on the grid
  j["symmetric_difference_relative"] = c.symmetricDifferenceRelative();
  j["volume_error_relative"] = (v - c.union_volume_m3) / v;  // of the shape's own volume
  j["volume_error_relative_grid"] = (c.shape_grid_volume_m3 - c.union_volume_m3) / c.shape_grid_volume_m3;
  std::filesystem::create_directories(out_dir);
  writeFileAtomic(std::filesystem::path(out_dir) / "clump.csv", formatCsv("x_m,y_m,z_m,radius_m", rows));
  writeFileAtomic(std::filesystem::path(out_dir) / "report.json", j.dump(2) + "\n");
  if (!quiet)
    std::fprintf(stderr, "ibond: %s: %zu spheres (%s), union volume %.4g m^3 = %.2f %% of the shape, symmetric difference "
                 "%.2f %% -> %s\n",
                 describe(req).c_str(), c.spheres.size(), fit.c_str(), c.union_volume_m3, 100 * c.union_volume_m3 / v,
                 100 * c.symmetricDifferenceRelative(),
                 out_dir.c_str());
  return 0;
}

}  // namespace ibond
