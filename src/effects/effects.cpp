// The effects table (see effects.hpp). Every entry states its map s -> case values; the same text is printed by
// `ibond effects` and README.md repeats it. s = 0 is "off" for every effect.
#include "effects/effects.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/errors.hpp"

namespace ibond {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Upper end of the friction map: mu = kMuMax s (dry oxide and ceramic contacts rarely exceed 1).
constexpr double kMuMax = 1.0;
/// Load-cell error at s = 1: offset and drift (over the whole protocol) of 2 % of the reference load each.
constexpr double kSensorShare = 0.02;
/// strength-scatter: Weibull modulus m = kWeibullScale / s (coefficient of variation ~ 1.2 / m = 0.4 s), capped at
/// the registry's largest allowed modulus.
constexpr double kWeibullScale = 3.0, kWeibullMax = 1000.0;
/// bond-plasticity: yield stress = (1 - kYieldSpan s) x strength, from the strength (s -> 0) to 10 % of it (s = 1).
constexpr double kYieldSpan = 0.9;
/// viscosity: relaxation time tau = T 10^(2 - 4 s), from 100 T (s -> 0) to T / 100 (s = 1), T = protocol duration.
constexpr double kTauDecadesAbove = 2.0, kTauDecades = 4.0;

std::string origin(const char* name, double s) { return fmt::format("--effect {}={}", name, s); }

std::vector<CaseOverride> compliance(double s, EffectContext& ctx) {
  if (s >= 1)
    throw InputError(fmt::format("{}: s = 1 would be a rig of zero stiffness (allowed for compliance: [0, 1))",
                                 origin("compliance", s)));
  const std::string o = origin("compliance", s);
  if (s == 0) return {{"rig.compliance_m_per_N", 0.0, o}};
  const ReferenceLoad& r = ctx.reference();
  return {{"rig.compliance_m_per_N", s / (1 - s) * r.specimen_displacement_m / r.force_N, o}};
}

std::vector<CaseOverride> viscosity(double s, EffectContext& ctx) {
  const ModelParams& b = ctx.base().bond;
  const std::string o = origin("viscosity", s);
  if (b.model == "elastic_plastic")
    throw InputError(o + ": the elastic_plastic bond has no viscosity (allowed bond models: elastic, maxwell, zener)");
  if (s == 0 && b.model == "elastic") return {};
  // The model is always stated (also when unchanged), so that a combination with an effect that needs another
  // bond model is reported as a conflict on bond.model.
  std::vector<CaseOverride> out{{"bond.model", b.model == "elastic" ? std::string("maxwell") : b.model, o}};
  const double tau = s == 0 ? kInfinity : ctx.duration() * std::pow(10.0, kTauDecadesAbove - kTauDecades * s);
  out.push_back({"bond.viscosity_Pa_s", tau * b["youngs_modulus_Pa"], o});
  for (const char* mode : {"normal", "shear", "twist", "bending"})
    out.push_back({fmt::format("bond.tau_{}_s", mode), 0.0, o});  // 0: from the viscosity
  return out;
}

std::vector<CaseOverride> bondPlasticity(double s, EffectContext& ctx) {
  const ModelParams& b = ctx.base().bond;
  const std::string o = origin("bond-plasticity", s);
  std::vector<CaseOverride> out;
  if (s == 0) {
    if (b.model != "elastic_plastic") return {};
    return {{"bond.yield_stress_Pa", kInfinity, o}, {"bond.shear_yield_stress_Pa", kInfinity, o}};
  }
  out.push_back({"bond.model", std::string("elastic_plastic"), o});  // stated also when unchanged (see viscosity)
  out.push_back({"bond.yield_stress_Pa", (1 - kYieldSpan * s) * b["tensile_strength_Pa"], o});
  out.push_back({"bond.shear_yield_stress_Pa", (1 - kYieldSpan * s) * b["shear_strength_Pa"], o});
  return out;
}

std::vector<CaseOverride> strengthScatter(double s, EffectContext&) {
  return {{"bond.strength_weibull_modulus", s == 0 ? 0.0 : std::min(kWeibullMax, kWeibullScale / s),
           origin("strength-scatter", s)}};
}

std::vector<CaseOverride> friction(double s, EffectContext& ctx) {
  const std::string o = origin("friction", s), model = ctx.base().contact.model;
  if (s == 0) return model == "hertz" ? std::vector<CaseOverride>{} : std::vector<CaseOverride>{{"contact.model", std::string("hertz"), o}};
  std::vector<CaseOverride> out{{"contact.model", std::string("hertz_mindlin"), o}};
  out.push_back({"contact.friction_coefficient", kMuMax * s, o});
  return out;
}

/// contact-plasticity: Thornton–Ning yield pressure p_y = E_particle 10^(-1 - 2 s), from E/10 (s -> 0, above the
/// Hertz pressures of a crush) to E/1000 (s = 1).
constexpr double kYieldPressureDecades = 2.0;
/// adhesion: JKR work of adhesion W = kWorkOfAdhesionMax s (2 x a surface energy of ~0.1 J/m^2 of a hydrated oxide).
constexpr double kWorkOfAdhesionMax = 0.2;

/// liquid-bridge: bridge volume V = kBridgeVolumeMax s r_mean^3. At s = 1, V* = V / (2 R*)^3 = 0.05 for two equal
/// spheres (R* = r/2) and 0.006 particle–wall: pendular bridges inside the range of Willett's fit (V* <= 0.1). For
/// scale: 0.05 r^3 per bridge at ~6 bridges per particle is ~3.6 % of the solid volume, about 1 % water by mass on
/// titania (the seed's 18 % water is mostly bound in the hydrated oxide, not in bridges).
constexpr double kBridgeVolumeMax = 0.05;

/// Effects that select a contact model: s = 0 is the frictionless hertz model.
std::vector<CaseOverride> contactModel(const char* effect, const char* model, const char* key, double value, double s,
                                       EffectContext& ctx) {
  const std::string o = origin(effect, s);
  if (s == 0)
    return ctx.base().contact.model == "hertz" ? std::vector<CaseOverride>{}
                                                : std::vector<CaseOverride>{{"contact.model", std::string("hertz"), o}};
  return {{"contact.model", std::string(model), o}, {std::string("contact.") + key, value, o}};
}

std::vector<CaseOverride> contactPlasticity(double s, EffectContext& ctx) {
  const double py = ctx.base().material.youngs_modulus_Pa * std::pow(10.0, -1.0 - kYieldPressureDecades * s);
  return contactModel("contact-plasticity", "thornton_ning", "yield_pressure_Pa", py, s, ctx);
}

std::vector<CaseOverride> adhesion(double s, EffectContext& ctx) {
  return contactModel("adhesion", "jkr", "work_of_adhesion_J_per_m2", kWorkOfAdhesionMax * s, s, ctx);
}

std::vector<CaseOverride> liquidBridge(double s, EffectContext& ctx) {
  const double r = ctx.meanRadius();
  return {{"contact.liquid_bridge_volume_m3", kBridgeVolumeMax * s * r * r * r, origin("liquid-bridge", s)}};
}

std::vector<CaseOverride> sensor(double s, EffectContext& ctx) {
  const std::string o = origin("sensor", s);
  if (s == 0) return {{"rig.force_offset_N", 0.0, o}, {"rig.force_drift_N_per_s", 0.0, o}};
  const ReferenceLoad& r = ctx.reference();
  return {{"rig.force_offset_N", kSensorShare * s * r.force_N, o},
          {"rig.force_drift_N_per_s", kSensorShare * s * r.force_N / r.duration_s, o}};
}

/// placement: the agglomerate is shifted by s R_pin along +x after the case's own placement
/// (agglomerate.placement.offset_x_m; placement.hpp). With rest_on_pin its centroid lies s R_pin off the pin axis:
/// s = 1 puts it on the rim, so that about half of the agglomerate overhangs. s = 0: no change.
std::vector<CaseOverride> placement(double s, EffectContext& ctx) {
  if (s == 0) return {};
  const Case& c = ctx.base();
  const double base = c.agglomerate.placement ? c.agglomerate.placement->offset_x_m : 0.0;
  return {{"agglomerate.placement.offset_x_m", base + s * c.pin.radius_m, origin("placement", s)}};
}

}  // namespace

