// Writing the run's results (formats in outputs.hpp).
#include "io/outputs.hpp"
#include "io/fragments.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include <SuiteSparse_config.h>
#include <sundials/sundials_config.h>

#include "core/build_info.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/load_cell.hpp"
#include "io/process_usage.hpp"
#include "io/snapshots.hpp"

namespace ibond {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / v.size();
}


/// Overrides that make the run non-physical (origin marked "non-physical", e.g. --mass-scaling).
std::vector<std::string> nonPhysicalOverrides(const Case& c) {
  std::vector<std::string> out;
  for (const CaseOverride& o : c.overrides)
    if (o.origin.find("non-physical") != std::string::npos)
      out.push_back(fmt::format("{}: {} = {}", o.origin, o.key,
                                std::holds_alternative<double>(o.value) ? fmt::format("{}", std::get<double>(o.value))
                                                                        : std::get<std::string>(o.value)));
  return out;
}

std::string forceDisplacementCsv(const RunResult& r, const Case& c) {
  const RigInput& rig = c.rig;
  std::string out;
  for (const std::string& what : nonPhysicalOverrides(c)) out += "# non-physical: " + what + "\n";
  out +=
      "time_s,plate_displacement_m,plate_force_N,pin_force_N,plate_force_true_N,pin_force_true_N,"
      "specimen_displacement_m,rig_deflection_m,intact_bonds,contacts,bond_energy_J,contact_energy_J,rig_energy_J,"
      "kinetic_energy_J,plate_work_J,drag_loss_J,maxwell_loss_J,damping_loss_J,friction_loss_J,event_relaxation_loss_J,"
      "broken_bond_energy_J,removed_particle_energy_J,energy_balance_error_J\n";
  for (const Sample& s : r.samples)
    out += fmt::format("{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{},{},{:.12g},{:.12g},"
                       "{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.6g}\n",
                       s.t, s.displacement, loadCellReading(rig, s.m.plate_force_N, s.t),
                       loadCellReading(rig, s.m.pin_force_N, s.t), s.m.plate_force_N, s.m.pin_force_N,
                       s.displacement - s.m.rig_deflection_m, s.m.rig_deflection_m, s.m.intact_bonds, s.m.contacts,
                       s.m.bond_energy_J, s.m.contact_energy_J, s.m.rig_energy_J, s.m.kinetic_energy_J, s.plate_work,
                       s.drag_loss, s.maxwell_loss, s.damping_loss, s.friction_loss, s.event_loss, s.broken_energy,
                       s.removed_energy, energyBalance(s).error);
  return out;
}

std::string eventsCsv(const RunResult& r) {
  std::string out =
      "time_s,plate_displacement_m,kind,id_a,id_b,target,tensile_stress_Pa,shear_stress_Pa,cascade_generation\n";
  for (const EventRecord& e : r.events)
    out += fmt::format("{:.15g},{:.12g},{},{},{},{},{:.8g},{:.8g},{}\n", e.t, e.displacement, e.kind, e.id_a, e.id_b,
                       e.target, e.sigma, e.tau, e.generation);
  return out;
}

std::string stepsCsv(const RunResult& r) {
  std::string out = "time_s,step_size_s,newton_convergence_failures,error_test_failures,wall_s\n";
  for (const StepRecord& s : r.step_log)
    out += fmt::format("{:.15g},{:.6g},{},{},{:.6g}\n", s.t, s.h, s.newton_conv_fails, s.err_test_fails, s.wall_s);
  return out;
}

}  // namespace

nlohmann::json explicitSummary(const RunResult& r) {
  if (!r.explicit_stats) return nullptr;
  const ExplicitStats& e = *r.explicit_stats;
  return {{"scheme", "velocity Verlet; rotation by the composed rotation vector; internal variables by forward Euler; "
                     "events at step granularity (roots after every step)"},
          {"safety_factor", e.safety_factor},
          {"damping_factor", e.damping_factor},
          {"step_min_s", e.step_min_s},
          {"step_max_s", e.step_max_s},
          {"critical_step_bonds_s", e.critical_step_bonds_s},
          {"critical_step_min_s", e.critical_step_min_s},
          {"contact_limited_steps", e.contact_limited_steps},
          {"wall_s_per_step", r.stats.steps > 0 ? r.wall_s / r.stats.steps : 0.0}};
}

