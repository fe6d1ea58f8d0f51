// STL reading (binary / ASCII, with line-numbered errors) and writing; see stl_io.hpp.
#include "geometry/stl_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/errors.hpp"

namespace ibond {
namespace {

using Soup = std::vector<std::array<Vec3, 3>>;

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open STL file");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Vec3 checked(const Vec3& v, const std::filesystem::path& path, const std::string& where, double unit_m) {
  if (!v.allFinite()) throw InputError(fmt::format("{}: {}: non-finite vertex coordinate", path.string(), where));
  return unit_m * v;
}

Soup parseBinary(const std::string& bytes, const std::filesystem::path& path, double unit_m) {
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  Soup soup(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = bytes.data() + 84 + 50 * static_cast<size_t>(t);
    for (int k = 0; k < 3; ++k) {
      float f[3];
      std::memcpy(f, rec + 12 + 12 * k, 12);
      soup[t][k] = checked(Vec3(f[0], f[1], f[2]), path, fmt::format("triangle {}", t + 1), unit_m);
    }
  }
  return soup;
}

/// ASCII: "solid name / facet normal nx ny nz / outer loop / vertex x y z (3x) / endloop / endfacet / endsolid".
Soup parseAscii(const std::string& text, const std::filesystem::path& path, double unit_m) {
  std::istringstream in(text);
  std::string line;
  Soup soup;
  std::array<Vec3, 3> tri;
  int line_no = 0, vertices = 0;
  bool in_facet = false;
  const auto fail = [&](const std::string& problem) {
    throw InputError(fmt::format("{}:{}: {}", path.string(), line_no, problem));
  };
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word)) continue;
    if (word == "solid" || word == "endsolid" || word == "outer" || word == "endloop") continue;
    if (word == "facet") {
      if (in_facet) fail("'facet' before 'endfacet'");
      in_facet = true;
      vertices = 0;
    } else if (word == "vertex") {
      if (!in_facet) fail("'vertex' outside a facet");
      if (vertices == 3) fail("more than 3 vertices in a facet");
      std::string xs[3];
      if (!(ls >> xs[0] >> xs[1] >> xs[2])) fail("'vertex' needs three coordinates");
      Vec3 v;
      for (int k = 0; k < 3; ++k) {
        char* end = nullptr;
        v[k] = std::strtod(xs[k].c_str(), &end);
        if (end == xs[k].c_str() || *end != '\0') fail("'" + xs[k] + "' is not a number");
      }
      tri[vertices++] = checked(v, path, fmt::format("line {}", line_no), unit_m);
    } else if (word == "endfacet") {
      if (!in_facet || vertices != 3) fail("a facet needs exactly 3 vertices");
      soup.push_back(tri);
      in_facet = false;
    } else {
      fail("unknown keyword '" + word + "' (allowed: solid, facet, outer, vertex, endloop, endfacet, endsolid)");
    }
  }
  if (in_facet) fail("file ends inside a facet");
  return soup;
}

}  // namespace

TriangleMesh readStl(const std::filesystem::path& path, double unit_m) {
  if (!(std::isfinite(unit_m) && unit_m > 0))
    throw InputError(fmt::format("{}: STL unit {} m is out of range (allowed: finite and > 0)", path.string(), unit_m));
  const std::string bytes = slurp(path);
  Soup soup;
  std::uint32_t n = 0;
  if (bytes.size() >= 84) std::memcpy(&n, bytes.data() + 80, 4);
  if (bytes.size() >= 84 && bytes.size() == 84 + 50 * static_cast<size_t>(n)) {
    soup = parseBinary(bytes, path, unit_m);
  } else if (bytes.rfind("solid", 0) == 0) {
    soup = parseAscii(bytes, path, unit_m);
  } else {
    throw InputError(fmt::format("{}: not an STL file: {} bytes, neither binary (84 + 50 n bytes, n = {} from the "
                                 "header) nor ASCII (starting with 'solid')",
                                 path.string(), bytes.size(), n));
  }
  TriangleMesh m = weldSoup(soup);
  checkClosedOutward(m, path.string());
  return m;
}

std::string stlBinaryBytes(const TriangleMesh& m, double unit_m) {
  std::string out(84 + 50 * m.triangles.size(), '\0');
  const char header[] = "binary STL written by ibond";
  std::memcpy(out.data(), header, sizeof header);
  const auto n = static_cast<std::uint32_t>(m.triangles.size());
  std::memcpy(out.data() + 80, &n, 4);
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const Vec3 a = m.vertices[tri[0]], b = m.vertices[tri[1]], c = m.vertices[tri[2]];
    const Vec3 normal = (b - a).cross(c - a).normalized();
    float f[12];
    for (int k = 0; k < 3; ++k) {
      f[k] = static_cast<float>(normal[k]);
      for (int v = 0; v < 3; ++v) f[3 + 3 * v + k] = static_cast<float>(m.vertices[tri[v]][k] / unit_m);
    }
    std::memcpy(out.data() + 84 + 50 * t, f, sizeof f);
  }
  return out;
}

std::string stlAsciiText(const TriangleMesh& m, double unit_m) {
  std::string out = "solid ibond\n";
  for (const auto& tri : m.triangles) {
    const Vec3 a = m.vertices[tri[0]], b = m.vertices[tri[1]], c = m.vertices[tri[2]];
    const Vec3 normal = (b - a).cross(c - a).normalized();
    out += fmt::format("facet normal {:.9g} {:.9g} {:.9g}\n outer loop\n", normal.x(), normal.y(), normal.z());
    for (int v = 0; v < 3; ++v) {
      // float precision, so that the ASCII and binary files of a mesh hold the same coordinates
      const Vec3 p = m.vertices[tri[v]] / unit_m;
      out += fmt::format("  vertex {:.9g} {:.9g} {:.9g}\n", static_cast<float>(p.x()), static_cast<float>(p.y()),
                         static_cast<float>(p.z()));
    }
    out += " endloop\nendfacet\n";
  }
  return out + "endsolid ibond\n";
}

}  // namespace ibond
