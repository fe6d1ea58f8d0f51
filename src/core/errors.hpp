// Error types. InputError carries a message that names the file, line and key at fault;
// the CLI prints it and exits with status 2 (bad input) — see src/cli/main.cpp.
#pragma once
#include <stdexcept>
#include <string>

namespace ibond {

/// Bad user input (case file, CSV, command line). The message names file, line, key and allowed range.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A solver failure (CVODE/KLU return flag, non-convergence). The message carries the library's own text.
struct SolverError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ibond
