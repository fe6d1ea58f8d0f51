// `ibond run --set section.key=value`: a case key replaced (or added) from the command line, checked like the
// file's own keys (io/case.hpp CaseOverride). The value is a number when it parses completely as one, otherwise a
// string (e.g. --set bond.model=elastic). The driver scripts of the case library use it for parameter series.
#pragma once
#include <string>
#include <vector>

#include "io/case.hpp"

namespace ibond {

/// Throws InputError naming --set for an argument without '=' or an empty key or value.
std::vector<CaseOverride> parseSetOverrides(const std::vector<std::string>& args);

}  // namespace ibond
