// `ibond build-agglomerate`: options and run (geometry/agglomerate_builder.hpp, io/agglomerate_report.hpp).
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "cli/shape_options.hpp"
#include "geometry/agglomerate_builder.hpp"

namespace ibond {

struct BuildAgglomerateCommand : ShapeCommand {
  BuildParams params;

  void add(CLI::App& parent);
  int run() const;  ///< throws InputError for bad input (nothing written then)
};

}  // namespace ibond
