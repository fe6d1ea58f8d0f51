// The model table (see registry.hpp): lookup, parameter resolution with range checks, and the
// `ibond models` listing. Every model's ModelSpec is defined in its own file and listed here once.
#include "models/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/errors.hpp"
#include "models/model_specs.hpp"

namespace ibond {

double ModelParams::operator[](const std::string& key) const {
  auto it = values.find(key);
  if (it == values.end())
    throw std::out_of_range(fmt::format("model '{}' has no parameter '{}'", model, key));
  return it->second;
}

namespace {
/// Every contact model takes the liquid-bridge parameters (an additive capillary force, liquid_bridge_spec.cpp).
ModelSpec withBridge(ModelSpec m) {
  for (ParamSpec& p : liquidBridgeParams()) m.params.push_back(p);
  return m;
}
}  // namespace

const std::vector<ModelSpec>& modelRegistry() {
  static const std::vector<ModelSpec> table{maxwellBondSpec(),
                                            elasticBondSpec(),
                                            zenerBondSpec(),
                                            elasticPlasticBondSpec(),
                                            kelvinVoigtBondSpec(),
                                            burgersBondSpec(),
                                            yadeBondSpec(),
                                            withBridge(hertzContactSpec()),
                                            withBridge(hertzMindlinContactSpec()),
                                            withBridge(linearSpringDashpotContactSpec()),
                                            withBridge(dmtContactSpec()),
                                            withBridge(jkrContactSpec()),
                                            withBridge(thorntonNingContactSpec())};
  return table;
}

const ModelSpec* findModel(std::string_view kind, std::string_view name) {
  for (const ModelSpec& m : modelRegistry())
    if (m.kind == kind && m.name == name) return &m;
  return nullptr;
}

std::string modelNames(std::string_view kind) {
  std::string out;
  for (const ModelSpec& m : modelRegistry())
    if (m.kind == kind) out += (out.empty() ? "" : ", ") + m.name;
  return out;
}

namespace {

/// Short form for the listing: "5e+09" rather than "5000000000", but never a rounded value.
std::string shortNumber(double v) {
  const std::string g = fmt::format("{:g}", v);
  return std::stod(g) == v ? g : fmt::format("{}", v);
}

/// "(0, inf] Pa", "[-1, 0.5]" (dimensionless: no unit). Same notation as the case-file schema.
std::string rangeText(const ParamSpec& p) {
  std::string s = fmt::format("{}{}, {}{}", p.min_exclusive ? '(' : '[', shortNumber(p.min), shortNumber(p.max),
                              p.max_exclusive ? ')' : ']');
  if (p.unit != "1" && !p.unit.empty()) s += " " + p.unit;
  return s;
}

bool inRange(const ParamSpec& p, double v) {
  if (std::isnan(v)) return false;
  if (p.min_exclusive ? !(v > p.min) : !(v >= p.min)) return false;
  return p.max_exclusive ? v < p.max : v <= p.max;
}

std::string paramList(const ModelSpec& spec) {
  std::string out;
  for (const ParamSpec& p : spec.params) out += (out.empty() ? "" : ", ") + p.name;
  return out.empty() ? "none" : out;
}

}  // namespace

// Checks in a fixed order — unknown keys, then the given values, then missing required keys — so that a
// caller may validate one key at a time (the case reader does, to report the key's own line).
ModelParams resolveModelParams(const ModelSpec& spec, const std::map<std::string, double>& given,
                               const std::string& where) {
  auto find = [&](const std::string& name) -> const ParamSpec* {
    for (const ParamSpec& p : spec.params)
      if (p.name == name) return &p;
    return nullptr;
  };
  for (const auto& [key, value] : given)
    if (!find(key))
      throw InputError(fmt::format("{}: unknown key '{}' for model '{}' (allowed: {})", where, key, spec.name,
                                   paramList(spec)));
  for (const auto& [key, value] : given) {
    const ParamSpec& p = *find(key);
    if (std::isnan(value))
      throw InputError(fmt::format("{}: {}: nan is not a number (allowed: {})", where, key, rangeText(p)));
    if (!inRange(p, value))
      throw InputError(fmt::format("{}: {}: {} is out of range for model '{}' (allowed: {})", where, key, value,
                                   spec.name, rangeText(p)));
  }
  for (const auto& [a, b] : spec.exclusive)
    if (given.count(a) && given.count(b))
      throw InputError(fmt::format("{}: {} and {} are alternatives for model '{}': give one of them", where, a, b,
                                   spec.name));
  auto partnerGiven = [&](const std::string& name) {
    for (const auto& [a, b] : spec.exclusive)
      if ((a == name && given.count(b)) || (b == name && given.count(a))) return true;
    return false;
  };
  ModelParams out{spec.name, {}};
  for (const ParamSpec& p : spec.params) {
    auto it = given.find(p.name);
    if (it != given.end()) {
      out.values[p.name] = it->second;
    } else if (p.optional || partnerGiven(p.name)) {
      continue;  // absent: no value (ModelParams::has)
    } else if (p.required()) {
      throw InputError(fmt::format("{}: {}: missing, required by model '{}' ({}) (allowed: {})", where, p.name,
                                   spec.name, p.description, rangeText(p)));
    } else {
      out.values[p.name] = p.default_value;
    }
  }
  return out;
}

std::string formatModelTable() {
  std::string out;
  for (const ModelSpec& m : modelRegistry()) {
    out += fmt::format("{} model \"{}\"\n  {}\n", m.kind, m.name, m.summary);
    std::vector<std::array<std::string, 5>> rows{{"parameter", "unit", "default", "range", "description"}};
    for (const ParamSpec& p : m.params) {
      std::string range = fmt::format("{}{}, {}{}", p.min_exclusive ? '(' : '[', shortNumber(p.min),
                                      shortNumber(p.max), p.max_exclusive ? ')' : ']');
      rows.push_back({p.name, p.unit, p.required() ? "required" : p.optional ? "none" : shortNumber(p.default_value), range,
                      p.description});
    }
    std::array<std::size_t, 4> width{};
    for (const auto& r : rows)
      for (std::size_t c = 0; c < width.size(); ++c) width[c] = std::max(width[c], r[c].size());
    for (const auto& r : rows)
      out += fmt::format("    {:<{}}  {:<{}}  {:<{}}  {:<{}}  {}\n", r[0], width[0], r[1], width[1], r[2], width[2],
                         r[3], width[3], r[4]);
    for (const auto& [a, b] : m.exclusive) out += fmt::format("    ({} and {} are alternatives: give one)\n", a, b);
    out += "\n";
  }
  out += fmt::format("Set a model in the case file with  [bond] model = \"<name>\"  (bond models: {}) or  "
                     "[contact] model = \"<name>\"  (contact models: {}), followed by its parameters.\n",
                     modelNames("bond"), modelNames("contact"));
  return out;
}

namespace {
/// A Markdown table cell: '|' escaped.
std::string cell(const std::string& t) {
  std::string out;
  for (char c : t) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}
}  // namespace

std::string formatModelMarkdown() {
  std::string out;
  for (const ModelSpec& m : modelRegistry()) {
    out += fmt::format("**{} model `{}`** — {}\n\n", m.kind, m.name, cell(m.summary));
    out += "| parameter | unit | default | range | description |\n|---|---|---|---|---|\n";
    for (const ParamSpec& p : m.params) {
      const std::string range = fmt::format("{}{}, {}{}", p.min_exclusive ? '(' : '[', shortNumber(p.min),
                                            shortNumber(p.max), p.max_exclusive ? ')' : ']');
      const std::string def = p.required() ? "required" : p.optional ? "none" : shortNumber(p.default_value);
      out += fmt::format("| `{}` | {} | {} | {} | {} |\n", p.name, p.unit, def, range, cell(p.description));
    }
    for (const auto& [a, b] : m.exclusive) out += fmt::format("\n`{}` and `{}` are alternatives: give one.\n", a, b);
    out += "\n";
  }
  return out;
}

}  // namespace ibond
