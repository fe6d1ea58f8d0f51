// ibond command line:
//   ibond run CASE.toml --out DIR     run a compression case, write results (see src/io/outputs.hpp) and a plot
//   ibond run CASE.toml --out DIR --effect name=s   ... with effects applied (src/effects/effects.hpp; repeatable)
//   ibond models                      list every model and its parameters (name, unit, default, range)
//   ibond effects                     list every registered effect and its map s -> case keys
//   ibond build-agglomerate --sphere R | --shape F.stl | ... --primary-radius R --out DIR   agglomerate from a shape
//   ibond build-clump --shape F.stl | ... --spheres N --out DIR   multi-sphere approximation of a shape
// Exit status: 0 success, 2 bad input (message names file, line, key), 3 solver failure, 1 anything else.
// Bad input is detected before anything is written; outputs are written only after a successful run.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cli/build_agglomerate.hpp"
#include "cli/build_clump.hpp"
#include "io/set_option.hpp"
#include "core/errors.hpp"
#include "effects/effects.hpp"
#include "io/agglomerate_input.hpp"
#include "io/placement_report.hpp"
#include "io/case.hpp"
#include "io/outputs.hpp"
#include "io/setup.hpp"
#include "models/registry.hpp"
#include "solver/settle.hpp"
#include "solver/simulation.hpp"

namespace {

int runCase(const std::string& case_file, const std::string& out_dir, bool plot, bool quiet,
            const std::vector<std::string>& effect_args, const std::vector<std::string>& set_args) {
  using namespace ibond;
  std::vector<EffectRequest> effects;
  for (const std::string& e : effect_args) effects.push_back(parseEffectRequest(e));
  if (!effects.empty() && !set_args.empty()) throw InputError("--set and --effect cannot be combined (give one)");
  const Case c = set_args.empty() ? readCaseWithEffects(case_file, effects) : readCase(case_file, parseSetOverrides(set_args));
  if (!quiet)
    for (const CaseOverride& o : c.overrides)
      std::fprintf(stderr, "ibond: %s: %s = %s\n", o.origin.c_str(), o.key.c_str(),
                   std::holds_alternative<double>(o.value) ? fmt::format("{}", std::get<double>(o.value)).c_str()
                                                           : std::get<std::string>(o.value).c_str());
  AgglomerateReport rep;
  const Agglomerate a = loadAgglomerate(c, &rep);
  const Setup setup = makeSetup(c, a);
  System sys(a, setup.config);
  if (!quiet)
    std::fprintf(stderr, "ibond: %s: %d particles, %d bonds, %ld equations, Jacobian nnz %ld, mode %s\n",
                 case_file.c_str(), sys.numParticles(), sys.numBonds(), long(sys.size()), long(sys.pattern().nnz()),
                 c.solver.mode == SolverMode::QuasiStatic ? "quasi-static" : "inertial");
  RunSettings rs{c.solver, c.output.samples_per_segment, !quiet, {}};
  if (setup.config.mode == SolverMode::Inertial && setup.segments.front().d_start > 0)
    rs.start_state = settledInertialStart(a, setup.config, sys, c.solver, setup.segments.front());
  const RunResult r = runSimulation(sys, setup.segments, rs);
  writeOutputs(out_dir, c, a, sys, setup.segments, r);
  if (c.plate.preload_displacement_m > 0 || rep.placement)
    writePlacementReport(out_dir, placementReport(c, sys, r.start_state,
                                                         setup.config.plate_z0_m - setup.segments.front().d_start, rep.placement));
  const auto summary = runSummary(c, sys, setup.segments, r);
  if (!quiet)
    std::fprintf(stderr,
                 "ibond: done in %.1f s: %ld steps, median step %.3g s = %.3g x explicit critical step, %ld bonds "
                 "broken, peak force %.4g N, energy balance error %.2g of plate work\n",
                 r.wall_s, r.stats.steps, summary["step_size_s"]["median"].get<double>(),
                 summary["median_step_over_explicit_critical_step"].get<double>(),
                 summary["events"]["bonds_broken"].get<long>(), summary["results"]["peak_force_N"].get<double>(),
                 summary["energy_J"]["balance_error_relative_to_max_plate_work"].get<double>());
  if (plot) {
    const std::string script = std::string(IBOND_SOURCE_DIR) + "/scripts/plot_force_displacement.py";
    // Debian's interpreter carries python3-matplotlib; another python3 first on PATH may not.
    const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const std::string cmd = python + " '" + script + "' '" + out_dir + "'";
    if (std::system(cmd.c_str()) != 0)
      std::fprintf(stderr, "ibond: warning: plotting failed (%s); the CSV results are complete\n", cmd.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ibond: implicit solver for bonded-particle agglomerates (SUNDIALS IDAS/CVODES BDF + KLU). SI units throughout."};
  app.require_subcommand(1);
  app.failure_message([](const CLI::App* a, const CLI::Error& e) { return "error: " + CLI::FailureMessage::simple(a, e); });
  std::string case_file, out_dir;
  bool no_plot = false, quiet = false;
  std::vector<std::string> effect_args, set_args;
  auto* run = app.add_subcommand("run", "run a compression case");
  run->add_option("case", case_file, "case file (TOML)")->required();
  run->add_option("--out", out_dir, "output directory (created; files written atomically)")->required();
  run->add_flag("--no-plot", no_plot, "do not call scripts/plot_force_displacement.py");
  run->add_flag("--quiet", quiet, "no progress on stderr");
  run->add_option("--effect", effect_args, "apply an effect of strength s in [0, 1]: name=s (see `ibond effects`)")
      ->expected(1)
      ->take_all();
  run->add_option("--set", set_args, "replace a case key: section.key=value (number or string), repeatable")
      ->expected(1)
      ->take_all();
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
    return runCase(case_file, out_dir, !no_plot, quiet, effect_args, set_args);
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
