// `ibond build-agglomerate`: shape -> packing -> gap-rule bonds -> largest cluster -> particles.csv,
// bonds.csv, report.json in --out (see build_agglomerate.hpp).
#include "cli/build_agglomerate.hpp"

#include <cstdio>
#include <filesystem>

#include "io/agglomerate_report.hpp"

namespace ibond {

void BuildAgglomerateCommand::add(CLI::App& parent) {
  addSubcommand(parent, "build-agglomerate",
                "pack primary spheres into a shape (STL, voxels, analytic), bond them by the gap rule and write "
                "particles.csv, bonds.csv, report.json");
  app->add_option("--primary-radius,--primary-radius-m", params.primary_radius_m, "mean primary radius r [m]")
      ->required();
  app->add_option("--radius-spread", params.radius_spread, "radii uniform in r (1 +- S), 0 <= S < 1 (default 0.2)");
  app->add_option("--porosity", params.porosity, "target porosity P, 0.36 <= P < 1 (default 0.45)");
  app->add_option("--bond-radius-ratio", params.bond_radius_ratio, "bond radius Q min(r_i, r_j), 0 < Q <= 1 (default 0.5)");
  app->add_option("--bond-gap-ratio", params.bond_gap_ratio,
                  "bond when the surface gap < G (r_i + r_j), 0 <= G <= 1 (default 0.05)");
  app->add_option("--seed", params.seed, "random seed (default 1)");
}

int BuildAgglomerateCommand::run() const {
  const ShapeRequest req = shape.request(*app);
  const auto s = makeShape(req);
  const BuildResult r = buildAgglomerate(*s, params);
  const nlohmann::json report = agglomerateReport(*s, describe(req), params, r);
  writeBuiltAgglomerate(out_dir, r.agglomerate, report);
  if (!quiet)
    std::fprintf(stderr,
                 "ibond: %s: %ld particles (%ld removed outside the largest cluster), %ld bonds, porosity %.4f, "
                 "coordination number %.3f -> %s\n",
                 describe(req).c_str(), report["particles"].get<long>(),
                 report["cluster_filter"]["removed_particles"].get<long>(), report["bonds"].get<long>(),
                 report["porosity"].get<double>(), report["coordination_number"].get<double>(), out_dir.c_str());
  return 0;
}

}  // namespace ibond
