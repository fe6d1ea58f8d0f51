// ibond command line:
//   ibond run CASE.toml --out DIR     run a compression case, write results (see src/io/outputs.hpp) and a plot
//   ibond run CASE.toml --out DIR --effect name=s   ... with effects applied (src/effects/effects.hpp; repeatable)
//   ibond run CASE.toml --out DIR --set section.key=value   ... with case keys replaced (src/io/set_option.hpp; repeatable)
//   ibond run CASE.toml --out DIR --integrator explicit [--mass-scaling F]   the explicit integrator (inertial mode)
//   ibond run CASE.toml --out DIR --wall-time-limit-s T   stop cleanly once T s of wall time have passed since ibond
//                                     started (checked after every integrator step), writing the outputs up to the
//                                     protocol time reached (solver_stats.json "wall_time_limit")
//   ibond compare CASE.toml --out DIR [--explicit-until-s T]   implicit vs explicit run (src/io/compare.hpp)
//   ibond models                      list every model and its parameters (name, unit, default, range)
//   ibond effects                     list every registered effect and its map s -> case keys
//   ibond build-agglomerate --sphere R | --shape F.stl | ... --primary-radius R --out DIR   agglomerate from a shape
//   ibond build-clump --shape F.stl | ... --spheres N --out DIR   multi-sphere approximation of a shape
// Exit status: 0 success, 2 bad input (message names file, line, key or option), 3 solver failure, 1 anything
// else. Bad input is detected before anything is written; outputs are written only after a successful run.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cli/build_agglomerate.hpp"
#include "cli/build_clump.hpp"
#include "core/build_info.hpp"
#include "core/errors.hpp"
#include "solver/case_check.hpp"
#include "effects/effects.hpp"
#include "io/atomic_file.hpp"
#include "io/placement_report.hpp"
#include "io/set_option.hpp"
#include "io/case.hpp"
#include "io/compare.hpp"
#include "io/outputs.hpp"
#include "models/registry.hpp"
#include "solver/case_run.hpp"
#include "solver/sundials_handles.hpp"
#include "solver/umfpack_solver.hpp"

