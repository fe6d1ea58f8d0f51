// STL files (binary and ASCII): reading into a checked TriangleMesh, and writing (binary / ASCII text).
// STL carries no unit: coordinates are multiplied by unit_m (metres per file unit; 1 = the file is in m).
// Binary is recognised by its size (84 + 50 n bytes, n the triangle count at byte 80), else the file must
// start with "solid" (ASCII). The stored facet normals are ignored; orientation comes from the vertex order.
#pragma once
#include <filesystem>
#include <string>

#include "geometry/triangle_mesh.hpp"

namespace ibond {

/// Reads, welds and checks (checkClosedOutward) the mesh. Throws InputError naming the file and the problem
/// (unreadable, truncated, syntax error with line number, non-finite coordinate, open / flipped mesh).
TriangleMesh readStl(const std::filesystem::path& path, double unit_m = 1.0);

/// Binary STL bytes (float32 coordinates in file units = metres / unit_m) and ASCII STL text of a mesh.
std::string stlBinaryBytes(const TriangleMesh& m, double unit_m = 1.0);
std::string stlAsciiText(const TriangleMesh& m, double unit_m = 1.0);

}  // namespace ibond
