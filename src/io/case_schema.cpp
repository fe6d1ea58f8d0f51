// Schema-driven reading of TOML tables (see case_schema.hpp).
#include "io/case_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>

#include "core/errors.hpp"

namespace ibond::schema {

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool lo = min_open ? v > min : v >= min;
  const bool hi = max_open ? v < max : v <= max;
  return lo && hi;
}

std::string Range::text(std::string_view unit) const {
  std::string s = fmt::format("{}{}, {}{}", min_open ? '(' : '[', min, max, max_open ? ')' : ']');
  if (!unit.empty() && unit != "1") s += fmt::format(" {}", unit);
  return s;
}

static std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string Field::allowed() const {
  switch (kind) {
    case Kind::Real:
    case Kind::Integer: return range.text(unit);
    case Kind::Real3: return "3 numbers, each in " + range.text(unit);
    case Kind::Boolean: return "true, false";
    case Kind::Choice: return join(choices);
    case Kind::Path: return "a file path relative to the case file";
    default: return "";
  }
}

void Source::fail(int line, std::string_view key, std::string_view problem, std::string_view allowed) const {
  std::string msg = fmt::format("{}:{}: {}: {}", file, line, key, problem);
  if (!allowed.empty()) msg += fmt::format(" (allowed: {})", allowed);
  throw InputError(msg);
}

int lineOf(const toml::node& n) {
  if (n.source().begin.line > 0) return static_cast<int>(n.source().begin.line);
  int best = INT_MAX;
  if (const toml::table* t = n.as_table())
    for (auto&& [k, v] : *t) best = std::min({best, static_cast<int>(k.source().begin.line), lineOf(v)});
  if (const toml::array* a = n.as_array())
    for (const toml::node& v : *a) best = std::min(best, lineOf(v));
  return best == INT_MAX || best <= 0 ? 1 : best;
}

std::string_view typeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

namespace {

/// Integers are accepted where a real is expected; strings, booleans etc. are not.
std::optional<double> number(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

void checkReal(const Source& src, int line, const std::string& name, const Field& f, double x) {
  if (std::isnan(x)) src.fail(line, name, "nan is not a number", f.allowed());
  if (!f.range.contains(x))
    src.fail(line, name, fmt::format("{} {}", x, std::isinf(x) ? "is not finite" : "is out of range"), f.allowed());
}

void readValue(const Source& src, const Field& f, const toml::node& v, const std::string& name) {
  const int line = lineOf(v);
  auto wrongType = [&](std::string_view expected) {
    src.fail(line, name, fmt::format("expected {}, got {}", expected, typeName(v)), f.allowed());
  };
  switch (f.kind) {
    case Kind::Real: {
      const auto x = number(v);
      if (!x) wrongType("a number");
      checkReal(src, line, name, f, *x);
      f.store(*x);
      return;
    }
    case Kind::Integer: {
      const auto* i = v.as_integer();
      if (!i) wrongType("an integer");
      if (!f.range.contains(static_cast<double>(i->get())))
        src.fail(line, name, fmt::format("{} is out of range", i->get()), f.allowed());
      f.store(static_cast<long long>(i->get()));
      return;
    }
    case Kind::Boolean: {
      const auto* b = v.as_boolean();
      if (!b) wrongType("true or false");
      f.store(b->get());
      return;
    }
    case Kind::String:
    case Kind::Choice:
    case Kind::Path: {
      const auto* s = v.as_string();
      if (!s) wrongType("a string");
      const std::string& str = s->get();
      if (f.kind == Kind::Choice && std::find(f.choices.begin(), f.choices.end(), str) == f.choices.end())
        src.fail(line, name, fmt::format("'{}' is not an allowed value", str), f.allowed());
      if (f.kind == Kind::Path && str.empty()) src.fail(line, name, "empty path", f.allowed());
      f.store(str);
      return;
    }
    case Kind::Real3: {
      const auto* a = v.as_array();
      if (!a) wrongType("an array of 3 numbers");
      if (a->size() != 3)
        src.fail(line, name, fmt::format("expected an array of 3 numbers, got {} elements", a->size()), f.allowed());
      Vec3 x;
      for (int k = 0; k < 3; ++k) {
        const auto c = number((*a)[k]);
        if (!c) src.fail(line, name, fmt::format("element {}: expected a number, got {}", k + 1, typeName((*a)[k])),
                         f.allowed());
        checkReal(src, line, fmt::format("{}[{}]", name, k + 1), f, *c);
        x[k] = *c;
      }
      f.store(x);
      return;
    }
    case Kind::Table:
      if (!v.is_table()) wrongType(fmt::format("a table [{}]", name));
      f.nested(v);
      return;
    case Kind::TableArray: {
      const auto* a = v.as_array();
      if (!a || !std::all_of(a->begin(), a->end(), [](const toml::node& e) { return e.is_table(); }))
        wrongType(fmt::format("an array of tables [[{}]]", name));
      f.nested(v);
      return;
    }
  }
}

}  // namespace

void readTable(const Source& src, const toml::table& t, const std::string& prefix, const std::vector<Field>& fields) {
  std::vector<std::pair<const toml::key*, const toml::node*>> entries;
  for (auto&& [k, v] : t) entries.emplace_back(&k, &v);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.first->source().begin.line < b.first->source().begin.line;
  });
  std::vector<std::string> keys;
  for (const Field& f : fields) keys.push_back(f.key);
  for (const auto& [k, v] : entries) {
    auto f = std::find_if(fields.begin(), fields.end(), [&](const Field& x) { return x.key == k->str(); });
    const std::string name = prefix + std::string(k->str());
    if (f == fields.end()) {
      const int line = k->source().begin.line > 0 ? static_cast<int>(k->source().begin.line) : lineOf(*v);
      src.fail(line, name, "unknown key", join(keys));
    }
    readValue(src, *f, *v, name);
  }
  for (const Field& f : fields) {
    if (!f.required || t.contains(f.key)) continue;
    const std::string name = prefix + f.key;
    if (f.kind == Kind::Table) src.fail(lineOf(t), name, fmt::format("missing section [{}]", name));
    if (f.kind == Kind::TableArray)
      src.fail(lineOf(t), name, fmt::format("missing, at least one [[{}]] is required", name));
    src.fail(lineOf(t), name, "missing", f.allowed());
  }
}

