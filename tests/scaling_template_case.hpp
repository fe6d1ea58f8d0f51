// The scaling benchmark's template (scripts/bench_scaling.toml) grown to N primary particles, as scripts/bench's
// scaling variant sets it: agglomerate radius 50 um (N/150)^(1/3), pin radius 30 um (N/150)^(1/3), preload
// 0.05 um (N/150)^(1/3) (the template's header), so that every N is the same test. Used by the kernel benchmarks
// and the tests that need a large agglomerate in its start state. Lengths in m.
#pragma once
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "io/case.hpp"

namespace ibond {

/// The template's case with N particles; `origin` names the caller in the case's override records.
inline Case scalingTemplateCase(int n, const std::string& origin) {
  const double s = std::cbrt(n / 150.0);
  const std::vector<CaseOverride> o = {{"agglomerate.generate.count", double(n), origin},
                                       {"agglomerate.generate.radius_m", 50e-6 * s, origin},
                                       {"pin.radius_m", 30e-6 * s, origin},
                                       {"plate.preload_displacement_m", 0.05e-6 * s, origin}};
  return readCase(std::filesystem::path(IBOND_SOURCE_DIR) / "scripts" / "bench_scaling.toml", o);
}

}  // namespace ibond
