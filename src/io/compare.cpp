// Implicit vs explicit comparison of one case (measures in compare.hpp).
#include "io/compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "io/outputs.hpp"

namespace ibond {
namespace {

const char* modeName(SolverMode m) { return m == SolverMode::QuasiStatic ? "quasi-static" : "inertial"; }

/// F of the samples at time t, linear between samples (clamped at the ends).
double forceAt(const std::vector<Sample>& s, double t) {
  const auto it = std::lower_bound(s.begin(), s.end(), t, [](const Sample& x, double v) { return x.t < v; });
  if (it == s.begin()) return s.front().m.plate_force_N;
  if (it == s.end()) return s.back().m.plate_force_N;
  const Sample &b = *it, &a = *(it - 1);
  const double w = b.t > a.t ? (t - a.t) / (b.t - a.t) : 1.0;
  return a.m.plate_force_N + w * (b.m.plate_force_N - a.m.plate_force_N);
}

/// Displacement where F first reaches f (linear between samples), NaN if never.
double displacementAtForce(const std::vector<Sample>& s, double f) {
  for (std::size_t k = 1; k < s.size(); ++k)
    if (s[k].m.plate_force_N >= f) {
      const Sample &a = s[k - 1], &b = s[k];
      const double w = b.m.plate_force_N > a.m.plate_force_N ? (f - a.m.plate_force_N) / (b.m.plate_force_N - a.m.plate_force_N) : 1.0;
      return a.displacement + std::clamp(w, 0.0, 1.0) * (b.displacement - a.displacement);
    }
  return std::nan("");
}

nlohmann::json runJson(const CaseRun& run, const CurveSummary& cs, int first_k) {
  const RunResult& r = run.result;
  const std::vector<long> order = brokenBondOrder(r);
  nlohmann::json j = {{"integrator", r.integrator},
                      {"mode", modeName(run.c.solver.mode)},
                      {"wall_s", r.wall_s},
                      {"steps", r.stats.steps},
                      {"rhs_evals", r.stats.rhs_evals},
                      {"simulated_until_s", run.segments.back().t_end},
                      {"peak_force_N", cs.peak_force_N},
                      {"displacement_at_peak_m", cs.displacement_at_peak_m},
                      {"initial_stiffness_N_per_m", cs.initial_stiffness_N_per_m},
                      {"bonds_broken", long(order.size())},
                      {"first_broken_bonds", std::vector<long>(order.begin(), order.begin() + std::min<std::size_t>(first_k, order.size()))}};
  if (r.explicit_stats) j["explicit"] = explicitSummary(r);
  return j;
}

}  // namespace

CurveSummary curveSummary(const std::vector<Sample>& s) {
  CurveSummary c;
  if (s.empty()) return c;
  const auto peak = std::max_element(s.begin(), s.end(), [](const Sample& a, const Sample& b) {
    return a.m.plate_force_N < b.m.plate_force_N;
  });
  c.peak_force_N = peak->m.plate_force_N;
  c.displacement_at_peak_m = peak->displacement;
  const std::vector<Sample> loading(s.begin(), peak + 1);
  const double d10 = displacementAtForce(loading, 0.1 * c.peak_force_N);
  const double d50 = displacementAtForce(loading, 0.5 * c.peak_force_N);
  c.initial_stiffness_N_per_m = d50 > d10 ? 0.4 * c.peak_force_N / (d50 - d10) : std::nan("");
  return c;
}

CurveDifference curveDifference(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  CurveDifference d;
  if (a.empty() || b.empty()) return d;
  d.until_s = std::min(a.back().t, b.back().t);
  double peak = 0, sum = 0, mx = 0;
  for (const Sample& s : a) {
    if (s.t > d.until_s * (1 + 1e-12)) break;
    const double e = forceAt(b, s.t) - s.m.plate_force_N;
    peak = std::max(peak, std::abs(s.m.plate_force_N));
    sum += e * e, mx = std::max(mx, std::abs(e));
    ++d.samples;
  }
  if (d.samples == 0 || peak == 0) return d;
  d.rms_over_peak = std::sqrt(sum / d.samples) / peak;
  d.max_over_peak = mx / peak;
  return d;
}

std::vector<long> brokenBondOrder(const RunResult& r) {
  std::vector<long> order;
  for (const EventRecord& e : r.events)
    if (e.kind.rfind("bond_", 0) == 0) order.push_back(e.id_a);
  return order;
}

nlohmann::json compareRuns(const CaseRun& imp, const CaseRun& exp, int first_k) {
  const CurveSummary ci = curveSummary(imp.result.samples), ce = curveSummary(exp.result.samples);
  const CurveDifference d = curveDifference(imp.result.samples, exp.result.samples);
  const std::vector<long> oi = brokenBondOrder(imp.result), oe = brokenBondOrder(exp.result);
  const std::size_t k = std::min<std::size_t>(first_k, std::min(oi.size(), oe.size()));
  std::size_t prefix = 0;
  while (prefix < k && oi[prefix] == oe[prefix]) ++prefix;
  const std::set<long> si(oi.begin(), oi.begin() + std::min<std::size_t>(first_k, oi.size()));
  long shared = 0;
  for (std::size_t q = 0; q < std::min<std::size_t>(first_k, oe.size()); ++q) shared += si.count(oe[q]);
  const double t0 = exp.setup.segments.front().t_start, t_run = exp.segments.back().t_end;
  const double scale = exp.capped ? (exp.protocol_end_s - t0) / (t_run - t0) : 1.0;
  const double exp_wall = exp.result.wall_s * scale;
  nlohmann::json j;
  j["case"] = imp.c.file.string();
  j["implicit"] = runJson(imp, ci, first_k);
  j["explicit"] = runJson(exp, ce, first_k);
  j["explicit"]["capped"] = exp.capped;
  j["explicit"]["protocol_end_s"] = exp.protocol_end_s;
  j["explicit"]["wall_s_whole_protocol"] = exp_wall;
  j["explicit"]["wall_s_whole_protocol_extrapolated"] = exp.capped;
  j["explicit"]["steps_whole_protocol"] = double(exp.result.stats.steps) * scale;
  j["modes_differ"] = imp.c.solver.mode != exp.c.solver.mode;
  j["difference"] = {{"compared_until_s", d.until_s},
                     {"samples", d.samples},
                     {"rms_force_over_implicit_peak", d.rms_over_peak},
                     {"max_force_over_implicit_peak", d.max_over_peak},
                     {"peak_force_relative", (ce.peak_force_N - ci.peak_force_N) / ci.peak_force_N},
                     {"initial_stiffness_relative",
                      (ce.initial_stiffness_N_per_m - ci.initial_stiffness_N_per_m) / ci.initial_stiffness_N_per_m},
                     {"broken_bonds_first_k", long(first_k)},
                     {"broken_bonds_same_order_prefix", long(prefix)},
                     {"broken_bonds_shared_in_first_k", shared}};
  j["wall_time_ratio_explicit_over_implicit"] = exp_wall / imp.result.wall_s;
  j["wall_time_ratio_extrapolated"] = exp.capped;
  return j;
}

std::string compareMarkdown(const nlohmann::json& j) {
  const auto& I = j["implicit"];
  const auto& E = j["explicit"];
  const auto& D = j["difference"];
  auto num = [](const nlohmann::json& v) {
    return v.is_number() ? fmt::format("{:.4g}", v.get<double>()) : v.dump();
  };
  const bool capped = E["capped"].get<bool>();
  std::string md = fmt::format("# Implicit vs explicit: {}\n\n", j["case"].get<std::string>());
  if (j["modes_differ"].get<bool>())
    md += fmt::format("The case is {}: the implicit run is the quasi-static one (overdamped, no inertia), the "
                      "explicit run integrates the inertial mode (masses as given, dashpots), so their difference "
                      "includes the inertia and damping of the real-speed test, not only the integrators.\n\n",
                      I["mode"].get<std::string>());
  else
    md += "Both runs integrate the same equations (the inertial mode); the difference is the integrators'.\n\n";
  if (capped)
    md += fmt::format("The explicit run was capped at t = {} s of the protocol's {} s; its wall time and step count "
                      "for the whole protocol are **extrapolated** (cost proportional to simulated time), and the "
                      "curves are compared up to the cap.\n\n",
                      num(E["simulated_until_s"]), num(E["protocol_end_s"]));
  md += "| quantity | implicit | explicit |\n|---|---|---|\n";
  md += fmt::format("| integrator, mode | {} {} | {} {} |\n", I["integrator"].get<std::string>(),
                    I["mode"].get<std::string>(), E["integrator"].get<std::string>(), E["mode"].get<std::string>());
  for (const char* k : {"peak_force_N", "displacement_at_peak_m", "initial_stiffness_N_per_m", "bonds_broken", "steps",
                        "wall_s", "simulated_until_s"})
    md += fmt::format("| {} | {} | {} |\n", k, num(I[k]), num(E[k]));
  md += fmt::format("| first broken bonds | {} | {} |\n", I["first_broken_bonds"].dump(), E["first_broken_bonds"].dump());
  if (E.contains("explicit"))
    md += fmt::format("| explicit step [s] (min / max), safety factor, critical step of the bonds [s] | | {} / {}, {}, {} |\n",
                      num(E["explicit"]["step_min_s"]), num(E["explicit"]["step_max_s"]),
                      num(E["explicit"]["safety_factor"]), num(E["explicit"]["critical_step_bonds_s"]));
  md += fmt::format("\n- RMS force difference: {} of the implicit peak; largest: {} (over {} samples up to t = {} s)\n",
                    num(D["rms_force_over_implicit_peak"]), num(D["max_force_over_implicit_peak"]), num(D["samples"]),
                    num(D["compared_until_s"]));
  md += fmt::format("- peak force: explicit {} relative to implicit; initial stiffness: {}\n",
                    num(D["peak_force_relative"]), num(D["initial_stiffness_relative"]));
  md += fmt::format("- broken bonds: the first {} in the same order, {} of the first {} shared\n",
                    num(D["broken_bonds_same_order_prefix"]), num(D["broken_bonds_shared_in_first_k"]),
                    num(D["broken_bonds_first_k"]));
  md += fmt::format("- wall time of the whole protocol: explicit {} s{} vs implicit {} s: ratio {}{}\n",
                    num(E["wall_s_whole_protocol"]), capped ? " (extrapolated)" : "", num(I["wall_s"]),
                    num(j["wall_time_ratio_explicit_over_implicit"]), capped ? " (extrapolated)" : "");
  return md;
}

}  // namespace ibond
