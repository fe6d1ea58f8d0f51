// --set section.key=value (set_option.hpp).
#include "io/set_option.hpp"

#include <cstdlib>

#include "core/errors.hpp"

namespace ibond {

std::vector<CaseOverride> parseSetOverrides(const std::vector<std::string>& args) {
  std::vector<CaseOverride> out;
  for (const std::string& a : args) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
      throw InputError("--set '" + a + "': expected section.key=value (e.g. --set bond.youngs_modulus_Pa=2e9)");
    const std::string key = a.substr(0, eq), value = a.substr(eq + 1);
    char* end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    CaseOverride o;
    o.key = key;
    o.origin = "--set " + a;
    if (end && *end == '\0')
      o.value = x;
    else
      o.value = value;
    out.push_back(o);
  }
  return out;
}

}  // namespace ibond
