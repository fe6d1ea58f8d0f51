// Agglomerate CSV files (see csv.hpp).
#include "io/csv.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>

#include "core/errors.hpp"
#include "core/packing.hpp"
#include "io/atomic_file.hpp"

namespace ibond {

namespace fs = std::filesystem;

namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    out.push_back(trim(std::string_view(line).substr(start, comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

/// A CSV file split into fields, with the index of every required column.
class CsvFile {
 public:
  struct Row {
    int line;
    std::vector<std::string> fields;
  };

  /// `optional` columns are indexed when present (has()).
  CsvFile(const fs::path& path, const char* what, const std::vector<std::string>& required,
          const std::vector<std::string>& optional = {})
      : name_(path.string()) {
    std::ifstream in(path);
    std::error_code ec;
    if (!in || fs::is_directory(path, ec))
      throw InputError(fmt::format("{}: cannot open {} file ({})", name_, what,
                                   fs::exists(path, ec) ? "not a readable file" : "no such file"));
    std::string expected;
    for (const auto& c : required) expected += (expected.empty() ? "" : ",") + c;
    std::string text;
    bool have_header = false;
    for (int line = 1; std::getline(in, text); ++line) {
      if (line == 1 && text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // UTF-8 byte-order mark
      const std::string t = trim(text);
      if (t.empty() || t[0] == '#') continue;
      if (have_header) {
        rows_.push_back({line, split(t)});
        if (rows_.back().fields.size() != header_.size())
          fail(line, fmt::format("expected {} fields as in the header, got {}", header_.size(),
                                 rows_.back().fields.size()));
        continue;
      }
      have_header = true;
      header_ = split(t);
      for (std::size_t c = 0; c < header_.size(); ++c) {
        if (header_[c].empty()) fail(line, fmt::format("empty column name (column {})", c + 1));
        if (std::find(header_.begin(), header_.begin() + c, header_[c]) != header_.begin() + c)
          fail(line, fmt::format("duplicate column '{}'", header_[c]));
      }
      for (const auto& name : required) {
        auto it = std::find(header_.begin(), header_.end(), name);
        if (it == header_.end())
          fail(line, fmt::format("missing column '{}' (the header must contain {} in any order)", name, expected));
        column_[name] = static_cast<std::size_t>(it - header_.begin());
      }
      for (const auto& name : optional)
        if (auto it = std::find(header_.begin(), header_.end(), name); it != header_.end())
          column_[name] = static_cast<std::size_t>(it - header_.begin());
    }
    if (in.bad()) throw InputError(fmt::format("{}: read error", name_));
    if (!have_header) throw InputError(fmt::format("{}: empty file (expected a header line {})", name_, expected));
  }

  const std::string& name() const { return name_; }
  const std::vector<Row>& rows() const { return rows_; }
  bool has(const std::string& col) const { return column_.count(col) != 0; }

  [[noreturn]] void fail(int line, const std::string& problem) const {
    throw InputError(fmt::format("{}:{}: {}", name_, line, problem));
  }

  /// A finite real in column `col` of `row`.
  double real(const Row& row, const std::string& col) const {
    std::string_view s = field(row, col);
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size())
      fail(row.line, fmt::format("{}: '{}' is not a number", col, field(row, col)));
    if (!std::isfinite(v)) fail(row.line, fmt::format("{}: '{}' is not finite", col, field(row, col)));
    return v;
  }

  long id(const Row& row, const std::string& col) const {
    std::string_view s = field(row, col);
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    long v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size())
      fail(row.line, fmt::format("{}: '{}' is not an integer id", col, field(row, col)));
    return v;
  }

 private:
  const std::string& field(const Row& row, const std::string& col) const { return row.fields[column_.at(col)]; }

  std::string name_;
  std::vector<std::string> header_;
  std::map<std::string, std::size_t> column_;
  std::vector<Row> rows_;
};

}  // namespace

std::vector<Particle> readParticlesCsv(const fs::path& path) {
  const CsvFile csv(path, "particles", {"id", "x_m", "y_m", "z_m", "radius_m"});
  std::vector<Particle> out;
  std::map<long, int> first_line;  // id -> line
  for (const auto& row : csv.rows()) {
    Particle p;
    p.id = csv.id(row, "id");
    p.x = Vec3(csv.real(row, "x_m"), csv.real(row, "y_m"), csv.real(row, "z_m"));
    p.radius = csv.real(row, "radius_m");
    if (!(p.radius > 0)) csv.fail(row.line, fmt::format("radius_m: {} must be > 0 (allowed: (0, inf) m)", p.radius));
    if (auto [it, fresh] = first_line.emplace(p.id, row.line); !fresh)
      csv.fail(row.line, fmt::format("id: duplicate particle id {} (first on line {})", p.id, it->second));
    out.push_back(p);
  }
  if (out.empty()) throw InputError(fmt::format("{}: no particles (only a header)", csv.name()));
  return out;
}

void readClumpCsv(const fs::path& path, std::vector<Vec3>& centres, std::vector<double>& radii) {
  const CsvFile csv(path, "clump", {"x_m", "y_m", "z_m", "radius_m"});
  for (const auto& row : csv.rows()) {
    centres.emplace_back(csv.real(row, "x_m"), csv.real(row, "y_m"), csv.real(row, "z_m"));
    radii.push_back(csv.real(row, "radius_m"));
    if (!(radii.back() > 0))
      csv.fail(row.line, fmt::format("radius_m: {} must be > 0 (allowed: (0, inf) m)", radii.back()));
  }
  if (centres.empty()) throw InputError(fmt::format("{}: no member spheres (only a header)", csv.name()));
}

std::vector<BondSpec> readBondsCsv(const fs::path& path, const std::vector<Particle>& particles) {
  // optional per-bond values (all six or none; the yade_cohfrict model, types.hpp BondValues)
  static const std::vector<std::string> kValueColumns{"kn_N_per_m",     "ks_N_per_m",        "kr_Nm_per_rad",
                                                      "ktw_Nm_per_rad", "normal_strength_N", "shear_strength_N"};
  const CsvFile csv(path, "bonds", {"i", "j", "radius_m"}, kValueColumns);
  std::string missing;
  int present = 0;
  for (const auto& c : kValueColumns) csv.has(c) ? void(++present) : void(missing += (missing.empty() ? "" : ", ") + c);
  if (present > 0 && present < 6)
    throw InputError(fmt::format("{}: per-bond value columns incomplete: missing {} (give all six of {} or none)",
                                 csv.name(), missing, fmt::join(kValueColumns, ", ")));
  std::map<long, int> index;
  for (std::size_t k = 0; k < particles.size(); ++k) index.emplace(particles[k].id, static_cast<int>(k));
  std::vector<BondSpec> out;
  std::map<std::pair<int, int>, int> first_line;  // (min index, max index) -> line
  for (const auto& row : csv.rows()) {
    auto lookup = [&](const char* col) {
      const long id = csv.id(row, col);
      auto it = index.find(id);
      if (it == index.end()) csv.fail(row.line, fmt::format("{}: no particle with id {}", col, id));
      return it->second;
    };
    BondSpec b{lookup("i"), lookup("j"), csv.real(row, "radius_m")};
    const Particle& pi = particles[b.i];
    const Particle& pj = particles[b.j];
    if (b.i == b.j) csv.fail(row.line, fmt::format("i, j: self-bond of particle {}", pi.id));
    const double rmax = std::min(pi.radius, pj.radius);
    if (!(b.radius > 0) || b.radius > rmax)
      csv.fail(row.line, fmt::format("radius_m: {} {} for the bond of particles {} and {} (allowed: (0, {}] m, "
                                     "i.e. up to min(r_i, r_j))",
                                     b.radius, b.radius > 0 ? "is larger than min(r_i, r_j)" : "must be > 0", pi.id,
                                     pj.id, rmax));
    if (auto [it, fresh] = first_line.emplace(std::minmax(b.i, b.j), row.line); !fresh)
      csv.fail(row.line,
               fmt::format("duplicate bond between particles {} and {} (first on line {})", pi.id, pj.id, it->second));
    if (present == 6) {
      double v[6];
      for (int k = 0; k < 6; ++k)
        if (!((v[k] = csv.real(row, kValueColumns[k])) > 0))
          csv.fail(row.line, fmt::format("{}: {} must be > 0 (allowed: (0, inf))", kValueColumns[k], v[k]));
      b.values = BondValues{v[0], v[1], v[2], v[3], v[4], v[5]};
    }
    out.push_back(b);
  }
  return out;
}

void validateAgglomerate(const Agglomerate& a, double overlap_tolerance, const std::string& where) {
  const auto& p = a.particles;
  if (p.empty()) throw InputError(fmt::format("{}: empty agglomerate (no particles)", where));
  const int n = static_cast<int>(p.size());
  for (const BondSpec& b : a.bonds)
    if (b.i < 0 || b.j < 0 || b.i >= n || b.j >= n || b.i == b.j || !(b.radius > 0))
      throw InputError(fmt::format("{}: invalid bond ({}, {}) with radius {}", where, b.i, b.j, b.radius));
  std::optional<std::pair<int, int>> worst;
  double worst_rel = 0;
  int count = 0;
  for (const auto& [i, j] : pairsWithGapBelow(p, 0.0)) {
    const double rmin = std::min(p[i].radius, p[j].radius);
    const double rel = (p[i].radius + p[j].radius - (p[j].x - p[i].x).norm()) / rmin;
    if (rel <= overlap_tolerance) continue;
    ++count;
    if (!worst || rel > worst_rel) worst = std::pair{i, j}, worst_rel = rel;
  }
  if (worst) {
    const auto [i, j] = *worst;
    throw InputError(fmt::format(
        "{}: particles {} and {} overlap by {:.4g} m = {:.4g} min(r_i, r_j) (allowed: agglomerate.overlap_tolerance "
        "= {}); {} pair(s) overlap more than allowed",
        where, p[i].id, p[j].id, worst_rel * std::min(p[i].radius, p[j].radius), worst_rel, overlap_tolerance,
        count));
  }
}

std::string formatCsv(const std::string& header_line, const std::vector<std::vector<double>>& rows) {
  std::string out = header_line + "\n";
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) fmt::format_to(std::back_inserter(out), "{}{:.17g}", c ? "," : "", row[c]);
    out += "\n";
  }
  return out;
}

void writeCsvAtomic(const fs::path& path, const std::string& header_line, const std::vector<std::vector<double>>& rows) {
  writeFileAtomic(path, formatCsv(header_line, rows));
}

std::string particlesCsvText(const std::vector<Particle>& particles) {
  std::string out = "id,x_m,y_m,z_m,radius_m\n";
  for (const Particle& p : particles)
    fmt::format_to(std::back_inserter(out), "{},{:.17g},{:.17g},{:.17g},{:.17g}\n", p.id, p.x.x(), p.x.y(), p.x.z(),
                   p.radius);
  return out;
}

std::string bondsCsvText(const Agglomerate& a) {
  std::string out = "i,j,radius_m\n";
  for (const BondSpec& b : a.bonds)
    fmt::format_to(std::back_inserter(out), "{},{},{:.17g}\n", a.particles[b.i].id, a.particles[b.j].id, b.radius);
  return out;
}

}  // namespace ibond