const ReferenceLoad& EffectContext::reference() {
  if (!have_ref_) ref_ = computeReferenceLoad(case_), have_ref_ = true;
  return ref_;
}

double EffectContext::meanRadius() {
  if (mean_radius_ <= 0) mean_radius_ = meanParticleRadius(case_);
  return mean_radius_;
}

double EffectContext::duration() {
  if (have_ref_) return ref_.duration_s;
  if (duration_ <= 0) duration_ = protocolDuration(case_);
  return duration_;
}

const std::vector<EffectSpec>& effectRegistry() {
  static const std::vector<EffectSpec> table{
      {"compliance", "rig.compliance_m_per_N",
       "C_m = s / (1 - s) * s_ref / F_ref: at the reference load F_ref the rig takes the share s of the crosshead "
       "displacement (reference_load.hpp: F_ref = rig-free elastic plate force at the first segment's target d_ref, "
       "s_ref = d_ref - initial gap); s in [0, 1), 0 = rigid",
       compliance},
      {"viscosity", "bond.model (elastic -> maxwell), bond.viscosity_Pa_s, bond.tau_*_s = 0",
       "tau = T 10^(2 - 4 s) on a log scale (T = protocol duration: tau = 100 T at s -> 0, T / 100 at s = 1), "
       "viscosity_Pa_s = tau E_bond; s = 0: viscosity inf (elastic; an elastic bond stays elastic); maxwell and zener "
       "keep their model, elastic_plastic is an error",
       viscosity},
      {"bond-plasticity", "bond.model = elastic_plastic, bond.yield_stress_Pa, bond.shear_yield_stress_Pa",
       "sigma_y = (1 - 0.9 s) tensile_strength_Pa, tau_y = (1 - 0.9 s) shear_strength_Pa (first yield from the "
       "strength at s -> 0 down to 10 % of it at s = 1); s = 0: no change, or yield stresses inf on an "
       "elastic_plastic bond; a viscous bond loses its viscosity",
       bondPlasticity},
      {"strength-scatter", "bond.strength_weibull_modulus",
       "Weibull modulus m = 3 / s (coefficient of variation ~1.2 / m = 0.4 s), at most 1000; s = 0: m = 0 (no "
       "scatter)",
       strengthScatter},
      {"friction", "contact.model = hertz_mindlin, contact.friction_coefficient",
       "mu = s (hertz_mindlin); s = 0: the frictionless hertz model", friction},
      {"contact-plasticity", "contact.model = thornton_ning, contact.yield_pressure_Pa",
       "p_y = E 10^(-1 - 2 s) (E = the particles' Young's modulus: from E / 10 at s -> 0 to E / 1000 at s = 1; "
       "Thornton & Ning 1998 limiting contact pressure); s = 0: the frictionless hertz model",
       contactPlasticity},
      {"adhesion", "contact.model = jkr, contact.work_of_adhesion_J_per_m2",
       "W = 0.2 s J/m^2 (JKR; twice a surface energy of 0.1 J/m^2 at s = 1); s = 0: the frictionless hertz model",
       adhesion},
      {"liquid-bridge", "contact.liquid_bridge_volume_m3",
       "V = 0.05 s r_mean^3 per bridge (r_mean the mean primary radius; Willett et al. 2000 capillary force with the "
       "case's surface tension and contact angle, water 0.072 N/m, 0 rad by default; at s = 1 V/(2R*)^3 = 0.05 "
       "between equal spheres); s = 0: dry",
       liquidBridge},
      {"sensor", "rig.force_offset_N, rig.force_drift_N_per_s",
       "offset = 0.02 s F_ref, drift = 0.02 s F_ref / T (at s = 1 the load cell is off by 2 % of the reference load "
       "at the start and by 4 % at the end of the protocol); s = 0: exact load cell",
       sensor},
      {"placement", "agglomerate.placement.offset_x_m",
       "offset_x_m += s R_pin: the agglomerate is moved by s times the pin radius along +x after the case's own "
       "placement (with rest_on_pin its centroid lies s R_pin off the pin axis; s = 1: on the rim, overhanging); "
       "s = 0: no change",
       placement},
  };
  return table;
}

