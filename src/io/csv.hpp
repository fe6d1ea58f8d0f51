// Agglomerate CSV files (particles.csv, bonds.csv): reading with full validation, and writing.
//
//   particles.csv   header with (at least) id,x_m,y_m,z_m,radius_m in any order; extra columns are ignored
//   bonds.csv       header with (at least) i,j,radius_m; i and j are particle ids (not row numbers)
//
// Comma-separated, no quoting; blank lines and lines starting with '#' are skipped; fields are trimmed.
// Every error is an InputError "<file>:<line>: <column>: <problem>" (or "<file>: <problem>" for the file).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace ibond {

/// Errors: missing or empty file, missing column, wrong number of fields, non-numeric or non-finite value,
/// non-integer id, radius <= 0, duplicate id, no particle rows.
std::vector<Particle> readParticlesCsv(const std::filesystem::path& path);

/// clump.csv (multi-sphere clump members): header with x_m,y_m,z_m,radius_m. Errors as readParticlesCsv (no ids).
void readClumpCsv(const std::filesystem::path& path, std::vector<Vec3>& centres, std::vector<double>& radii);

/// Maps ids to indices into `particles`. Errors: unknown id, self-bond (i == j), duplicate bond (either
/// order), radius <= 0 or larger than min(r_i, r_j). A header-only file gives no bonds.
std::vector<BondSpec> readBondsCsv(const std::filesystem::path& path, const std::vector<Particle>& particles);

/// Rejects an empty agglomerate, bonds with bad indices, and any particle pair whose overlap
/// r_i + r_j - |x_j - x_i| exceeds overlap_tolerance * min(r_i, r_j) (names both ids). `where` prefixes messages.
void validateAgglomerate(const Agglomerate& a, double overlap_tolerance, const std::string& where);

/// CSV text: the header line, then one line per row, numbers as "{:.17g}" (exact round trip).
std::string formatCsv(const std::string& header_line, const std::vector<std::vector<double>>& rows);
/// formatCsv + writeFileAtomic (io/atomic_file.hpp).
void writeCsvAtomic(const std::filesystem::path& path, const std::string& header_line,
                    const std::vector<std::vector<double>>& rows);

/// "id,x_m,y_m,z_m,radius_m" file text (readable by readParticlesCsv).
std::string particlesCsvText(const std::vector<Particle>& particles);
/// "i,j,radius_m" file text with particle ids (readable by readBondsCsv).
std::string bondsCsvText(const Agglomerate& a);

}  // namespace ibond
