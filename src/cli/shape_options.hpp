// Command-line options naming a shape (--shape / --voxels ... / --sphere / --ellipsoid / --superquadric),
// shared by `ibond build-agglomerate` and `ibond build-clump`, their conversion to a ShapeRequest, and the
// common skeleton of those subcommands (shape options, --out, --quiet).
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "geometry/shape_source.hpp"

namespace ibond {

struct ShapeOptions {
  std::string stl, voxels, dims, sphere, ellipsoid, superquadric;
  double stl_unit_m = 1, voxel_size_m = 0;
  int threshold = 128, bits = 8;

  void add(CLI::App& app);
  /// Exactly one source; voxel options only with --voxels; numbers parsed. Throws InputError naming the option.
  ShapeRequest request(const CLI::App& app) const;
};

/// A subcommand that reads a shape and writes files into --out.
struct ShapeCommand {
  ShapeOptions shape;
  std::string out_dir;
  bool quiet = false;
  CLI::App* app = nullptr;

  /// Adds the subcommand `name` with the shape options, --out (required) and --quiet; returns it.
  CLI::App& addSubcommand(CLI::App& parent, const std::string& name, const std::string& description);
};

}  // namespace ibond
