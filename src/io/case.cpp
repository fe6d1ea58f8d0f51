// Case-file reader (see case.hpp). The allowed keys of every table, with type, unit and range, are the field
// lists below — one list per section; the checks and messages come from case_schema.cpp. Model sections
// ([bond], [contact]) are checked against the model registry instead (models/registry.hpp).
#include "io/case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>

#include "core/errors.hpp"
#include "io/case_schema.hpp"

namespace ibond {

namespace fs = std::filesystem;
using namespace schema;

namespace {

// Bounds chosen as "physically meaningful", not "what the solver copes with".
constexpr Range kRatioUnit = closed(0, 1);      // gap ratios
constexpr Range kFraction = rightOpen(0, 1);    // overlap tolerance, radius spread, height fraction
constexpr Range kMaxSolidFraction = leftOpen(0, 0.64);  // random close packing (as core/packing.cpp)

toml::table parseToml(const fs::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(fmt::format("{}: cannot open case file (is a directory)", name));
  if (!std::ifstream(file))
    throw InputError(fmt::format("{}: cannot open case file ({})", name, std::strerror(errno)));
  try {
    return toml::parse_file(name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", name, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
}

std::vector<Field> materialFields(MaterialInput& m) {
  return {
      real("density_kg_m3", "kg/m^3", kPositive, m.density_kg_m3),
      real("youngs_modulus_Pa", "Pa", kPositive, m.youngs_modulus_Pa),
      real("poisson_ratio", "1", kPoisson, m.poisson_ratio),
  };
}

std::vector<Field> pinFields(PinInput& p) {
  return {
      real("radius_m", "m", kPositive, p.radius_m),
      real("center_x_m", "m", kFinite, p.center_x_m),
      real("center_y_m", "m", kFinite, p.center_y_m),
      real("top_z_m", "m", kFinite, p.top_z_m),
      real("youngs_modulus_Pa", "Pa", kPositive, p.youngs_modulus_Pa),
      real("poisson_ratio", "1", kPoisson, p.poisson_ratio),
  };
}

std::vector<Field> plateFields(PlateInput& p) {
  return {
      real("initial_gap_m", "m", kNonNegative, p.initial_gap_m),
      real("preload_displacement_m", "m", kNonNegative, p.preload_displacement_m),
      real("youngs_modulus_Pa", "Pa", kPositive, p.youngs_modulus_Pa),
      real("poisson_ratio", "1", kPoisson, p.poisson_ratio),
  };
}

std::vector<Field> rigFields(RigInput& r) {
  return {
      real("compliance_m_per_N", "m/N", kNonNegative, r.compliance_m_per_N),
      real("force_offset_N", "N", kFinite, r.force_offset_N),
      real("force_drift_N_per_s", "N/s", kFinite, r.force_drift_N_per_s),
  };
}

/// rig.compliance_m_per_N > 0 needs the quasi-static mode and the frictionless hertz contacts (system.hpp).
void checkRig(const Source& src, const toml::table& root, const Case& c) {
  if (c.rig.compliance_m_per_N <= 0) return;
  const toml::node* n = root.at_path("rig.compliance_m_per_N").node();
  const int line = n ? lineOf(*n) : 1;
  const char* allowed = "0 (rigid), or > 0 with solver.mode = \"quasi-static\" and contact.model = \"hertz\"";
  if (c.solver.mode == SolverMode::Inertial)
    src.fail(line, "rig.compliance_m_per_N",
             "the inertial mode keeps the rig rigid (a compliant rig there needs the rig's mass, which the case does "
             "not give)",
             allowed);
  if (c.contact.model != "hertz")
    src.fail(line, "rig.compliance_m_per_N",
             fmt::format("not available with contact.model = \"{}\" yet", c.contact.model), allowed);
}

std::vector<Field> solverFields(SolverInput& s) {
  return {
      choice<SolverMode>("mode", {{"quasi-static", SolverMode::QuasiStatic}, {"inertial", SolverMode::Inertial}},
                         s.mode),
      real("rtol", "1", openInterval(0, 1), s.rtol),
      real("atol_position_m", "m", kPositive, s.atol_position_m),
      real("atol_angle_rad", "rad", kPositive, s.atol_angle_rad),
      real("atol_velocity_m_per_s", "m/s", kPositive, s.atol_velocity_m_per_s),
      real("atol_angular_velocity_rad_per_s", "rad/s", kPositive, s.atol_angular_velocity_rad_per_s),
      real("max_step_s", "s", kPositive, s.max_step_s),
      real("relaxation_time_s", "s", kPositive, s.relaxation_time_s),
      choice<DragFrame>("drag_frame", {{"affine", DragFrame::Affine}, {"rest", DragFrame::Rest}}, s.drag_frame),
      integer("max_order", closed(0, 5), s.max_order),
      choice<IntegratorChoice>("integrator",
                               {{"auto", IntegratorChoice::Auto}, {"cvode", IntegratorChoice::Cvode},
                                {"ida", IntegratorChoice::Ida}, {"explicit", IntegratorChoice::Explicit}},
                               s.integrator),
      integer("max_newton_iterations", closed(0, 100), s.max_newton_iterations),
      boolean("relax_at_events", s.relax_at_events),
      boolean("relaxation_chord_steps", s.relaxation_chord_steps),
      choice<RelaxationMerit>("relaxation_merit",
                              {{"energy", RelaxationMerit::Energy}, {"residual", RelaxationMerit::Residual}},
                              s.relaxation_merit),
      integer("relaxation_local_layers", closed(0, 10), s.relaxation_local_layers),
      integer("relaxation_max_iterations", closed(1, 10000), s.relaxation_max_iterations),
      boolean("remove_loose_particles", s.remove_loose_particles),
      integer("loose_fragment_max_particles", closed(1, 1000), s.loose_fragment_max_particles),
      choice<std::string>("klu_ordering", {{"auto", "auto"}, {"amd", "amd"}, {"colamd", "colamd"},
                                           {"natural", "natural"}, {"metis", "metis"}},
                          s.klu_ordering),
      choice<std::string>("linear_solver", {{"auto", "auto"}, {"klu", "klu"}, {"gmres", "gmres"}}, s.linear_solver),
      choice<std::string>("sparse_lu", {{"auto", "auto"}, {"klu", "klu"}, {"umfpack", "umfpack"}}, s.sparse_lu),
      choice<std::string>("preconditioner", {{"auto", "auto"}, {"lu", "lu"}, {"symmetric", "symmetric"}},
                          s.preconditioner),
      boolean("schur_reduction", s.schur_reduction),
      integer("assembly_threads", closed(1, 8), s.assembly_threads),
      real("neighbour_skin_ratio", "1", leftOpen(0, 100), s.neighbour_skin_ratio),
      integer("max_steps", closed(1, 1e12), s.max_steps),
      real("explicit_safety_factor", "1", leftOpen(0, 2), s.explicit_safety_factor),
  };
}

std::vector<Field> outputFields(OutputInput& o) {
  return {integer("samples_per_segment", closed(1, 1e7), o.samples_per_segment),
          integer("snapshots_per_segment", closed(0, 1e5), o.snapshots_per_segment)};
}

/// [agglomerate.generate]: a sphere needs radius_m, an ellipsoid semi_axes_m.
PackingParams readGenerate(const Source& src, const toml::table& t) {
  PackingParams p;
  std::optional<double> radius;
  std::optional<Vec3> axes;
  const std::string pre = "agglomerate.generate.";
  const Field radius_field = real("radius_m", "m", kPositive, radius);
  const Field axes_field = real3("semi_axes_m", "m", kPositive, axes);
  readTable(src, t, pre,
            {
                choice<PackingShape>("shape", {{"sphere", PackingShape::Sphere}, {"ellipsoid", PackingShape::Ellipsoid}},
                                     p.shape),
                radius_field,
                axes_field,
                integer("count", closed(1, 1e7), p.count),
                real("radius_spread", "1", kFraction, p.radius_spread),
                real("solid_fraction", "1", kMaxSolidFraction, p.solid_fraction),
                integer("seed", closed(0, 9223372036854775807.0), p.seed),
            });
  const bool sphere = p.shape == PackingShape::Sphere;
  const Field& needed = sphere ? radius_field : axes_field;
  const Field& other = sphere ? axes_field : radius_field;
  const char* shape = sphere ? "sphere" : "ellipsoid";
  if (t.contains(other.key))
    src.fail(lineOf(*t.get(other.key)), pre + other.key, fmt::format("not used for shape = \"{}\"; give {}", shape,
                                                                     needed.key));
  if (!t.contains(needed.key))
    src.fail(lineOf(t), pre + needed.key, fmt::format("missing, required for shape = \"{}\"", shape),
             needed.allowed());
  p.semi_axes = sphere ? Vec3(*radius, *radius, *radius) : *axes;
  return p;
}

/// representation = "multisphere": exactly one of clump_csv and clump_spheres (which fills the shape of
/// [agglomerate.generate]); no particles_csv / bonds_csv.
void readMultisphere(const Source& src, const toml::table& t, const AgglomerateInput& a) {
  const std::string one = "give exactly one of clump_csv and clump_spheres (with [agglomerate.generate] for the shape)";
  for (const char* key : {"particles_csv", "bonds_csv"})
    if (t.contains(key))
      src.fail(lineOf(*t.get(key)), std::string("agglomerate.") + key, "not used with representation = \"multisphere\"; " + one);
  if (a.clump_csv && t.contains("clump_spheres"))
    src.fail(lineOf(*t.get("clump_spheres")), "agglomerate.clump_spheres", "conflicts with agglomerate.clump_csv; " + one);
  if (!a.clump_csv && !t.contains("clump_spheres")) src.fail(lineOf(t), "agglomerate", "multisphere: no clump; " + one);
  if (t.contains("clump_spheres") && !a.generate)
    src.fail(lineOf(*t.get("clump_spheres")), "agglomerate.clump_spheres",
             "needs [agglomerate.generate] (its shape and semi-axes are the envelope the spheres fill)");
}

/// [agglomerate.placement]: rotation_axis and rotation_angle_rad come together; the axis must not be zero.
PlacementInput readPlacement(const Source& src, const toml::table& t) {
  PlacementInput p;
  std::optional<double> angle;
  const std::string pre = "agglomerate.placement.";
  readTable(src, t, pre,
            {
                real3("rotation_axis", "1", kFinite, p.rotation_axis),
                real("rotation_angle_rad", "rad", kFinite, angle),
                real3("translation_m", "m", kFinite, p.translation_m),
                boolean("rest_on_pin", p.rest_on_pin),
                real("offset_x_m", "m", kFinite, p.offset_x_m),
            });
  if (p.rotation_axis && !angle)
    src.fail(lineOf(*t.get("rotation_axis")), pre + "rotation_angle_rad", "missing, required with rotation_axis",
             "a finite angle in rad");
  if (angle && !p.rotation_axis)
    src.fail(lineOf(*t.get("rotation_angle_rad")), pre + "rotation_axis", "missing, required with rotation_angle_rad",
             "[x, y, z], not all zero");
  if (p.rotation_axis && !(p.rotation_axis->norm() > 0))
    src.fail(lineOf(*t.get("rotation_axis")), pre + "rotation_axis", "is the zero vector", "[x, y, z], not all zero");
  p.rotation_angle_rad = angle.value_or(0);
  return p;
}

void readAgglomerate(const Source& src, const toml::table& t, const fs::path& base, AgglomerateInput& a) {
  readTable(src, t, "agglomerate.",
            {
                path("particles_csv", base, a.particles_csv),
                path("bonds_csv", base, a.bonds_csv),
                real("bond_gap_ratio", "1", kRatioUnit, a.bond_gap_ratio),
                real("bond_radius_ratio", "1", leftOpen(0, 1), a.bond_radius_ratio),
                real("overlap_tolerance", "1", kFraction, a.overlap_tolerance),
                table("generate", [&](const toml::table& g) { a.generate = readGenerate(src, g); }),
                choice<Representation>("representation",
                                       {{"bonded", Representation::Bonded}, {"multisphere", Representation::Multisphere}},
                                       a.representation),
                path("clump_csv", base, a.clump_csv),
                integer("clump_spheres", closed(1, 1000), a.clump_spheres),
                integer("clump_fill_grid", closed(8, 128), a.clump_fill_grid),
                table("placement", [&](const toml::table& g) { a.placement = readPlacement(src, g); }),
            });
  if (a.representation == Representation::Multisphere) {
    readMultisphere(src, t, a);
    return;
  }
  for (const char* key : {"clump_csv", "clump_spheres", "clump_fill_grid"})
    if (t.contains(key))
      src.fail(lineOf(*t.get(key)), std::string("agglomerate.") + key, "only with representation = \"multisphere\"");
  const std::string one = "give exactly one of particles_csv and [agglomerate.generate]";
  if (a.particles_csv && a.generate)
    src.fail(lineOf(*t.get("generate")), "agglomerate.generate", "conflicts with agglomerate.particles_csv; " + one);
  if (!a.particles_csv && !a.generate) src.fail(lineOf(t), "agglomerate", "no particle source; " + one);
  if (a.bonds_csv && !a.particles_csv)
    src.fail(lineOf(*t.get("bonds_csv")), "agglomerate.bonds_csv",
             "needs agglomerate.particles_csv (generated agglomerates are bonded by the gap rule)");
}

/// [bond] / [contact]: `model` picks a registry entry, every other key is one of its parameters. Each key is
/// validated on its own first so that a message carries the key's own line.
ModelParams readModel(const Source& src, const toml::table& t, const std::string& kind,
                      std::optional<std::string> model) {
  const int table_line = lineOf(t);
  if (const toml::node* m = t.get("model")) {
    if (!m->is_string())
      src.fail(lineOf(*m), kind + ".model", fmt::format("expected a string, got {}", typeName(*m)), modelNames(kind));
    model = m->as_string()->get();
    if (!findModel(kind, *model))
      src.fail(lineOf(*m), kind + ".model", fmt::format("unknown {} model '{}'", kind, *model), modelNames(kind));
  }
  if (!model) src.fail(table_line, kind + ".model", "missing", modelNames(kind));
  const ModelSpec& spec = *findModel(kind, *model);
  auto where = [&](int line) { return fmt::format("{}:{}: {}", src.file, line, kind); };

  std::map<std::string, double> given;
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    if (k == "model") continue;
    const int line = lineOf(node);
    auto p = std::find_if(spec.params.begin(), spec.params.end(), [&](const ParamSpec& x) { return x.name == k; });
    if (p == spec.params.end()) resolveModelParams(spec, {{k, 0.0}}, where(line));  // throws: unknown key
    const Range r{p->min, p->max, p->min_exclusive, p->max_exclusive};
    double x = 0;
    if (const auto* i = node.as_integer())
      x = static_cast<double>(i->get());
    else if (const auto* f = node.as_floating_point())
      x = f->get();
    else
      src.fail(line, kind + ": " + k, fmt::format("expected a number, got {}", typeName(node)), r.text(p->unit));
    resolveModelParams(ModelSpec{spec.kind, spec.name, spec.summary, {*p}}, {{k, x}}, where(line));
    given[k] = x;
  }
  return resolveModelParams(spec, given, where(table_line));
}

void readProtocol(const Source& src, const toml::array& segments, std::vector<SegmentInput>& out) {
  if (segments.empty()) src.fail(lineOf(segments), "protocol", "empty, at least one [[protocol]] segment is required");
  for (std::size_t n = 0; n < segments.size(); ++n) {
    const toml::table& t = *segments[n].as_table();
    const std::string pre = fmt::format("protocol[{}]", n + 1);
    SegmentInput s;
    s.line = lineOf(t);
    s.name = fmt::format("segment {}", n + 1);
    std::optional<double> speed;
    const Field speed_field = real("speed_m_per_s", "m/s", kPositive, speed);
    readTable(src, t, pre + ".",
              {
                  text("name", s.name),
                  speed_field,
                  real("to_displacement_m", "m", kNonNegative, s.to_displacement_m),
                  real("to_height_fraction", "1", kFraction, s.to_height_fraction),
                  real("hold_s", "s", kPositive, s.hold_s),
              });
    const int targets = s.to_displacement_m.has_value() + s.to_height_fraction.has_value() + s.hold_s.has_value();
    if (targets != 1)
      src.fail(s.line, pre,
               fmt::format("{}; give exactly one of to_displacement_m, to_height_fraction, hold_s",
                           targets == 0 ? "no target" : "more than one target"));
    if (s.hold_s && speed)
      src.fail(lineOf(*t.get("speed_m_per_s")), pre + ".speed_m_per_s", "not used in a hold segment (hold_s)");
    if (!s.hold_s && !speed)
      src.fail(s.line, pre + ".speed_m_per_s", "missing, required for a moving segment", speed_field.allowed());
    s.speed_m_per_s = speed.value_or(0);
    out.push_back(s);
  }
}

/// solver.integrator = "explicit" needs the inertial mode; UMFPACK (solver.sparse_lu) takes the orderings amd and
/// metis only.
void checkSolverChoices(const Source& src, const toml::table& t, const SolverInput& s) {
  if (s.integrator == IntegratorChoice::Explicit && s.mode != SolverMode::Inertial)
    src.fail(t.get("integrator") ? lineOf(*t.get("integrator")) : lineOf(t), "solver.integrator",
             "\"explicit\" integrates the inertial mode, but solver.mode is \"quasi-static\"",
             "auto, cvode, ida; explicit with solver.mode = \"inertial\"");
  if (s.sparse_lu == "umfpack" && s.klu_ordering != "amd" && s.klu_ordering != "metis" && s.klu_ordering != "auto")
    src.fail(lineOf(*t.get("klu_ordering")), "solver.klu_ordering",
             fmt::format("\"{}\" is a KLU-only ordering, but solver.sparse_lu is \"umfpack\"", s.klu_ordering),
             "auto, amd, metis with sparse_lu = \"umfpack\"");
}

/// solver.remove_loose_particles needs bonds (a multisphere clump is one body without any; system_loose.cpp);
/// solver.loose_fragment_max_particles > 1 needs it.
void checkLooseParticleRemoval(const Source& src, const toml::table& root, const Case& c) {
  if (!c.solver.remove_loose_particles) {
    if (c.solver.loose_fragment_max_particles > 1) {
      const toml::node* k = root.at_path("solver.loose_fragment_max_particles").node();
      src.fail(k ? lineOf(*k) : 1, "solver.loose_fragment_max_particles",
               fmt::format("{} has no effect without solver.remove_loose_particles = true",
                           c.solver.loose_fragment_max_particles),
               "1, or 1 to 1000 with remove_loose_particles = true");
    }
    return;
  }
  const toml::node* n = root.at_path("solver.remove_loose_particles").node();
  const int line = n ? lineOf(*n) : 1;
  if (c.agglomerate.representation == Representation::Multisphere)
    src.fail(line, "solver.remove_loose_particles", "a multisphere clump has no bonds to lose",
             "false, or true with the bonded representation");
}

Case readCaseTable(Case c, const toml::table& root, const Source& src);

/// Applies the overrides to the parsed file (see CaseOverride). A model switch drops the keys of the section that
/// the new model does not know, so that the remaining ones (elastic constants, strengths) carry over.
void applyOverrides(const Source& src, toml::table& root, const std::vector<CaseOverride>& overrides) {
  for (const CaseOverride& o : overrides) {
    const auto dot = o.key.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == o.key.size())
      throw InputError(fmt::format("{}: {}: override key '{}' is not of the form section.key", src.file, o.origin,
                                   o.key));
    // section.key, or a nested section (agglomerate.placement.offset_x_m): the key is after the last dot
    const auto last = o.key.rfind('.');
    const std::string section = o.key.substr(0, dot), key = o.key.substr(last + 1);
    toml::table* t = root[section].as_table();
    if (const auto open = section.find('['); open != std::string::npos && section.back() == ']') {
      // protocol[N].key: the N-th (1-based) table of an array of tables, as in the messages
      const std::string name = section.substr(0, open), number = section.substr(open + 1, section.size() - open - 2);
      toml::array* arr = root[name].as_array();
      char* end = nullptr;
      const long n = std::strtol(number.c_str(), &end, 10);
      if (!arr || !end || *end != '\0' || n < 1 || n > static_cast<long>(arr->size()) || !(*arr)[n - 1].as_table())
        throw InputError(fmt::format("{}: {}: override key '{}': no table {}[{}] (allowed: {}[1] .. {}[{}])", src.file,
                                     o.origin, o.key, name, number, name, name, arr ? arr->size() : 0));
      t = (*arr)[n - 1].as_table();
    }
    if (!t) {
      if (root.contains(section))
        throw InputError(fmt::format("{}: {}: [{}] is not a table", src.file, o.origin, section));
      t = root.insert_or_assign(section, toml::table{}).first->second.as_table();
    }
    for (std::size_t a = dot + 1, b; a < last + 1; a = b + 1) {  // the nested tables, created where absent
      b = o.key.find('.', a);
      const std::string sub = o.key.substr(a, b - a);
      if (sub.empty())
        throw InputError(fmt::format("{}: {}: override key '{}' is not of the form section.key", src.file, o.origin,
                                     o.key));
      if (t->contains(sub) && !(*t)[sub].as_table())
        throw InputError(fmt::format("{}: {}: [{}] is not a table", src.file, o.origin, o.key.substr(0, b)));
      if (!t->contains(sub)) t->insert_or_assign(sub, toml::table{});
      t = (*t)[sub].as_table();
    }
    if (const auto* str = std::get_if<std::string>(&o.value)) {
      if (key == "model" && last == dot && (section == "bond" || section == "contact")) {
        const ModelSpec* spec = findModel(section, *str);
        if (!spec)
          throw InputError(fmt::format("{}: {}: unknown {} model '{}' (allowed: {})", src.file, o.origin, section, *str,
                                       modelNames(section)));
        std::vector<std::string> drop;
        for (auto&& [k, v] : *t)
          if (k.str() != "model" && std::none_of(spec->params.begin(), spec->params.end(),
                                                 [&](const ParamSpec& p) { return p.name == k.str(); }))
            drop.emplace_back(k.str());
        for (const std::string& k : drop) t->erase(k);
      }
      if (*str == "true" || *str == "false")  // a boolean key (e.g. solver.remove_loose_particles); no string key
        t->insert_or_assign(key, *str == "true");  // takes these words
      else
        t->insert_or_assign(key, *str);
    } else {
      // An integral value goes in as a TOML integer: integer keys (e.g. solver.max_newton_iterations) need one,
      // and every floating-point key also accepts an integer.
      const double x = std::get<double>(o.value);
      if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 9.0e15)
        t->insert_or_assign(key, static_cast<std::int64_t>(x));
      else
        t->insert_or_assign(key, x);
    }
  }
}

}  // namespace

