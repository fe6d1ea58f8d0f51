// What built this binary, for `ibond --version` and the provenance block of solver_stats.json (io/outputs.cpp):
// the project version, the git commit of the source tree at build time (git_dirty: tracked files differed from
// it) and the CMake build type. Defined in the build tree by scripts/build_info.cmake, regenerated at every build.
#pragma once
#include <string>

namespace ibond {

struct BuildInfo {
  const char* version;     ///< project(ibond VERSION ...) in CMakeLists.txt
  const char* git_commit;  ///< full hash, or "unknown" (no git, or not a repository)
  bool git_dirty;          ///< tracked files differed from git_commit when it was built
  const char* build_type;  ///< CMAKE_BUILD_TYPE
};

const BuildInfo& buildInfo();

/// "ibond 0.1.0 (git 0123456789ab, modified; Release)": the version line of `ibond --version`.
std::string versionLine();

}  // namespace ibond