Field real(std::string key, std::string unit, Range r, double& target) {
  return {std::move(key), Kind::Real, std::move(unit), r, {}, false,
          [&target](const Value& v) { target = std::get<double>(v); }, {}};
}

Field real(std::string key, std::string unit, Range r, std::optional<double>& target) {
  return {std::move(key), Kind::Real, std::move(unit), r, {}, false,
          [&target](const Value& v) { target = std::get<double>(v); }, {}};
}

Field real3(std::string key, std::string unit, Range r, std::optional<Vec3>& target) {
  return {std::move(key), Kind::Real3, std::move(unit), r, {}, false,
          [&target](const Value& v) { target = std::get<Vec3>(v); }, {}};
}

template <class Int>
static Field integerField(std::string key, Range r, Int& target) {
  return {std::move(key), Kind::Integer, "1", r, {}, false,
          [&target](const Value& v) { target = static_cast<Int>(std::get<long long>(v)); }, {}};
}
Field integer(std::string key, Range r, int& target) { return integerField(std::move(key), r, target); }
Field integer(std::string key, Range r, long& target) { return integerField(std::move(key), r, target); }
Field integer(std::string key, Range r, unsigned long& target) { return integerField(std::move(key), r, target); }

Field boolean(std::string key, bool& target) {
  return {std::move(key), Kind::Boolean, "1", kFinite, {}, false,
          [&target](const Value& v) { target = std::get<bool>(v); }, {}};
}

Field text(std::string key, std::string& target) {
  return {std::move(key), Kind::String, "1", kFinite, {}, false,
          [&target](const Value& v) { target = std::get<std::string>(v); }, {}};
}

Field path(std::string key, const std::filesystem::path& base, std::optional<std::filesystem::path>& target) {
  return {std::move(key), Kind::Path, "1", kFinite, {}, false,
          [base, &target](const Value& v) { target = (base / std::get<std::string>(v)).lexically_normal(); }, {}};
}

Field table(std::string key, std::function<void(const toml::table&)> read) {
  return {std::move(key), Kind::Table, "1", kFinite, {}, false, {},
          [read = std::move(read)](const toml::node& n) { read(*n.as_table()); }};
}

Field tableArray(std::string key, std::function<void(const toml::array&)> read) {
  return {std::move(key), Kind::TableArray, "1", kFinite, {}, false, {},
          [read = std::move(read)](const toml::node& n) { read(*n.as_array()); }};
}

}  // namespace ibond::schema
