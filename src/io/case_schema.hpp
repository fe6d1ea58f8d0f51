// A small schema layer over toml++ for the case reader (case.cpp). Each case-file table is described by one
// list of Fields (key, type, unit, allowed range, where to store the value); readTable() walks the TOML table
// against that list, so the checks and the error messages come from the same entry. Every message has the form
//
//   <file>:<line>: <section.key>: <problem> (allowed: <range> <unit>)
//
// with the line of the offending value, or of the enclosing table for a missing key.
#pragma once
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <toml++/toml.h>

#include "core/types.hpp"

namespace ibond::schema {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// An interval of reals. An open end at +-inf excludes the infinity itself, i.e. means "finite".
struct Range {
  double min, max;
  bool min_open, max_open;
  bool contains(double v) const;                ///< false for NaN
  std::string text(std::string_view unit) const;  ///< "(0, inf) m"; unit "1" (dimensionless) is not printed
};
inline constexpr Range kPositive{0, kInf, true, true};       ///< (0, inf)
inline constexpr Range kNonNegative{0, kInf, false, true};   ///< [0, inf)
inline constexpr Range kFinite{-kInf, kInf, true, true};     ///< (-inf, inf)
inline constexpr Range kPoisson{-1, 0.5, true, true};        ///< (-1, 0.5)
constexpr Range closed(double a, double b) { return {a, b, false, false}; }    ///< [a, b]
constexpr Range leftOpen(double a, double b) { return {a, b, true, false}; }   ///< (a, b]
constexpr Range rightOpen(double a, double b) { return {a, b, false, true}; }  ///< [a, b)
constexpr Range openInterval(double a, double b) { return {a, b, true, true}; }        ///< (a, b)

enum class Kind { Real, Integer, Boolean, String, Choice, Path, Real3, Table, TableArray };
using Value = std::variant<double, long long, bool, std::string, Vec3>;

struct Field {
  std::string key;
  Kind kind = Kind::Real;
  std::string unit = "1";
  Range range = kFinite;
  std::vector<std::string> choices;                ///< Kind::Choice
  bool required = false;
  std::function<void(const Value&)> store;         ///< scalar kinds: receives the checked value
  std::function<void(const toml::node&)> nested;   ///< Table / TableArray: receives the table or array
  std::string allowed() const;                     ///< the "(allowed: ...)" text
};

/// The case file being read: its name as given by the user (prefix of every message).
struct Source {
  std::string file;
  [[noreturn]] void fail(int line, std::string_view key, std::string_view problem,
                         std::string_view allowed = {}) const;  ///< throws InputError
};

/// "a string", "an integer", "a floating-point number", ... (for "expected X, got Y" messages).
std::string_view typeName(const toml::node& n);

/// Line of a node (1-based). Implicitly created tables have no position of their own; they get the
/// first line of their contents.
int lineOf(const toml::node& n);

/// Checks every key of `t` against `fields` (in file order) and stores the values; then reports the first
/// missing required field. `prefix` is prepended to keys in messages ("solver.", "protocol[2]." or "").
void readTable(const Source& src, const toml::table& t, const std::string& prefix, const std::vector<Field>& fields);

// Field builders. The stored target must outlive readTable().
Field real(std::string key, std::string unit, Range r, double& target);
Field real(std::string key, std::string unit, Range r, std::optional<double>& target);
Field real3(std::string key, std::string unit, Range r, std::optional<Vec3>& target);  ///< [x, y, z]
Field integer(std::string key, Range r, int& target);
Field integer(std::string key, Range r, long& target);
Field integer(std::string key, Range r, unsigned long& target);
Field boolean(std::string key, bool& target);
Field text(std::string key, std::string& target);
/// A non-empty path string, resolved against `base` (the case file's folder) and normalised.
Field path(std::string key, const std::filesystem::path& base, std::optional<std::filesystem::path>& target);
Field table(std::string key, std::function<void(const toml::table&)> read);
Field tableArray(std::string key, std::function<void(const toml::array&)> read);
inline Field required(Field f) {
  f.required = true;
  return f;
}

/// One of a fixed set of strings, mapped to a value of T.
template <class T>
Field choice(std::string key, std::vector<std::pair<std::string, T>> options, T& target) {
  Field f;
  f.key = std::move(key);
  f.kind = Kind::Choice;
  for (const auto& o : options) f.choices.push_back(o.first);
  f.store = [options = std::move(options), &target](const Value& v) {
    for (const auto& [name, value] : options)
      if (name == std::get<std::string>(v)) target = value;
  };
  return f;
}

}  // namespace ibond::schema