namespace {

using namespace ibond;

/// Command-line choices that become case overrides.
struct CaseOptions {
  std::vector<std::string> effects;
  std::string integrator;   ///< empty: the case's
  double mass_scaling = 1;  ///< --mass-scaling F (non-physical)
  std::vector<std::string> sets;  ///< --set section.key=value (set_option.hpp)
};

/// --integrator X sets solver.integrator; "explicit" also sets solver.mode = "inertial" (what it integrates).
/// --mass-scaling F multiplies material.density_kg_m3 by F (recorded as non-physical).
std::vector<CaseOverride> cliOverrides(const CaseOptions& o, const Case& base) {
  std::vector<CaseOverride> ov;
  if (!o.integrator.empty()) {
    const std::string origin = "--integrator " + o.integrator;
    ov.push_back({"solver.integrator", o.integrator, origin});
    if (o.integrator == "explicit") ov.push_back({"solver.mode", std::string("inertial"), origin});
  }
  if (!(o.mass_scaling >= 1 && o.mass_scaling <= 1e12))
    throw InputError(fmt::format("--mass-scaling: {} is out of range (allowed: [1, 1e12], the factor on every "
                                 "particle mass)", o.mass_scaling));
  if (o.mass_scaling != 1)
    ov.push_back({"material.density_kg_m3", base.material.density_kg_m3 * o.mass_scaling,
                  fmt::format("--mass-scaling {} (non-physical)", o.mass_scaling)});
  return ov;
}

Case readCaseWith(const std::string& file, const CaseOptions& o, const std::vector<CaseOverride>& extra = {}) {
  std::vector<EffectRequest> requests;
  for (const std::string& e : o.effects) requests.push_back(parseEffectRequest(e));
  if (!requests.empty() && !o.sets.empty()) throw InputError("--set and --effect cannot be combined (give one)");
  const Case base = readCase(file);
  EffectContext ctx(base);
  std::vector<CaseOverride> ov = requests.empty() ? std::vector<CaseOverride>{} : effectOverrides(requests, ctx);
  for (const CaseOverride& x : parseSetOverrides(o.sets)) ov.push_back(x);
  for (const CaseOverride& x : cliOverrides(o, base)) ov.push_back(x);
  for (const CaseOverride& x : extra) ov.push_back(x);
  return ov.empty() ? base : readCase(file, ov);
}

void printOverrides(const Case& c) {
  for (const CaseOverride& o : c.overrides)
    std::fprintf(stderr, "ibond: %s: %s = %s\n", o.origin.c_str(), o.key.c_str(),
                 std::holds_alternative<double>(o.value) ? fmt::format("{}", std::get<double>(o.value)).c_str()
                                                         : std::get<std::string>(o.value).c_str());
}

std::string python() {
  // Debian's interpreter carries python3-matplotlib; another python3 first on PATH may not.
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

void plot(const char* script_name, const std::string& dir) {
  const std::string script = std::string(IBOND_SOURCE_DIR) + "/scripts/" + script_name;
  const std::string cmd = python() + " '" + script + "' '" + dir + "'";
  if (std::system(cmd.c_str()) != 0)
    std::fprintf(stderr, "ibond: warning: plotting failed (%s); the CSV results are complete\n", cmd.c_str());
}

/// A run whose energy balance misses by more than this fraction of the plate work is flagged: the 1 % that the
/// verification asks of a run (issue 2, item 7: plate work = stored + kinetic + dissipated + lost with broken
/// bonds; tests EnergyBalance.*, BdfOrder.*). Measured on the implicit runs of the case tests (2026-12-24): 1.6e-6
/// to 7.9e-3; -0.10 on the inertial explicit-comparison case at rtol 1e-1 with BDF order 5, -0.55 on the friction
/// case with slip_time_s = 1e-6; both close at BDF order 2 (-2.0e-3 and -4.6e-4), hence the hint (README "Outputs").
constexpr double kEnergyBalanceWarning = 1e-2;
/// The same for the explicit integrator, which detects breakages and contact onsets at step granularity: 3 %, the
/// bound of the peer-Yade case's answer (tests/cases/peer_yade.n250.answer.json: -1.4 % and -2.2 % measured at
/// damping ratios 0.064 and 0.2; -2.1 % on 2026-12-24).
constexpr double kExplicitEnergyBalanceWarning = 3e-2;

/// Warns on stderr (also with --quiet) when the run's energy balance misses by more than its bound above; `which`
/// names the run in ibond compare ("of the implicit run "), empty for ibond run.
void warnEnergyBalance(const CaseRun& run, const char* which = "") {
  const double miss = relativeBalanceError(run.result.samples);
  const double bound = run.c.solver.integrator == IntegratorChoice::Explicit ? kExplicitEnergyBalanceWarning
                                                                            : kEnergyBalanceWarning;
  if (std::abs(miss) > bound)
    std::fprintf(stderr,
                 "ibond: warning: the energy balance %smisses by %.2g of the plate work (more than %g): the run "
                 "did not resolve its own energy (solver_stats.json, energy_J); solver.max_order = 2 (BDF orders "
                 "3-5 are not A-stable) or a tighter solver.rtol may close it\n",
                 which, miss, bound);
}

void printDone(const CaseRun& run) {
  const RunResult& r = run.result;
  const auto summary = runSummary(run.c, *run.sys, run.segments, r);
  std::fprintf(stderr,
               "ibond: done in %.1f s: %ld steps, median step %.3g s = %.3g x explicit critical step, %ld bonds "
               "broken, peak force %.4g N, energy balance error %.2g of plate work\n",
               r.wall_s, r.stats.steps, summary["step_size_s"]["median"].get<double>(),
               summary["median_step_over_explicit_critical_step"].get<double>(),
               summary["events"]["bonds_broken"].get<long>(), summary["results"]["peak_force_N"].get<double>(),
               summary["energy_J"]["balance_error_relative_to_max_plate_work"].get<double>());
}

int runCommand(const std::string& case_file, const std::string& out_dir, bool do_plot, bool quiet,
               const CaseOptions& o, double wall_time_limit_s, double process_start) {
  if (!(wall_time_limit_s > 0))
    throw InputError(fmt::format("--wall-time-limit-s: {} is out of range (allowed: (0, inf] s of wall time from "
                                 "the start of ibond)", wall_time_limit_s));
  const Case c = readCaseWith(case_file, o);
  if (!quiet) printOverrides(c);
  const CaseRun run = runCase(c, quiet, HUGE_VAL, wall_time_limit_s, process_start);
  writeOutputs(out_dir, run.c, run.agglomerate, *run.sys, run.segments, run.result);
  if (run.c.plate.preload_displacement_m > 0 || run.agglomerate_report.placement)
    writePlacementReport(out_dir, placementReport(run.c, *run.sys, run.result.start_state,
                                                  run.setup.config.plate_z0_m - run.segments.front().d_start,
                                                  run.agglomerate_report.placement));
  if (!quiet) printDone(run);
  warnEnergyBalance(run);
  if (!quiet && !std::isnan(run.result.stopped_at_s))
    std::fprintf(stderr, "ibond: stopped by --wall-time-limit-s %g at t = %.6g s of %.6g s (plate displacement "
                 "%.4g m of %.4g m); the outputs cover the time reached\n", wall_time_limit_s,
                 run.result.stopped_at_s, run.protocol_end_s, run.result.samples.back().displacement,
                 run.result.protocol_max_displacement_m);
  if (do_plot) plot("plot_force_displacement.py", out_dir);
  if (do_plot && !run.result.snapshots.empty()) plot("plot_snapshots.py", out_dir);
  return 0;
}

/// Implicit run (the case's settings) and explicit run (inertial mode) into DIR/implicit, DIR/explicit; then
/// DIR/compare.json, compare.md and compare.png.
int compareCommand(const std::string& case_file, const std::string& out_dir, bool do_plot, bool quiet,
                   const CaseOptions& o, double until_s) {
  if (!(until_s > 0)) throw InputError(fmt::format("--explicit-until-s: {} is out of range (allowed: (0, inf] s)", until_s));
  if (!o.integrator.empty()) throw InputError("--integrator: not used by compare (it runs the case's own integrator and the explicit one)");
  const Case ci = readCaseWith(case_file, o);
  const Case ce = readCaseWith(case_file, o, {{"solver.integrator", std::string("explicit"), "ibond compare"},
                                              {"solver.mode", std::string("inertial"), "ibond compare"}});
  if (!quiet) printOverrides(ce);
  const CaseRun imp = runCase(ci, quiet);
  if (!quiet) printDone(imp);
  const CaseRun exp = runCase(ce, quiet, until_s);
  if (!quiet) printDone(exp);
  warnEnergyBalance(imp, "of the implicit run ");
  warnEnergyBalance(exp, "of the explicit run ");
  const std::filesystem::path dir(out_dir);
  writeOutputs(dir / "implicit", imp.c, imp.agglomerate, *imp.sys, imp.segments, imp.result);
  writeOutputs(dir / "explicit", exp.c, exp.agglomerate, *exp.sys, exp.segments, exp.result);
  const nlohmann::json j = compareRuns(imp, exp);
  writeFileAtomic(dir / "compare.json", j.dump(2) + "\n");
  writeFileAtomic(dir / "compare.md", compareMarkdown(j));
  if (!quiet)
    std::fprintf(stderr, "ibond: compare: RMS force difference %.3g of the peak, wall time ratio explicit/implicit "
                 "%.3g%s; %s/compare.md\n", j["difference"]["rms_force_over_implicit_peak"].get<double>(),
                 j["wall_time_ratio_explicit_over_implicit"].get<double>(), exp.capped ? " (extrapolated)" : "",
                 out_dir.c_str());
  if (do_plot) plot("plot_compare.py", out_dir);
  return 0;
}

void addCaseOptions(CLI::App* cmd, CaseOptions& o, bool integrator) {
  cmd->add_option("--effect", o.effects, "apply an effect of strength s in [0, 1]: name=s (see `ibond effects`)")
      ->expected(1)
      ->take_all();
  if (integrator)
    cmd->add_option("--integrator", o.integrator,
                    "override solver.integrator (auto, cvode, ida, explicit; explicit also sets solver.mode = "
                    "inertial)");
  cmd->add_option("--set", o.sets, "replace a case key: section.key=value (number or string), repeatable")
      ->expected(1)
      ->take_all();
  cmd->add_option("--mass-scaling", o.mass_scaling,
                  "multiply every particle mass by F >= 1 (non-physical; recorded in the outputs)");
}

}  // namespace

int main(int argc, char** argv) {
  const double process_start = ibond::wallClock();  // the origin of --wall-time-limit-s
  ibond::oneBlasThreadUnlessAsked();  // before any BLAS work (solver/umfpack_solver.hpp, "Threads")
  CLI::App app{"ibond: implicit solver for bonded-particle agglomerates (SUNDIALS IDAS/CVODES BDF + KLU). SI units throughout."};
  app.require_subcommand(1);
  app.set_version_flag("--version", versionLine(), "print the version, git commit and build type, and exit");
  app.failure_message([](const CLI::App* a, const CLI::Error& e) { return "error: " + CLI::FailureMessage::simple(a, e); });
  std::string case_file, out_dir;
  bool no_plot = false, quiet = false;
  CaseOptions opts;
  double until_s = HUGE_VAL;
  auto* run = app.add_subcommand("run", "run a compression case");
  run->add_option("case", case_file, "case file (TOML)")->required();
  run->add_option("--out", out_dir, "output directory (created; files written atomically)")->required();
  run->add_flag("--no-plot", no_plot, "do not call scripts/plot_force_displacement.py (nor plot_snapshots.py)");
  run->add_flag("--quiet", quiet, "no progress on stderr");
  addCaseOptions(run, opts, true);
  double wall_time_limit_s = HUGE_VAL;
  run->add_option("--wall-time-limit-s", wall_time_limit_s,
                  "wall-time budget [s] from the start of ibond: the run stops cleanly after the step that spends it "
                  "and writes its outputs up to the protocol time reached (solver_stats.json wall_time_limit)");
  auto* compare = app.add_subcommand("compare", "run a case with its implicit integrator and the explicit one, compare");
  compare->add_option("case", case_file, "case file (TOML)")->required();
  compare->add_option("--out", out_dir, "output directory: implicit/, explicit/, compare.json, compare.md, compare.png")
      ->required();
  compare->add_flag("--no-plot", no_plot, "do not call scripts/plot_compare.py");
  compare->add_flag("--quiet", quiet, "no progress on stderr");
  compare->add_option("--explicit-until-s", until_s,
                      "stop the explicit run at this protocol time [s]; its cost is extrapolated to the whole protocol");
  addCaseOptions(compare, opts, false);
  auto* check = app.add_subcommand("check", "check a case without running it: its errors, or a summary of what a run "
                                            "would integrate (nothing written)");
  check->add_option("case", case_file, "case file (TOML)")->required();
  addCaseOptions(check, opts, true);
  auto* effects = app.add_subcommand("effects", "list every registered effect and how s maps to case keys");
  auto* models = app.add_subcommand("models", "list every model and its parameters");
  bool markdown = false;
  models->add_flag("--markdown", markdown, "as Markdown tables (the README's model table)");
  ibond::BuildAgglomerateCommand build_agglomerate;
  build_agglomerate.add(app);
  ibond::BuildClumpCommand build_clump;
  build_clump.add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*models) {
      std::cout << (markdown ? ibond::formatModelMarkdown() : ibond::formatModelTable());
      return 0;
    }
    if (*build_agglomerate.app) return build_agglomerate.run();
    if (*build_clump.app) return build_clump.run();
    if (*effects) {
      std::cout << ibond::formatEffectTable();
      return 0;
    }
    if (*check) {
      std::cout << caseCheckReport(readCaseWith(case_file, opts));
      return 0;
    }
    if (*compare) return compareCommand(case_file, out_dir, !no_plot, quiet, opts, until_s);
    return runCommand(case_file, out_dir, !no_plot, quiet, opts, wall_time_limit_s, process_start);
  } catch (const ibond::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const ibond::SolverError& e) {
    std::cerr << "solver error: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