const EffectSpec* findEffect(std::string_view name) {
  for (const EffectSpec& e : effectRegistry())
    if (e.name == name) return &e;
  return nullptr;
}

std::string effectNames() {
  std::string out;
  for (const EffectSpec& e : effectRegistry()) out += (out.empty() ? "" : ", ") + e.name;
  return out;
}

std::string formatEffectTable() {
  std::string out = "Effects: ibond run CASE --effect name=s (repeatable), strength s in [0, 1], 0 = off.\n\n";
  for (const EffectSpec& e : effectRegistry())
    out += fmt::format("effect \"{}\"\n  sets     {}\n  mapping  {}\n\n", e.name, e.keys, e.mapping);
  return out;
}

EffectRequest parseEffectRequest(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(fmt::format("--effect {}: expected name=s (effects: {})", text, effectNames()));
  EffectRequest r{text.substr(0, eq), 0.0};
  if (!findEffect(r.name))
    throw InputError(fmt::format("--effect {}: unknown effect '{}' (allowed: {})", text, r.name, effectNames()));
  const std::string num = text.substr(eq + 1);
  std::size_t used = 0;
  try {
    r.strength = std::stod(num, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != num.size())
    throw InputError(fmt::format("--effect {}: strength '{}' is not a number (allowed: [0, 1])", text, num));
  if (!(r.strength >= 0 && r.strength <= 1))
    throw InputError(fmt::format("--effect {}: strength {} is out of range (allowed: [0, 1])", text, r.strength));
  return r;
}

std::vector<CaseOverride> effectOverrides(const std::vector<EffectRequest>& requests, EffectContext& ctx) {
  std::vector<CaseOverride> all;
  for (std::size_t k = 0; k < requests.size(); ++k) {
    const EffectRequest& r = requests[k];
    const EffectSpec* e = findEffect(r.name);
    if (!e) throw InputError(fmt::format("--effect {}: unknown effect (allowed: {})", r.name, effectNames()));
    if (!(r.strength >= 0 && r.strength <= 1))
      throw InputError(fmt::format("--effect {}={}: strength out of range (allowed: [0, 1])", r.name, r.strength));
    for (std::size_t q = 0; q < k; ++q)
      if (requests[q].name == r.name) throw InputError(fmt::format("--effect {}: given twice", r.name));
    for (CaseOverride& o : e->apply(r.strength, ctx)) {
      for (const CaseOverride& p : all)
        if (p.key == o.key && p.value != o.value)
          throw InputError(fmt::format("{} and {} set {} to different values", p.origin, o.origin, o.key));
      all.push_back(std::move(o));
    }
  }
  return all;
}

Case readCaseWithEffects(const std::string& file, const std::vector<EffectRequest>& requests) {
  const Case base = readCase(file);
  if (requests.empty()) return base;
  EffectContext ctx(base);
  return readCase(file, effectOverrides(requests, ctx));
}

}  // namespace ibond
