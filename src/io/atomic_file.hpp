// Atomic file output: a reader (or a crash) never sees a half-written result file.
#pragma once
#include <filesystem>
#include <string>

namespace ibond {

/// Writes `content` to "<path>.tmp.<pid>" in the same directory, flushes and closes it, checks the stream,
/// then renames it over `path` (atomic on POSIX within one file system). The directory must exist.
/// Throws std::runtime_error naming the path on any failure; the temporary file is removed then.
void writeFileAtomic(const std::filesystem::path& path, const std::string& content);

}  // namespace ibond
