// Provenance of the outputs (core/build_info.hpp, io/outputs.cpp provenance(); solver_stats.json "ibond").
// The commit is the 40-hex-digit hash of the source tree at build time (or "unknown" outside a git repository), the
// version line starts with the project version, and the SUNDIALS version compiled in (sundials_config.h) is the
// one the linked library reports at run time (SUNDIALSGetVersion): a header/library mismatch would show here.
#include <gtest/gtest.h>

#include <sundials/sundials_version.h>

#include <algorithm>
#include <string>

#include "core/build_info.hpp"
#include "io/outputs.hpp"

namespace ibond {
namespace {

TEST(Provenance, NamesVersionCommitAndLibraries) {
  const BuildInfo& b = buildInfo();
  const std::string commit = b.git_commit;
  EXPECT_TRUE(commit == "unknown" ||
              (commit.size() == 40 && std::all_of(commit.begin(), commit.end(), [](char c) {
                 return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
               })))
      << commit;
  EXPECT_EQ(versionLine().rfind(std::string("ibond ") + b.version + " (git ", 0), 0u) << versionLine();
  const nlohmann::json p = provenance();
  EXPECT_EQ(p["git_commit"], commit);
  EXPECT_EQ(p["version"], b.version);
  char runtime[64];
  ASSERT_EQ(SUNDIALSGetVersion(runtime, sizeof runtime), 0);
  EXPECT_EQ(p["sundials"], std::string(runtime));
  EXPECT_FALSE(p["suitesparse"].get<std::string>().empty());
}

}  // namespace
}  // namespace ibond
