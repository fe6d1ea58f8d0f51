// The shape options of the build subcommands (shape_options.hpp).
#include "cli/shape_options.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "core/errors.hpp"

namespace ibond {
namespace {

/// "a,b,c" -> exactly `count` finite numbers, else InputError naming the option and the expected form.
std::vector<double> numberList(const std::string& option, const std::string& text, int count, const std::string& form) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      throw InputError(fmt::format("{} '{}': '{}' is not a finite number (expected {})", option, text, item, form));
    v.push_back(x);
  }
  if (static_cast<int>(v.size()) != count)
    throw InputError(fmt::format("{} '{}': {} values given, expected {} ({})", option, text, v.size(), count, form));
  return v;
}

}  // namespace

void ShapeOptions::add(CLI::App& app) {
  app.add_option("--shape", stl, "closed STL surface (binary or ASCII), coordinates x --stl-unit-m");
  app.add_option("--stl-unit-m", stl_unit_m, "metres per STL coordinate unit (default 1: the file is in m)");
  app.add_option("--voxels", voxels, "raw voxel image (8 or 16 bit unsigned, little-endian, x fastest, no header)");
  app.add_option("--dims", dims, "voxel image size NX,NY,NZ (with --voxels)");
  app.add_option("--voxel-size,--voxel-size-m", voxel_size_m, "voxel edge [m] (with --voxels)");
  app.add_option("--threshold", threshold, "solid when voxel value >= T (with --voxels; default 128)");
  app.add_option("--bits", bits, "bits per voxel, 8 or 16 (with --voxels; default 8)");
  app.add_option("--sphere", sphere, "sphere of radius R [m]");
  app.add_option("--ellipsoid", ellipsoid, "ellipsoid with semi-axes A,B,C [m]");
  app.add_option("--superquadric", superquadric, "superellipsoid A,B,C,E1,E2: semi-axes [m], exponents (0.1..4)");
}

ShapeRequest ShapeOptions::request(const CLI::App& app) const {
  const char* sources[] = {"--shape", "--voxels", "--sphere", "--ellipsoid", "--superquadric"};
  std::vector<std::string> given;
  for (const char* s : sources)
    if (app.count(s) > 0) given.push_back(s);
  if (given.size() != 1)
    throw InputError(fmt::format("give exactly one shape: --shape FILE.stl, --voxels FILE.raw, --sphere R, "
                                 "--ellipsoid A,B,C or --superquadric A,B,C,E1,E2 (got {}{}{})",
                                 given.size(), given.empty() ? "" : ": ", fmt::join(given, ", ")));
  ShapeRequest r;
  if (given[0] != "--voxels")
    for (const char* v : {"--dims", "--voxel-size", "--threshold", "--bits"})
      if (app.count(v) > 0) throw InputError(fmt::format("{} is only allowed with --voxels", v));
  if (given[0] != "--shape" && app.count("--stl-unit-m") > 0)
    throw InputError("--stl-unit-m is only allowed with --shape");
  if (given[0] == "--shape") {
    r.kind = ShapeRequest::Kind::Stl;
    r.path = stl;
    r.stl_unit_m = stl_unit_m;
  } else if (given[0] == "--voxels") {
    r.kind = ShapeRequest::Kind::Voxels;
    r.path = voxels;
    for (const char* v : {"--dims", "--voxel-size"})
      if (app.count(v) == 0) throw InputError(fmt::format("--voxels needs {}", v));
    const auto d = numberList("--dims", dims, 3, "three integers NX,NY,NZ");
    for (int k = 0; k < 3; ++k) {
      if (d[k] != std::floor(d[k]) || d[k] < 1 || d[k] > 4096)
        throw InputError(fmt::format("--dims '{}': {} is out of range (allowed: integers 1 .. 4096)", dims, d[k]));
      r.dims[k] = static_cast<int>(d[k]);
    }
    r.voxel_size_m = voxel_size_m;
    r.threshold = threshold;
    r.bits = bits;
  } else {
    const int count = given[0] == "--sphere" ? 1 : given[0] == "--ellipsoid" ? 3 : 5;
    const std::string& text = given[0] == "--sphere" ? sphere : given[0] == "--ellipsoid" ? ellipsoid : superquadric;
    const char* form = count == 1 ? "R in m" : count == 3 ? "semi-axes A,B,C in m" : "A,B,C in m, E1,E2";
    const auto v = numberList(given[0], text, count, form);
    std::copy(v.begin(), v.end(), r.numbers.begin());
    r.kind = count == 1 ? ShapeRequest::Kind::Sphere
             : count == 3 ? ShapeRequest::Kind::Ellipsoid
                          : ShapeRequest::Kind::Superquadric;
  }
  return r;
}

CLI::App& ShapeCommand::addSubcommand(CLI::App& parent, const std::string& name, const std::string& description) {
  app = parent.add_subcommand(name, description);
  shape.add(*app);
  app->add_option("--out", out_dir, "output directory (created; files written atomically)")->required();
  app->add_flag("--quiet", quiet, "no summary on stderr");
  return *app;
}

}  // namespace ibond
