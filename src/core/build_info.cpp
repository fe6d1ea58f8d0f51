// The version line of the build information (build_info.hpp; buildInfo() itself is generated).
#include "core/build_info.hpp"

#include <fmt/format.h>

namespace ibond {

std::string versionLine() {
  const BuildInfo& b = buildInfo();
  const std::string commit = std::string(b.git_commit).substr(0, 12);
  return fmt::format("ibond {} (git {}{}; {})", b.version, commit, b.git_dirty ? ", modified" : "", b.build_type);
}

}  // namespace ibond