nlohmann::json provenance() {
  const BuildInfo& b = buildInfo();
  return {{"version", b.version},
          {"git_commit", b.git_commit},
          {"git_dirty", b.git_dirty},
          {"build_type", b.build_type},
          {"sundials", SUNDIALS_VERSION},
          {"suitesparse", fmt::format("{}.{}.{}", SUITESPARSE_MAIN_VERSION, SUITESPARSE_SUB_VERSION,
                                      SUITESPARSE_SUBSUB_VERSION)}};
}

nlohmann::json runSummary(const Case& c, const System& sys, const std::vector<Segment>& segs, const RunResult& r) {
  using nlohmann::json;
  json j;
  j["case"] = c.file.string();
  j["title"] = c.title;
  j["mode"] = sys.mode() == SolverMode::QuasiStatic ? "quasi-static" : "inertial";
  j["ibond"] = provenance();
  j["integrator"] = r.integrator;
  if (c.solver.integrator != IntegratorChoice::Explicit) j["bdf_max_order"] = bdfMaxOrder(c.solver);
  j["sparse_lu"] = {{"package", r.sparse_lu.package}, {"ordering", r.sparse_lu.ordering}};
  j["particles"] = sys.numParticles();
  j["bonds"] = sys.numBonds();
  j["equations"] = sys.size();
  j["jacobian_nnz"] = sys.pattern().nnz();
  const IntegratorStats& s = r.stats;
  long breakage_events = static_cast<long>(r.event_costs.size()), bonds_broken = 0, contact_events = 0;
  for (const EventRecord& e : r.events) {
    bonds_broken += e.kind.rfind("bond_", 0) == 0;
    contact_events += e.kind.rfind("contact_", 0) == 0;
  }
  j["integrator_counters"] = {{"steps", s.steps},           {"rhs_evals", s.rhs_evals},
                {"jacobian_evals", s.jac_evals}, {"linear_setups", s.lin_setups},
                {"newton_iterations", s.newton_iters}, {"linear_iterations", s.linear_iters},
                {"linear_convergence_failures", s.linear_conv_fails},
                {"newton_convergence_failures", s.newton_conv_fails},
                {"error_test_failures", s.err_test_fails}, {"root_function_evals", s.root_evals},
                {"root_events", static_cast<long>(r.events.size())}, {"reinitialisations", s.reinits}};
  std::vector<double> sizes;
  for (const StepRecord& st : r.step_log) sizes.push_back(st.h);
  const double hmed = median(sizes);
  j["step_size_s"] = {{"median", hmed},
                      {"min", sizes.empty() ? 0 : *std::min_element(sizes.begin(), sizes.end())},
                      {"max", sizes.empty() ? 0 : *std::max_element(sizes.begin(), sizes.end())}};
  j["explicit_critical_step_s"] = r.explicit_step_s;
  j["median_step_over_explicit_critical_step"] = hmed / r.explicit_step_s;
  std::vector<double> steps, walls;
  for (const EventCost& e : r.event_costs) steps.push_back(double(e.steps_to_recover)), walls.push_back(e.wall_s);
  j["events"] = {{"bonds_broken", bonds_broken},
                 {"breakage_events", breakage_events},
                 {"contact_events", contact_events},
                 {"steps_per_breakage_event_median", median(steps)},
                 {"steps_per_breakage_event_mean", mean(steps)},
                 {"time_per_breakage_event_s_median", median(walls)},
                 {"time_per_breakage_event_s_mean", mean(walls)},
                 {"relaxation_iterations", r.relax_iterations},
                 {"relaxation_factorizations", r.relax_factorizations},
                 {"relaxation_krylov_iterations", r.relax_krylov_iterations},
                 {"relaxation_local_iterations", r.relax_local_iterations},
                 {"relaxation_local_factorizations", r.relax_local_factorizations},
                 {"relaxation_failures", r.relax_failures},
                 {"slow_manifold_starts", r.slow_manifold_starts},
                 {"integrator_recoveries", r.recoveries},
                 {"loose_particles_removed", r.removed_particles}};
  j["neighbour_list"] = {{"skin_m", sys.neighbourSkin()},
                         {"rebuilds", r.neighbour_rebuilds},
                         {"rebuilds_with_new_candidates", r.neighbour_restarts},
                         {"rebuilds_pattern_kept", r.neighbour_patterns_kept},
                         {"pattern_completions", r.neighbour_pattern_completions},
                         {"pair_candidates_initial", r.pair_candidates_initial},
                         {"pair_candidates_final", r.pair_candidates_final},
                         {"pair_candidates_max", r.pair_candidates_max}};
  {  // which components limited the step size (largest weighted local error per step)
    const StepLimiters& L = r.limiters;
    std::vector<std::pair<long, int>> top;
    for (int p = 0; p < static_cast<int>(L.per_particle.size()); ++p)
      if (L.per_particle[p] > 0) top.emplace_back(L.per_particle[p], p);
    std::sort(top.rbegin(), top.rend());
    json tj = json::array();
    for (std::size_t k = 0; k < std::min<std::size_t>(5, top.size()); ++k)
      tj.push_back({{"particle_id", sys.particleIds()[top[k].second]}, {"steps", top[k].first}});
    j["step_limiting_components"] = {{"position", L.position},           {"rotation", L.rotation},
                                     {"velocity", L.velocity},           {"angular_velocity", L.angular_velocity}, {"contact_slip", L.slip},
                                     {"maxwell_internal", L.maxwell},    {"top_particles", tj}};
  }
  json effects = json::array();
  for (const CaseOverride& o : c.overrides) {
    json v;
    if (const double* x = std::get_if<double>(&o.value)) v = *x; else v = std::get<std::string>(o.value);
    effects.push_back({{"origin", o.origin}, {"key", o.key}, {"value", v}});
  }
  j["case_overrides"] = effects;
  j["non_physical"] = nonPhysicalOverrides(c);
  if (r.explicit_stats) j["explicit"] = explicitSummary(r);
  j["rig"] = {{"compliance_m_per_N", c.rig.compliance_m_per_N},
              {"force_offset_N", c.rig.force_offset_N},
              {"force_drift_N_per_s", c.rig.force_drift_N_per_s},
              {"final_deflection_m", r.samples.empty() ? 0.0 : r.samples.back().m.rig_deflection_m}};
  const Timers& t = r.timers;
  const ProcessUsage usage = processUsage();  // of the process so far (includes building the agglomerate)
  j["time_s"] = {{"wall", r.wall_s},
                 {"rhs", t.rhs},
                 {"jacobian_assembly", t.jacobian},
                 {"klu_factorization", t.klu_setup},
                 {"klu_solve", t.klu_solve},
                 {"root_functions", t.roots},
                 {"event_handling", t.events},
                 // the relaxations' sparse LU: the event relaxations' (inside event_handling) and the settling's
                 {"relaxation_factorization", r.relax_timers.klu_setup},
                 {"relaxation_solve", r.relax_timers.klu_solve},
                 {"klu_share_of_wall", (t.klu_setup + t.klu_solve) / r.wall_s},
                 {"integrator_klu_factorizations", t.klu_factorizations},
                 {"cpu_user", usage.cpu_user_s},
                 {"cpu_system", usage.cpu_system_s}};
  // The integrator's sparse LU factor (the event relaxations factorise the fast block; not counted here), and the
  // matrix it factorised: the Newton matrix, or its Schur complement (solver.schur_reduction).
  j["klu_factor"] = {{"lu_nnz_max", t.klu_lu_nnz_max},
                     {"offdiagonal_nnz_max", t.klu_offdiagonal_nnz_max},
                     {"factorised_equations", t.lu_matrix_size_max},
                     {"factorised_matrix_nnz", t.lu_matrix_nnz_max},
                     {"cholesky_factorizations", t.cholesky_factorizations},
                     {"cholesky_fallbacks", t.cholesky_fallbacks},
                     {"fill_over_jacobian_nnz", double(t.klu_lu_nnz_max + t.klu_offdiagonal_nnz_max) /
                                                    double(std::max<long>(1, sys.pattern().nnz()))}};
  j["memory"] = {{"peak_rss_bytes", usage.peak_rss_bytes}};
  {  // the wall-time budget (ibond run --wall-time-limit-s)
    const bool stopped = !std::isnan(r.stopped_at_s);
    const double t_end = stopped ? r.stopped_at_s : (r.samples.empty() ? 0.0 : r.samples.back().t);
    const double d_end = r.samples.empty() ? 0.0 : r.samples.back().displacement;
    const double t0 = segs.empty() ? 0.0 : segs.front().t_start;
    const auto finite = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
    j["wall_time_limit"] = {
        {"limit_s", finite(r.wall_time_limit_s)},
        {"stopped", stopped},
        {"stopped_inside_event", r.stopped_inside_event},
        {"reached_time_s", t_end},
        {"reached_plate_displacement_m", d_end},
        {"protocol_end_s", finite(r.protocol_end_s)},
        {"protocol_max_plate_displacement_m", finite(r.protocol_max_displacement_m)},
        {"protocol_time_fraction_reached",
         std::isfinite(r.protocol_end_s) && r.protocol_end_s > t0 ? finite((t_end - t0) / (r.protocol_end_s - t0))
                                                                   : json(nullptr)}};
  }
  if (!r.samples.empty()) {
    const Sample& e = r.samples.back();
    const EnergyBalance b = energyBalance(e);
    const double wmax = maxPlateWork(r.samples);
    j["energy_J"] = {{"plate_work", e.plate_work},
                     {"bond_elastic", e.m.bond_energy_J},
                     {"contact_elastic", e.m.contact_energy_J},
                     {"rig_spring", e.m.rig_energy_J},
                     {"kinetic", e.m.kinetic_energy_J},
                     {"drag_loss", e.drag_loss},
                     {"maxwell_loss", e.maxwell_loss},
                     {"damping_loss", e.damping_loss},
                     {"friction_loss", e.friction_loss},
                     {"event_relaxation_loss", e.event_loss},
                     {"broken_bond_energy", e.broken_energy},
                     {"removed_particle_energy", e.removed_energy},
                     {"balance_error", b.error},
                     {"max_plate_work", wmax},
                     {"balance_error_relative_to_max_plate_work", relativeBalanceError(r.samples)}};
    // Key results: peak force and where it occurs, force at every segment end.
    const auto peak = std::max_element(r.samples.begin(), r.samples.end(), [](const Sample& a, const Sample& b) {
      return a.m.plate_force_N < b.m.plate_force_N;
    });
    json segsj = json::array();
    for (const Segment& sg : segs) {
      const auto at = std::min_element(r.samples.begin(), r.samples.end(), [&](const Sample& a, const Sample& b) {
        return std::abs(a.t - sg.t_end) < std::abs(b.t - sg.t_end);
      });
      segsj.push_back({{"name", sg.name}, {"t_end_s", sg.t_end}, {"displacement_end_m", at->displacement},
                       {"plate_force_end_N", at->m.plate_force_N}, {"intact_bonds_end", at->m.intact_bonds}});
    }
    j["results"] = {{"peak_force_N", peak->m.plate_force_N},
                    {"displacement_at_peak_m", peak->displacement},
                    {"bonds_broken", bonds_broken},
                    {"segments", segsj}};
    const FragmentSummary fr = fragmentSummary(sys, r.events);
    j["results"]["fragments"] = {{"count", fr.count},
                                 {"largest_particles", fr.largest_particles},
                                 {"single_particles", fr.single_particles},
                                 {"contacts_between_fragments", fr.contacts_between_fragments}};
    // The first breakage and the largest force before it: the deterministic part of the curve (after it, the
    // cascades depend on the path of the event relaxation; the global peak may come from reloaded fragments).
    const auto first = std::find_if(r.events.begin(), r.events.end(),
                                    [](const EventRecord& ev) { return ev.isBondBreakage(); });
    if (first != r.events.end()) {
      double pre = 0;
      for (const Sample& s : r.samples)
        if (s.t < first->t) pre = std::max(pre, s.m.plate_force_N);
      j["results"]["first_breakage"] = {{"time_s", first->t},
                                        {"plate_displacement_m", first->displacement},
                                        {"bond", first->id_a},
                                        {"mode", first->kind.substr(5)},
                                        {"plate_force_N", r.first_break_plate_force},
                                        {"peak_force_before_N", pre}};
    } else {
      j["results"]["first_breakage"] = nullptr;
    }
  }
  return j;
}

