// The model table: every bond and contact model of ibond, by name, with its named parameters.
// The case reader validates [bond] / [contact] sections against this table and `ibond models` prints it,
// so the two can never disagree. One file per model in models/ defines its ModelSpec; registry.cpp lists them.
#pragma once
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ibond {

struct ParamSpec {
  std::string name;          ///< key in the case file, e.g. "youngs_modulus_Pa" (unit in the name)
  std::string unit;          ///< SI unit, "1" for dimensionless
  double default_value;      ///< used when the key is absent; NaN means "required"
  double min;                ///< allowed range [min, max] (or (min, max] when min_exclusive)
  double max;
  bool min_exclusive;
  std::string description;
  bool max_exclusive = false;  ///< (.., max) instead of (.., max]
  bool optional = false;       ///< no default: absent from ModelParams::values unless given (see ModelParams::has)
  bool required() const { return default_value != default_value && !optional; }
};

struct ModelSpec {
  std::string kind;     ///< "bond" or "contact"
  std::string name;     ///< e.g. "maxwell"
  std::string summary;  ///< one line, with the paper/equation it implements
  std::vector<ParamSpec> params;
  /// Pairs of parameters that are alternatives: giving both is an error; when one is given the other is not
  /// filled with its default (e.g. damping_ratio / restitution_coefficient of the contact dashpot).
  std::vector<std::pair<std::string, std::string>> exclusive = {};
};

/// Named parameter values of one model, defaults filled in and ranges checked.
struct ModelParams {
  std::string model;
  std::map<std::string, double> values;
  double operator[](const std::string& key) const;  ///< throws std::out_of_range naming the key
  bool has(const std::string& key) const { return values.count(key) != 0; }
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kRequired = std::numeric_limits<double>::quiet_NaN();

const std::vector<ModelSpec>& modelRegistry();
/// nullptr when no model of that kind has that name.
const ModelSpec* findModel(std::string_view kind, std::string_view name);
/// Comma-separated names of all models of a kind (for error messages).
std::string modelNames(std::string_view kind);

/// Fills defaults, rejects unknown keys, missing required keys and out-of-range values. `where` prefixes
/// every message (e.g. "cases/x.toml:12: [bond]"); throws InputError.
ModelParams resolveModelParams(const ModelSpec& spec, const std::map<std::string, double>& given,
                               const std::string& where);

/// Human-readable table for `ibond models`.
std::string formatModelTable();
/// The same table as Markdown (`ibond models --markdown`; README.md holds it between the markers
/// <!-- models:begin --> and <!-- models:end -->, written by scripts/update_readme_models and checked by CTest).
std::string formatModelMarkdown();

}  // namespace ibond