Case readCase(const fs::path& file, const std::vector<CaseOverride>& overrides) {
  if (!overrides.empty()) readCase(file);  // the file itself first: its own errors with its own message
  Case c;
  c.file = file;
  c.overrides = overrides;
  toml::table root = parseToml(file);
  const Source src{file.string()};
  applyOverrides(src, root, overrides);
  if (!overrides.empty()) {
    try {
      return readCaseTable(c, root, src);
    } catch (const InputError& e) {
      std::string list;
      for (const CaseOverride& o : overrides) {
        const std::string v = std::holds_alternative<double>(o.value) ? fmt::format("{}", std::get<double>(o.value))
                                                                       : "\"" + std::get<std::string>(o.value) + "\"";
        list += fmt::format("{}{} = {} ({})", list.empty() ? "" : ", ", o.key, v, o.origin);
      }
      throw InputError(fmt::format("{} [with the overrides {}]", e.what(), list));
    }
  }
  return readCaseTable(c, root, src);
}

namespace {

Case readCaseTable(Case c, const toml::table& root, const Source& src) {
  const fs::path& file = c.file;
  const fs::path base = fs::absolute(file).parent_path();
  bool have_contact = false;
  readTable(src, root, "",
            {
                text("title", c.title),
                required(table("agglomerate", [&](const toml::table& t) { readAgglomerate(src, t, base, c.agglomerate); })),
                table("material", [&](const toml::table& t) { readTable(src, t, "material.", materialFields(c.material)); }),
                required(table("bond", [&](const toml::table& t) { c.bond = readModel(src, t, "bond", std::nullopt); })),
                table("contact",
                      [&](const toml::table& t) {
                        c.contact = readModel(src, t, "contact", "hertz");
                        have_contact = true;
                      }),
                table("pin", [&](const toml::table& t) { readTable(src, t, "pin.", pinFields(c.pin)); }),
                table("plate", [&](const toml::table& t) { readTable(src, t, "plate.", plateFields(c.plate)); }),
                table("rig", [&](const toml::table& t) { readTable(src, t, "rig.", rigFields(c.rig)); }),
                required(tableArray("protocol", [&](const toml::array& a) { readProtocol(src, a, c.protocol); })),
                table("solver",
                      [&](const toml::table& t) {
                        readTable(src, t, "solver.", solverFields(c.solver));
                        checkSolverChoices(src, t, c.solver);
                      }),
                table("output", [&](const toml::table& t) { readTable(src, t, "output.", outputFields(c.output)); }),
            });
  if (!have_contact) c.contact = resolveModelParams(*findModel("contact", "hertz"), {}, src.file + ": contact");
  checkRig(src, root, c);
  checkLooseParticleRemoval(src, root, c);
  if (c.agglomerate.placement && c.agglomerate.placement->rest_on_pin && !(c.plate.preload_displacement_m > 0)) {
    const toml::node* n = root.at_path("agglomerate.placement.rest_on_pin").node();
    src.fail(n ? lineOf(*n) : 1, "agglomerate.placement.rest_on_pin",
             "needs a plate preload to settle under (plate.preload_displacement_m is 0)",
             "rest_on_pin = true with plate.preload_displacement_m > 0 m");
  }
  return c;
}

}  // namespace

}  // namespace ibond
