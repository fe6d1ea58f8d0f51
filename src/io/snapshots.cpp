// Particle snapshots as VTK XML PolyData and a ParaView collection (snapshots.hpp).
#include "io/snapshots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <system_error>

#include "core/union_find.hpp"
#include "io/atomic_file.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace fs = std::filesystem;

namespace {

std::string snapshotName(std::size_t n) { return fmt::format("particles_{:06d}.vtp", n); }

/// One inline ASCII DataArray (values separated by spaces).
template <class T>
std::string dataArray(const char* type, const char* name, int components, const std::vector<T>& values,
                      const char* format) {
  std::string s = fmt::format("        <DataArray type=\"{}\" Name=\"{}\"", type, name);
  if (components > 1) s += fmt::format(" NumberOfComponents=\"{}\"", components);
  s += " format=\"ascii\">\n         ";
  for (const T& v : values) s += fmt::format(fmt::runtime(format), v);
  s += "\n        </DataArray>\n";
  return s;
}

/// Removes the files of an earlier run's snapshots that this run does not write (index >= keep).
void removeStaleSnapshots(const fs::path& dir, std::size_t keep) {
  const fs::path sub = dir / "snapshots";
  std::error_code ec;
  if (!fs::is_directory(sub, ec)) return;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(sub)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("particles_", 0) != 0 || entry.path().extension() != ".vtp") continue;
    const std::string digits = name.substr(10, name.size() - 14);
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    if (digits.size() > 18 || std::stoull(digits) >= keep) stale.push_back(entry.path());  // (no overflow)
  }
  for (const fs::path& p : stale) fs::remove(p);
  if (keep == 0 && fs::is_empty(sub, ec)) fs::remove(sub, ec);
}

}  // namespace

std::vector<int> snapshotFragments(const Snapshot& s, int num_particles) {
  UnionFind uf(num_particles);
  for (const auto& [i, j] : s.bonds) uf.join(i, j);
  // sizes in bodies: a clump's members share their body, which counts once
  std::vector<int> size(num_particles, 0), first(num_particles, num_particles);
  std::vector<char> counted(num_particles, 0);
  for (int p : s.particles) {
    if (counted[p]) continue;
    counted[p] = 1;
    const int r = uf.find(p);
    ++size[r];
    first[r] = std::min(first[r], p);
  }
  std::vector<int> roots;
  for (int p = 0; p < num_particles; ++p)
    if (counted[p] && uf.find(p) == p) roots.push_back(p);
  std::sort(roots.begin(), roots.end(), [&](int a, int b) {
    return size[a] != size[b] ? size[a] > size[b] : first[a] < first[b];
  });
  std::vector<int> label(num_particles, -1);
  for (std::size_t k = 0; k < roots.size(); ++k) label[roots[k]] = static_cast<int>(k);
  std::vector<int> out;
  out.reserve(s.particles.size());
  for (int p : s.particles) out.push_back(label[uf.find(p)]);
  return out;
}

std::string snapshotVtp(const System& sys, const Snapshot& s) {
  const int np = sys.numParticles();
  const std::size_t n = s.particles.size();
  std::vector<long> point_of(np, -1);  // particle index -> point index (bonded particles: one sphere each)
  std::vector<int> bonds_of_particle(np, 0);
  for (std::size_t k = 0; k < n; ++k) point_of[s.particles[k]] = static_cast<long>(k);
  std::vector<long> lines, line_offsets, verts(n), vert_offsets(n);
  for (const auto& [i, j] : s.bonds) {
    if (point_of[i] < 0 || point_of[j] < 0)  // a removed particle's bonds are broken or retired with it
      throw std::logic_error(fmt::format("snapshot at t = {} s: an intact bond joins a removed particle", s.t));
    lines.push_back(point_of[i]);
    lines.push_back(point_of[j]);
    line_offsets.push_back(static_cast<long>(lines.size()));
    ++bonds_of_particle[i];
    ++bonds_of_particle[j];
  }
  std::iota(verts.begin(), verts.end(), 0L);
  std::iota(vert_offsets.begin(), vert_offsets.end(), 1L);
  std::vector<long> ids;
  std::vector<int> bonds_of;
  for (int p : s.particles) ids.push_back(sys.particleIds()[p]), bonds_of.push_back(bonds_of_particle[p]);
  std::string x = "<?xml version=\"1.0\"?>\n";
  x += "<!-- ibond particle snapshot, SI units: positions and radius_m in m, time_s in s (README \"Outputs\") -->\n";
  x += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  x += "  <PolyData>\n    <FieldData>\n";
  // Field data arrays need their tuple count (VTK reads them as empty without it).
  for (const auto& [name, v] : {std::pair{"time_s", s.t}, std::pair{"plate_displacement_m", s.plate_displacement_m},
                                std::pair{"plate_z_m", s.plate_z_m}, std::pair{"pin_top_z_m", s.pin_top_z_m},
                                std::pair{"pin_radius_m", sys.pin().radius_m},
                                std::pair{"pin_center_x_m", sys.pin().center_x_m},
                                std::pair{"pin_center_y_m", sys.pin().center_y_m}})
    x += fmt::format("      <DataArray type=\"Float64\" Name=\"{}\" NumberOfTuples=\"1\" format=\"ascii\">{:.17g}"
                     "</DataArray>\n", name, v);
  x += "    </FieldData>\n";
  x += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
                   "NumberOfPolys=\"0\">\n",
                   n, n, s.bonds.size());
  x += "      <PointData Scalars=\"radius_m\">\n";
  x += dataArray("Int64", "id", 1, ids, "{} ");
  x += dataArray("Float64", "radius_m", 1, s.radii, "{:.17g} ");
  x += dataArray("Int32", "bonds", 1, bonds_of, "{} ");
  x += dataArray("Int32", "fragment", 1, snapshotFragments(s, np), "{} ");
  x += "      </PointData>\n      <Points>\n";
  x += dataArray("Float64", "position_m", 3, s.positions, "{:.17g} ");
  x += "      </Points>\n      <Verts>\n";
  x += dataArray("Int64", "connectivity", 1, verts, "{} ");
  x += dataArray("Int64", "offsets", 1, vert_offsets, "{} ");
  x += "      </Verts>\n      <Lines>\n";
  x += dataArray("Int64", "connectivity", 1, lines, "{} ");
  x += dataArray("Int64", "offsets", 1, line_offsets, "{} ");
  x += "      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return x;
}

void writeSnapshots(const fs::path& dir, const System& sys, const std::vector<Snapshot>& snapshots) {
  if (snapshots.empty()) {
    std::error_code ec;
    fs::remove(dir / "snapshots.pvd", ec);
    removeStaleSnapshots(dir, 0);
    return;
  }
  fs::create_directories(dir / "snapshots");
  std::string pvd = "<?xml version=\"1.0\"?>\n";
  pvd += "<!-- ibond particle snapshots: timestep in s (README \"Outputs\") -->\n";
  pvd += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (std::size_t n = 0; n < snapshots.size(); ++n) {
    writeFileAtomic(dir / "snapshots" / snapshotName(n), snapshotVtp(sys, snapshots[n]));
    pvd += fmt::format("    <DataSet timestep=\"{:.17g}\" part=\"0\" file=\"snapshots/{}\"/>\n", snapshots[n].t,
                       snapshotName(n));
  }
  pvd += "  </Collection>\n</VTKFile>\n";
  writeFileAtomic(dir / "snapshots.pvd", pvd);
  removeStaleSnapshots(dir, snapshots.size());
}

}  // namespace ibond
