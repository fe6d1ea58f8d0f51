// `ibond compare`: the implicit run of a case (its own settings) against the explicit run of the same case
// (solver/explicit_integrator.hpp), as compare.json and compare.md. Measures (SI):
//   force difference   e(t_i) = F_exp(t_i) - F_imp(t_i) on the implicit samples t_i up to the end of the shorter
//                      run (F_exp linear in t between its samples); rms = sqrt(mean e^2), max = max |e|, both
//                      divided by the implicit peak plate force over that range
//   peak force         max F over the samples, and the plate displacement there
//   initial stiffness  secant (0.5 - 0.1) F_peak / (d_50 - d_10), d_x the displacement where F first reaches x F_peak
//                      (linear between samples; the loading branch up to the peak)
//   broken bonds       count and order (event order) of the bond breakages; the first k of both, the length of the
//                      common prefix and how many of the first k are shared
//   wall times         measured; a capped explicit run (until_s < end of the protocol) is extrapolated to the whole
//                      protocol as wall x (T_end - T_0) / (t_cap - T_0) (a constant step: cost ~ simulated time),
//                      labelled "extrapolated"
#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "solver/case_run.hpp"

namespace ibond {

struct CurveSummary {
  double peak_force_N = 0, displacement_at_peak_m = 0, initial_stiffness_N_per_m = 0;
};
/// Peak and initial stiffness of a run's plate-force curve (header).
CurveSummary curveSummary(const std::vector<Sample>& samples);

struct CurveDifference {
  double rms_over_peak = 0, max_over_peak = 0, until_s = 0;
  long samples = 0;
};
/// Force difference of b from a over a's samples up to the end of the shorter run (header).
CurveDifference curveDifference(const std::vector<Sample>& a, const std::vector<Sample>& b);

/// Bond indices in the order they broke (events bond_*).
std::vector<long> brokenBondOrder(const RunResult& r);

/// compare.json of the implicit and explicit runs (first_k: how many broken bonds to list).
nlohmann::json compareRuns(const CaseRun& implicit, const CaseRun& expl, int first_k = 10);
/// compare.md from compare.json.
std::string compareMarkdown(const nlohmann::json& j);

}  // namespace ibond