nlohmann::json clumpSummary(const Case& c, const Agglomerate& a) {
  const Clump& k = a.clumps.front();
  const double rho = c.material.density_kg_m3;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(rho * k.second_moment_m5);
  nlohmann::json j;
  j["bodies"] = a.clumps.size();
  j["members"] = k.radii.size();
  j["volume_m3"] = k.volume_m3;
  j["mass_kg"] = rho * k.volume_m3;
  j["principal_inertia_kg_m2"] = {eig.eigenvalues()[0], eig.eigenvalues()[1], eig.eigenvalues()[2]};
  double sum = 0;
  for (double r : k.radii) sum += 4.0 / 3.0 * 3.141592653589793 * r * r * r;
  j["sum_of_member_volumes_m3"] = sum;
  if (const auto& g = c.agglomerate.generate; g && c.agglomerate.clump_spheres > 0) {
    const double Ve = 4.0 / 3.0 * 3.141592653589793 * g->semi_axes.prod();
    j["envelope_volume_m3"] = Ve;
    j["volume_error_vs_envelope"] = k.volume_m3 / Ve - 1;
  }
  return j;
}

void writeOutputs(const std::filesystem::path& dir, const Case& c, const Agglomerate& a, const System& sys,
                  const std::vector<Segment>& segs, const RunResult& r) {
  std::filesystem::create_directories(dir);
  writeFileAtomic(dir / "force_displacement.csv", forceDisplacementCsv(r, c));
  writeFileAtomic(dir / "events.csv", eventsCsv(r));
  writeFileAtomic(dir / "steps.csv", stepsCsv(r));
  nlohmann::json summary = runSummary(c, sys, segs, r);
  if (!a.clumps.empty()) summary["clump"] = clumpSummary(c, a);
  writeFileAtomic(dir / "solver_stats.json", summary.dump(2) + "\n");
  std::string parts = "id,x_m,y_m,z_m,radius_m,removed\n";
  const int D = sys.dofs();
  for (int p = 0; p < sys.numParticles(); ++p) {
    const double* y = r.final_state.data() + Index(p) * D;
    parts += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{}\n", sys.particleIds()[p], y[0], y[1], y[2],
                         sys.radius(p), sys.isRemoved(p) ? 1 : 0);
  }
  writeFileAtomic(dir / "final_particles.csv", parts);
  std::string bonds = "i,j,radius_m,broken,break_time_s,break_mode\n";
  for (int b = 0; b < sys.numBonds(); ++b) {
    const auto [i, j] = sys.bondEnds(b);
    const bool broken = !std::isnan(r.bond_break_time[b]);
    bonds += fmt::format("{},{},{:.17g},{},{},{}\n", sys.particleIds()[i], sys.particleIds()[j], a.bonds[b].radius,
                         broken ? 1 : 0, broken ? fmt::format("{:.15g}", r.bond_break_time[b]) : "",
                         r.bond_break_mode[b]);
  }
  writeFileAtomic(dir / "final_bonds.csv", bonds);
  writeSnapshots(dir, sys, r.snapshots);
}

}  // namespace ibond
