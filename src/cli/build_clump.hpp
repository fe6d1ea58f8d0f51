// `ibond build-clump`: multi-sphere approximation of a shape (geometry/clump_builder.hpp) -> clump.csv
// (x_m,y_m,z_m,radius_m) and report.json (volume error of the approximation) in --out.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "cli/shape_options.hpp"

namespace ibond {

struct BuildClumpCommand : ShapeCommand {
  int spheres = 10;
  int grid_cells = 100;
  std::string fit = "volume";

  void add(CLI::App& parent);
  int run() const;  ///< throws InputError for bad input (nothing written then)
};

}  // namespace ibond
