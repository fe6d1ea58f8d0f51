"""CTest bench.report (tests/bench.cmake): scripts/bench_report.py on small made-up inputs in a temporary directory
(an `ibond compare --explicit-until-s` directory, a full `ibond compare` directory, a peer run with a Yade folder,
each with the run.json of scripts/bench's GNU time wrapper), then checks the arithmetic and the labels of
results.json and results.md against values computed here from the same inputs: the real-speed ratio and its
extrapolation label, the cost per Newton iteration over the KLU time, the equal-accuracy RMS and ratio, Yade's cost
measured for a whole stroke and derived (steps to d = d / v / dt times its wall time per step) for a shorter one,
the under-load flag, the kernels section (Google Benchmark JSON: times per call in their units, the UMFPACK / KLU
ratios per N and the reduced (Schur) / full ones, a size with UMFPACK only), and the state of every target. Usage: check_bench_report.py BENCH_REPORT_PY"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile


def dump(path, obj):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(obj, f)


def run_json(path, wall, cpu, load):
    dump(os.path.join(path, "run.json"), {"command": "made up", "exit_status": 0, "process_wall_s": wall,
                                          "cpu_user_s": cpu, "cpu_system_s": 0.0, "max_rss_bytes": 2 ** 20,
                                          "load_average_before": [load, load, load],
                                          "load_average_after": [load, load, load], "start_utc": "2026-01-01T00:00:00Z"})


def side(integrator, wall, steps, peak):
    return {"integrator": integrator, "mode": "inertial", "wall_s": wall, "steps": steps, "peak_force_N": peak,
            "bonds_broken": 3}


def compare(case, imp, exp, until, end, rms, ratio):
    e = dict(exp, simulated_until_s=until, protocol_end_s=end, steps_whole_protocol=exp["steps"] * end / until,
             wall_s_whole_protocol=exp["wall_s"] * end / until, wall_s_whole_protocol_extrapolated=until < end,
             explicit={"scheme": "velocity Verlet", "wall_s_per_step": exp["wall_s"] / exp["steps"]})
    return {"case": case, "implicit": imp, "explicit": e, "wall_time_ratio_explicit_over_implicit": ratio,
            "wall_time_ratio_extrapolated": until < end,
            "difference": {"rms_force_over_implicit_peak": rms, "max_force_over_implicit_peak": 2 * rms, "samples": 9,
                           "compared_until_s": until, "broken_bonds_first_k": 3, "broken_bonds_same_order_prefix": 3}}


def stats(wall, newton, klu_f, klu_s, events, nf, steps, relax_f=3.0, relax_s=7.0):
    return {"time_s": {"wall": wall, "klu_factorization": klu_f, "klu_solve": klu_s, "event_handling": events,
                       "integrator_klu_factorizations": nf, "relaxation_factorization": relax_f,
                       "relaxation_solve": relax_s},
            "integrator_counters": {"newton_iterations": newton, "steps": steps}}


def main():
    report = sys.argv[1]
    problems = []
    with tempfile.TemporaryDirectory() as T:
        # real speed: explicit capped at 1e-5 of a 1 s protocol: 2 s -> 2e5 s extrapolated; implicit 40 s -> 5e3x
        rs = os.path.join(T, "rs")
        dump(os.path.join(rs, "compare.json"),
             compare("default.toml", side("ida", 40.0, 1000, 1e-2), side("explicit", 2.0, 8000, 1e-2), 1e-5, 1.0,
                     0.5, 2e5 / 40.0))
        dump(os.path.join(rs, "implicit", "solver_stats.json"), stats(40.0, 4000, 6.0, 4.0, 15.0, 500, 1000))
        run_json(rs, 45.0, 44.0, 2.0)  # under load
        # equal accuracy: both to the end, explicit 30 s, implicit 2 s -> 15x; RMS 4e-3 of the implicit peak
        ea = os.path.join(T, "ea")
        dump(os.path.join(ea, "compare.json"),
             compare("small.toml", side("cvodes", 2.0, 500, 1.0e-2), side("explicit", 30.0, 9000, 0.8e-2), 1.0, 1.0,
                     4e-3, 15.0))
        run_json(ea, 33.0, 32.0, 0.5)  # alone
        # peer: a Yade folder (v = 0.1 m/s, dt = 1e-9 s, whole stroke 1e-5 m in 1e5 steps, 20 s, 2e-4 s per step)
        yade = os.path.join(T, "yade")
        dump(os.path.join(yade, "meta.json"),
             {"yade_version": "made up", "threads": 1, "solver": {"dt_s": 1e-9}, "steps_total": 100000,
              "wall_s_protocol": 20.0, "process_wall_s": 22.0, "s_per_step": 2e-4, "peak_rss_kB": 1000,
              "command": "yade", "result": {"bonds_broken_frac": 0.5},
              "protocol": {"segments": [{"speed_m_s": 0.1, "end_displacement_m": 1e-5}]}})
        with open(os.path.join(yade, "curve.csv"), "w") as f:
            f.write("time_s,displacement_m,force_N,phase\n")
            for k in range(11):  # F = 1000 N/m * d up to the peak at 6e-6 m, then falling
                d = k * 1e-6
                f.write(f"{d / 0.1},{d},{1000 * d if d <= 6e-6 else 6e-3 - 500 * (d - 6e-6)},load\n")
        peers = []
        for name, d_end in (("whole", 1e-5), ("short", 2e-6)):
            p = os.path.join(T, name)
            dump(os.path.join(p, "solver_stats.json"),
                 {"case": name, "particles": 10, "bonds": 20, "integrator": "explicit", "mode": "inertial",
                  "time_s": {"wall": 10.0}, "integrator_counters": {"steps": 4000}})
            with open(os.path.join(p, "force_displacement.csv"), "w") as f:
                f.write("# non-physical: none\nplate_displacement_m,plate_force_N,intact_bonds\n")
                n = round(d_end / 1e-7)
                for k in range(n + 1):
                    d = k * d_end / n
                    f.write(f"{d},{1100 * d},{20 - k // 10}\n")
            run_json(p, 11.0, 10.5, 2.0)
            peers += ["--peer", f"{name}={p}={yade}"]
        kd = os.path.join(T, "kernels")
        counters = {"particles": 150, "equations": 3456, "jacobian_nnz": 112716}
        gb = [("Rhs/150", 60.0, "us", {}), ("Jacobian/150", 1.8, "ms", {}),
              ("Factorise/klu/150", 8.0, "ms", {"lu_nnz": 250000}), ("Factorise/umfpack/150", 32.0, "ms",
                                                                    {"lu_nnz": 200000}),
              ("Solve/klu/150", 0.2, "ms", {"lu_nnz": 250000}), ("Solve/umfpack/150", 0.1, "ms", {"lu_nnz": 200000}),
              ("Factorise/umfpack/10000", 10.0, "s", {"lu_nnz": 9e7}),
              ("Factorise/umfpack_mmap/150", 96.0, "ms", {"lu_nnz": 200000}),
              ("Schur/150", 2.0, "ms", {}), ("Factorise/umfpack_reduced/150", 14.0, "ms", {"lu_nnz": 150000}),
              ("Solve/umfpack_reduced/150", 0.05, "ms", {"lu_nnz": 150000})]
        dump(os.path.join(kd, "kernels.json"), {"context": {"date": "made up", "num_cpus": 2}, "benchmarks": [
            dict(counters, name=n, real_time=t, time_unit=u, **c) for n, t, u, c in gb]})
        run_json(kd, 100.0, 99.0, 0.5)
        out = os.path.join(T, "out")
        os.makedirs(out)
        subprocess.run([sys.executable, report, "none", out, "--real-speed", rs, "--equal-accuracy", ea,
                        "--kernels", kd] + peers, check=True)
        res = json.load(open(os.path.join(out, "results.json")))
        md = open(os.path.join(out, "results.md")).read()

    def near(a, b, what, rel=1e-9):
        if not (isinstance(a, (int, float)) and math.isclose(a, b, rel_tol=rel)):
            problems.append(f"{what}: {a}, expected {b}")

    r = res["real_speed"]
    near(r["wall_time_ratio_explicit_over_implicit"], 5e3, "real-speed ratio")
    if r["extrapolated"] is not True:
        problems.append("real-speed not labelled extrapolated")
    nc = r["implicit_newton_cost"]
    near(nc["newton_cost_over_klu"], 40.0 / 10.0, "Newton cost over KLU")
    near(nc["newton_cost_over_klu_without_event_handling"], 25.0 / 10.0, "Newton cost over KLU w/o events")
    near(nc["wall_over_all_sparse_lu"], 40.0 / (10.0 + 3.0 + 7.0), "wall over all sparse LU time")
    near(nc["wall_s_per_newton_iteration"], 40.0 / 4000, "wall per Newton iteration")
    near(nc["klu_s_per_factorization"], 6.0 / 500, "KLU time per factorisation")
    if r["process"]["under_load"] is not True or res["equal_accuracy"]["process"]["under_load"] is not False:
        problems.append("under-load flags")
    e = res["equal_accuracy"]
    near(e["rms_force_difference_over_explicit_peak"], 4e-3 * 1.0e-2 / 0.8e-2, "RMS over the explicit peak")
    whole, short = res["peer"]
    if whole["yade"]["derived"] is not False or short["yade"]["derived"] is not True:
        problems.append("Yade cost measured/derived labels")
    near(whole["yade"]["wall_s"], 20.0, "Yade wall, whole stroke")
    near(short["yade"]["steps"], 2e-6 / 0.1 / 1e-9, "Yade steps to 2e-6 m")
    near(short["yade"]["wall_s"], 2e4 * 2e-4, "Yade wall to 2e-6 m (derived)")
    near(short["ibond_wall_over_yade_wall"], 10.0 / 4.0, "ibond / Yade wall")
    near(whole["yade_initial_stiffness_N_per_m"], 1000.0, "Yade k_init", rel=1e-6)
    near(whole["ibond_initial_stiffness_N_per_m"], 1100.0, "ibond k_init", rel=1e-6)
    k150 = res["kernels"]["by_particles"]["150"]
    near(k150["Factorise_umfpack_over_klu"], 4.0, "kernels: factorise umfpack / klu")
    near(k150["Solve_umfpack_over_klu"], 0.5, "kernels: solve umfpack / klu")
    near(k150["Jacobian_over_Rhs"], 1.8e-3 / 60e-6, "kernels: Jacobian / RHS")
    near(k150["Factorise_umfpack_mmap_over_umfpack"], 3.0, "kernels: umfpack with mmap / without")
    near(k150["Factorise_umfpack_reduced_with_Schur_over_umfpack"], (14.0 + 2.0) / 32.0, "kernels: reduced / full")
    near(k150["Solve_umfpack_reduced_over_umfpack"], 0.05 / 0.1, "kernels: reduced solve / full")
    near(res["kernels"]["by_particles"]["10000"]["Factorise_umfpack_s"], 10.0, "kernels: seconds kept")
    if res["kernels"]["by_particles"]["10000"]["Factorise_umfpack_over_klu"] is not None:
        problems.append("kernels: a ratio without a KLU time")
    states = {t["target"].split(":")[0].split(" (")[0]: t["state"] for t in res["targets"]}
    want = {"real-speed default case >= 1e+04x faster than explicit on the same machine": "not reached (extrapolated)",
            "equal accuracy": "reached", "at equal accuracy >= 10x faster than explicit": "reached",
            "cost per Newton iteration <= 2x the KLU refactor + solve time": "not reached",
            "N = 10000 real-speed compression to 20 % strain <= 120 s, on 2 cores": "not run",
            "N = 100000 real-speed compression to 20 % strain <= 1800 s and <= 8 GiB, on 2 cores": "not run"}
    for k, v in want.items():
        if states.get(k) != v:
            problems.append(f"target '{k}': {states.get(k)}, expected {v}")
    if not any(t["state"].startswith("implemented") and "Schur" in t["target"] for t in res["targets"]):
        problems.append("the Schur reduction not listed as implemented")
    if not any(t["state"].startswith("implemented") and "threads" in t["target"] for t in res["targets"]):
        problems.append("threaded assembly not listed as implemented")
    for s in ("**extrapolated**", "**derived**", "short variant", "taken under load", "## Targets (issue 5)",
              "## Kernels (Google Benchmark"):
        if s not in md:
            problems.append(f"results.md lacks '{s}'")
    if problems:
        sys.exit("check_bench_report: " + "; ".join(problems))
    print(f"check_bench_report: {len(res['targets'])} targets, sections real_speed, equal_accuracy, peer, kernels checked")


if __name__ == "__main__":
    main()
