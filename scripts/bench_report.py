"""The report of scripts/bench: bench/results.json and bench/results.md (written atomically), one section per benchmark
run in this invocation, and a Targets section listing every target of issue 5 with its state and measured figure.

Usage: bench_report.py CASE OUTDIR [--real-speed COMPAREDIR] [--equal-accuracy COMPAREDIR]
                       [--equal-accuracy-rtol RTOL=COMPAREDIR ...] [--peer NAME=RUNDIR=YADEDIR ...]
                       [--scaling SCALINGDIR] [NAME=RUNDIR ...]
Sections:
- solver variants (NAME=RUNDIR, runs of CASE, the last being the default and the reference of the ratios). Rows:
  wall time [s], steps, Newton convergence failures, error-test failures, KLU factorisations (integrator + event
  relaxations), median step [s] and its ratio to the explicit critical step, steps and wall time per breakage event
  (median), bonds broken, peak force [N], energy balance error (fraction of the plate work), and the RMS difference
  of each plate-force curve from the default's over the samples before the first breakage (where all follow the same
  path; after it the cascade is path dependent), over the default's peak force.
- real_speed (--real-speed, issue 5 benchmark 1; also accepted as --explicit): an `ibond compare --explicit-until-s`
  directory of the default case: the implicit run to the end (measured), the explicit run's steps, step size, wall
  time per step, its steps and wall time of the whole protocol (extrapolated from the capped run, labelled so) and
  the ratio explicit / implicit; plus the cost per Newton iteration of the implicit run (below).
- equal_accuracy (--equal-accuracy, benchmark 2): an `ibond compare` directory with both runs to the end: RMS force
  difference over the peak (compare.json: on the implicit samples, over the implicit peak; also over the explicit
  peak), largest difference, broken bonds in the same order, wall times and their ratio explicit / implicit.
  With --equal-accuracy-rtol (the work-precision sweep of scripts/bench: the same comparison at other implicit
  tolerances solver.rtol = RTOL) a row per tolerance, the case's own included, and `at_equal_accuracy`: the cheapest
  run whose curve is within 1 % RMS of the explicit peak with the same first broken bonds in the same order and whose
  energy balance error is within 1 % of the plate work. The
  target "at equal accuracy >= 10x" is marked on that run (on the case's own run without a sweep).
- peer (--peer, benchmark 4): per peer-yade set an ibond run against Yade's recorded settings and cost (YADEDIR/
  meta.json, curve.csv): ibond's run wall time, steps and wall time per step; Yade's to the displacement the ibond
  run reached: measured (meta.json wall_s_protocol, steps_total) when ibond ran Yade's whole stroke, otherwise
  derived: Yade's steps to that displacement (t = d / v at its constant plate speed, over its dt) times its measured
  mean wall time per step (labelled derived); the initial stiffness and the pre-peak RMS difference of
  scripts/peer_yade_compare.py (k_init: least-squares slope over d <= 2 um and d <= the displacement ibond reached,
  for both codes).
- scaling (--scaling, benchmark 3): scripts/bench_scaling_report.py.
Each COMPAREDIR / RUNDIR made by scripts/bench holds run.json (GNU time of the whole process: wall, user and system
CPU [s], peak RSS [bytes], load average before and after); the report carries it and flags runs taken under load
(a 1-minute load average before or after the run above 1, the most the single-threaded bench accounts for itself).

Cost per Newton iteration (issue 5: "<= 2x the KLU refactor + solve time"), from the implicit run's
solver_stats.json: c = wall / newton_iterations (the whole run, event handling included, over the integrator's
Newton iterations) against k = (klu_factorization + klu_solve) / newton_iterations, the KLU time the integrator
actually spent per Newton iteration (its KLU factorisations, the preconditioner's on the GMRES path, and its KLU
solves); the ratio c / k = wall / KLU time is the figure compared with 2. The event relaxations' own KLU work is
inside event_handling, not inside the KLU timers, so the ratio is also given without the event handling
((wall - event_handling) / KLU time, the integrator alone), and against all the sparse LU time of the run
(wall / (KLU time + time_s.relaxation_factorization + relaxation_solve): the relaxations' pseudo-transient Newton
iterations on the same matrices, their factorisations and solves, GMRES preconditioner applications included;
None for solver_stats.json files older than these keys). The target is marked on the first ratio. For reference the mean time of one integrator
factorisation (klu_factorization / integrator_klu_factorizations) and c over it: with factorisations kept over several
Newton iterations an iteration can cost less than one refactorisation, so that reading of the target says little.
Units: seconds, bytes, newtons, metres, N/m; counts are plain numbers; fractions are plain ratios.
"""
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_scaling_report  # noqa: E402
import peer_yade_compare  # noqa: E402

# Issue 5, "Targets" (the thresholds are the issue's)
REAL_SPEED_RATIO_MIN = 1e4
EQUAL_ACCURACY_RMS_MAX = 0.01
EQUAL_ACCURACY_RATIO_MIN = 10.0
NEWTON_COST_OVER_KLU_MAX = 2.0
# The work-precision sweep's run at equal accuracy also keeps its energy balance within 1 % of the plate work (issue 2's
# energy criterion): the curve alone stayed within 6e-4 RMS at rtol = 1e-3 with atols of 1e-7 m/s and 0.1 rad/s, where
# the balance was off by 12 % (2026-12-24).
EQUAL_ACCURACY_ENERGY_MAX = 0.01


def load(d):
    with open(os.path.join(d, "solver_stats.json")) as f:
        s = json.load(f)
    with open(os.path.join(d, "force_displacement.csv")) as f:  # '#' lines: non-physical settings
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    with open(os.path.join(d, "events.csv")) as f:
        ev = list(csv.DictReader(f))
    t_break = min([float(e["time_s"]) for e in ev if e["kind"].startswith("bond")] + [float("inf")])
    return s, rows, t_break


def row(s):
    c, e = s["integrator_counters"], s["events"]
    return {
        "integrator": s["integrator"],
        "wall_s": s["time_s"]["wall"],
        "steps": c["steps"],
        "newton_convergence_failures": c["newton_convergence_failures"],
        "error_test_failures": c["error_test_failures"],
        "klu_factorizations_integrator": s["time_s"]["integrator_klu_factorizations"],
        "klu_factorizations_event_relaxation": e["relaxation_factorizations"],
        "median_step_s": s["step_size_s"]["median"],
        "median_step_over_explicit": s["median_step_over_explicit_critical_step"],
        "breakage_events": e["breakage_events"],
        "steps_per_breakage_event_median": e["steps_per_breakage_event_median"],
        "wall_s_per_breakage_event_median": e["time_per_breakage_event_s_median"],
        "bonds_broken": e["bonds_broken"],
        "peak_force_N": s["results"]["peak_force_N"],
        "energy_balance_error": s["energy_J"]["balance_error_relative_to_max_plate_work"],
    }


def rms_before_break(a, b):
    (_, ra, ta), (_, rb, tb) = a, b
    t_cut = min(ta, tb)
    d = [float(x["plate_force_N"]) - float(y["plate_force_N"]) for x, y in zip(ra, rb) if float(x["time_s"]) < t_cut]
    return (sum(v * v for v in d) / len(d)) ** 0.5 if d else float("nan")


def process(d):
    """run.json of scripts/bench's GNU time wrapper (None if absent), with the CPU time and the load flag."""
    f = os.path.join(d, "run.json")
    if not os.path.exists(f):
        return None
    with open(f) as fh:
        p = json.load(fh)
    p["cpu_s"] = p["cpu_user_s"] + p["cpu_system_s"]
    # ibond is single-threaded and scripts/bench runs one thing at a time, so the bench itself accounts for at most 1
    # of the 1-minute load average (before a run: the previous one's; after it: its own); above that another job ran.
    p["under_load"] = max(p["load_average_before"][0], p["load_average_after"][0]) > 1
    p["cpu_over_wall"] = p["cpu_s"] / p["process_wall_s"] if p["process_wall_s"] > 0 else None
    return p


def newton_cost(s):
    """Cost per Newton iteration against the KLU time (module docstring), from one run's solver_stats.json."""
    t, c = s["time_s"], s["integrator_counters"]
    it = c["newton_iterations"]
    klu = t["klu_factorization"] + t["klu_solve"]
    relax_la = (t["relaxation_factorization"] + t["relaxation_solve"]
                if "relaxation_factorization" in t and "relaxation_solve" in t else None)
    nf = t["integrator_klu_factorizations"]
    out = {"wall_s": t["wall"], "newton_iterations": it, "klu_factorization_s": t["klu_factorization"],
           "klu_solve_s": t["klu_solve"], "event_handling_s": t["event_handling"],
           "integrator_klu_factorizations": nf, "steps": c["steps"],
           "wall_s_per_newton_iteration": t["wall"] / it if it else None,
           "klu_s_per_newton_iteration": klu / it if it else None,
           "newton_cost_over_klu": t["wall"] / klu if klu > 0 else None,
           "newton_cost_over_klu_without_event_handling": (t["wall"] - t["event_handling"]) / klu if klu > 0 else None,
           "relaxation_sparse_lu_s": relax_la,
           "wall_over_all_sparse_lu": t["wall"] / (klu + relax_la) if relax_la is not None and klu + relax_la > 0
           else None,
           "newton_iterations_per_factorization": it / nf if nf else None,
           "factorizations_per_step": nf / c["steps"] if c["steps"] else None,
           "klu_s_per_factorization": t["klu_factorization"] / nf if nf else None}
    out["wall_s_per_newton_iteration_over_one_factorization"] = (
        out["wall_s_per_newton_iteration"] / out["klu_s_per_factorization"]
        if out["wall_s_per_newton_iteration"] and out["klu_s_per_factorization"] else None)
    return out


def compare_section(d):
    with open(os.path.join(d, "compare.json")) as f:
        c = json.load(f)
    keys = {"implicit": ["integrator", "mode", "wall_s", "steps", "peak_force_N", "bonds_broken"],
            "explicit": ["steps", "simulated_until_s", "wall_s", "protocol_end_s", "steps_whole_protocol",
                         "wall_s_whole_protocol", "wall_s_whole_protocol_extrapolated", "peak_force_N",
                         "bonds_broken"]}
    out = {"case": c["case"]}
    out.update({f"{side}_{k}": c[side][k] for side, ks in keys.items() for k in ks})
    out.update({f"explicit_{k}": v for k, v in c["explicit"]["explicit"].items() if k != "scheme"})
    out["wall_time_ratio_explicit_over_implicit"] = c["wall_time_ratio_explicit_over_implicit"]
    out["extrapolated"] = c["wall_time_ratio_extrapolated"]
    return c, out


def real_speed_section(d):
    _, out = compare_section(d)
    with open(os.path.join(d, "implicit", "solver_stats.json")) as f:
        out["implicit_newton_cost"] = newton_cost(json.load(f))
    out["process"] = process(d)
    return out


def equal_accuracy_section(d):
    c, out = compare_section(d)
    diff = c["difference"]
    out.update({"rms_force_difference_over_implicit_peak": diff["rms_force_over_implicit_peak"],
                "rms_force_difference_over_explicit_peak":
                    diff["rms_force_over_implicit_peak"] * c["implicit"]["peak_force_N"] / c["explicit"]["peak_force_N"],
                "max_force_difference_over_implicit_peak": diff["max_force_over_implicit_peak"],
                "compared_samples": diff["samples"], "compared_until_s": diff["compared_until_s"],
                "broken_bonds_compared": diff["broken_bonds_first_k"],
                "broken_bonds_same_order_prefix": diff["broken_bonds_same_order_prefix"]})
    out["process"] = process(d)
    return out


def sweep_row(rtol, sec, d):
    """One tolerance of the work-precision sweep (equal_accuracy_section `sec` of its compare directory d)."""
    with open(os.path.join(d, "implicit", "solver_stats.json")) as f:
        balance = json.load(f)["energy_J"]["balance_error_relative_to_max_plate_work"]
    return {"rtol": rtol, "implicit_wall_s": sec["implicit_wall_s"], "implicit_steps": sec["implicit_steps"],
            "implicit_energy_balance_error_over_plate_work": balance,
            "explicit_wall_s": sec["explicit_wall_s"],
            "wall_time_ratio_explicit_over_implicit": sec["wall_time_ratio_explicit_over_implicit"],
            "rms_force_difference_over_explicit_peak": sec["rms_force_difference_over_explicit_peak"],
            "broken_bonds_same_order": sec["broken_bonds_same_order_prefix"] == sec["broken_bonds_compared"],
            "under_load": sec["process"]["under_load"] if sec["process"] else None}


def equal_accuracy_sweep(ea_dir, ea, case_rtol, specs):
    """The sweep rows (the case's own run first) and the cheapest run at equal accuracy (module docstring)."""
    rows = [sweep_row(case_rtol, ea, ea_dir)]
    for spec in specs:
        r, d = spec.split("=", 1)
        rows.append(sweep_row(float(r), equal_accuracy_section(d), d))
    ok = [w for w in rows if w["rms_force_difference_over_explicit_peak"] <= EQUAL_ACCURACY_RMS_MAX
          and w["broken_bonds_same_order"]
          and abs(w["implicit_energy_balance_error_over_plate_work"]) <= EQUAL_ACCURACY_ENERGY_MAX]
    best = min(ok, key=lambda w: w["implicit_wall_s"]) if ok else None
    return rows, best


def case_rtol(case_file):
    """solver.rtol of a case file (the default 1e-6 of case.hpp when absent)."""
    import tomllib
    with open(case_file, "rb") as f:
        return float(tomllib.load(f).get("solver", {}).get("rtol", 1e-6))


def yade_cost_to(yade_dir, d_m):
    """Yade's steps and loading wall time to plate displacement d_m: measured when d_m is its whole stroke, otherwise
    derived from its constant plate speed, time step and measured mean wall time per step."""
    with open(os.path.join(yade_dir, "meta.json")) as f:
        m = json.load(f)
    seg = m["protocol"]["segments"][0]
    v, dt = seg["speed_m_s"], m["solver"]["dt_s"]
    d_end = seg["end_displacement_m"]
    out = {"yade_version": m["yade_version"], "threads": m["threads"], "dt_s": dt, "plate_speed_m_s": v,
           "stroke_m": d_end, "steps_whole_stroke": m["steps_total"], "wall_s_whole_stroke": m["wall_s_protocol"],
           "process_wall_s_whole_stroke": m["process_wall_s"], "wall_s_per_step": m["s_per_step"],
           "peak_rss_bytes": 1024 * m["peak_rss_kB"], "command": m["command"]}
    if d_m >= d_end * (1 - 1e-3):  # the whole stroke (the last ibond sample may stop a hair short of it)
        out.update({"to_displacement_m": d_end, "steps": m["steps_total"], "wall_s": m["wall_s_protocol"],
                    "derived": False})
    else:
        steps = d_m / v / dt
        out.update({"to_displacement_m": d_m, "steps": steps, "wall_s": steps * m["s_per_step"], "derived": True})
    return out


def peer_section(spec):
    name, run, yade = spec.split("=", 2)
    with open(os.path.join(run, "solver_stats.json")) as f:
        s = json.load(f)
    y, yd, yF = peer_yade_compare.yade_numbers(yade)
    n, d, _ = peer_yade_compare.ibond_numbers(run, yd, yF, y)
    steps = s["integrator_counters"]["steps"]
    wall = s["time_s"]["wall"]
    # Yade's initial stiffness over the same window: its curve up to the displacement ibond reached (the short
    # variants stop inside the 2 um window of scripts/peer_yade_compare.py).
    y_reach = [(a, b) for a, b in zip(yd, yF) if a <= d[-1] * (1 + 1e-9)]
    y_k = peer_yade_compare.key_numbers([a for a, _ in y_reach], [b for _, b in y_reach])["k_init_N_per_m"]
    yc = yade_cost_to(yade, d[-1])
    return {"set": name, "run_dir": run, "yade_dir": yade, "case": s["case"], "particles": s["particles"],
            "bonds": s["bonds"], "integrator": s["integrator"], "mode": s["mode"],
            "to_displacement_m": d[-1], "ibond_wall_s": wall, "ibond_steps": steps,
            "ibond_wall_s_per_step": wall / steps if steps else None,
            "ibond_initial_stiffness_N_per_m": n["k_init_N_per_m"],
            "yade_initial_stiffness_N_per_m": y_k,
            "rms_force_difference_pre_peak_over_yade_peak": n["rms_pre_peak_over_yade_peak"],
            "yade": yc, "ibond_wall_over_yade_wall": wall / yc["wall_s"],
            "ibond_steps_over_yade_steps": steps / yc["steps"],
            "process": process(run)}


# the Precond/K kernels (tests/benchmarks/preconditioners.hpp), in the order of the report's rows
PRECONDITIONERS = ("block_jacobi", "boomeramg", "boomeramg_systems", "ilu", "boomeramg_symmetric_reduced")


def kernels_section(d):
    """Google Benchmark's JSON (tests/benchmarks/kernels.cpp) as a table per N, with UMFPACK / KLU ratios."""
    with open(os.path.join(d, "kernels.json")) as f:
        gb = json.load(f)
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    by_n = {}
    for b in gb["benchmarks"]:
        if b.get("error_occurred"):
            sys.exit(f"bench_report: kernel {b['name']} reported an error: {b.get('error_message')}")
        *kernel, n = b["name"].split("/")
        e = by_n.setdefault(int(n), {"particles": int(b["particles"]), "equations": int(b["equations"]),
                                     "jacobian_nnz": int(b["jacobian_nnz"])})
        e["_".join(kernel) + "_s"] = b["real_time"] * scale[b["time_unit"]]
        if "lu_nnz" in b:
            e["_".join(kernel) + "_lu_nnz"] = int(b["lu_nnz"])
        if "gmres_iterations" in b:  # Precond/K: GMRES without a sparse LU (tests/benchmarks/preconditioners.hpp)
            e["_".join(kernel) + "_gmres_iterations"] = int(b["gmres_iterations"])
            e["_".join(kernel) + "_converged"] = bool(b["converged"])
            e["_".join(kernel) + "_setup_s"] = b["setup_ms"] * 1e-3
    for e in by_n.values():
        for k in ("Factorise", "Solve"):
            u, kl = e.get(f"{k}_umfpack_s"), e.get(f"{k}_klu_s")
            e[f"{k}_umfpack_over_klu"] = u / kl if u and kl else None
        e["Jacobian_over_Rhs"] = e["Jacobian_s"] / e["Rhs_s"] if e.get("Rhs_s") else None
        m, u = e.get("Factorise_umfpack_mmap_s"), e.get("Factorise_umfpack_s")
        e["Factorise_umfpack_mmap_over_umfpack"] = m / u if m and u else None
        # the particle-block (Schur) reduction against the full system: S's factorisation plus forming S, and the
        # full solve through S (tests/benchmarks/schur_reduction.hpp)
        fr, sc = e.get("Factorise_umfpack_reduced_s"), e.get("Schur_s")
        e["Factorise_umfpack_reduced_with_Schur_over_umfpack"] = (fr + sc) / u if fr and sc and u else None
        sr, su = e.get("Solve_umfpack_reduced_s"), e.get("Solve_umfpack_s")
        e["Solve_umfpack_reduced_over_umfpack"] = sr / su if sr and su else None
        # a preconditioned GMRES solve (with its setup) against one UMFPACK factorisation plus solve
        for pc in PRECONDITIONERS:
            ps, pu = e.get(f"Precond_{pc}_s"), e.get(f"Precond_{pc}_setup_s")
            e[f"Precond_{pc}_with_setup_over_umfpack"] = (ps + pu) / (u + su) if ps and pu is not None and u and su \
                else None
        # the AMG on the symmetrised particle block against CHOLMOD's factorisation plus solve of the same matrix
        ps, pu = e.get("Precond_boomeramg_symmetric_reduced_s"), e.get("Precond_boomeramg_symmetric_reduced_setup_s")
        fs, ss = e.get("Factorise_symmetric_reduced_s"), e.get("Solve_symmetric_reduced_s")
        e["Precond_boomeramg_symmetric_reduced_with_setup_over_symmetric"] = (ps + pu) / (fs + ss) \
            if ps and pu is not None and fs and ss else None
    ctx = gb.get("context", {})
    return {"dir": d, "date": ctx.get("date"), "num_cpus": ctx.get("num_cpus"),
            "library_build_type": ctx.get("library_build_type"), "by_particles": by_n,
            "process": process(d)}


def kernels_markdown(k):
    ns = sorted(k["by_particles"])
    md = ["## Kernels (Google Benchmark, `tests/benchmarks/kernels.cpp`)", "",
          "One run of `build/tests/ibond_kernels` on the scaling template's start state (wall time per call; "
          "factorisation = one refactorisation of M = J - c_j I with the kept symbolic analysis, c_j = 1e4 1/s; "
          "umfpack_mmap = UMFPACK with glibc's default allocator settings, i.e. without keepLargeBlocksInTheHeap; "
          "umfpack_reduced = the system reduced to its particle block, S = A - B W^-1 C (Schur = forming S), the "
          "solve being that of the full system through S; Precond_K = restarted GMRES on M scaled to a unit diagonal, "
          "preconditioned by K (block_jacobi per particle, boomeramg = hypre's AMG, one V-cycle, scalar or in its "
          "systems form; ilu = SuperLU's ILUTP; boomeramg_symmetric_reduced = the systems AMG on the symmetrised "
          "particle block that the symmetric preconditioner factorises by CHOLMOD, *_symmetric_reduced), to a relative "
          "residual of 1e-8 in at most 1000 iterations, its setup apart; "
          f"ratios from this run). {process_text(k['process'])}.", "",
          "| quantity | " + " | ".join(f"N = {n}" for n in ns) + " |", "|---" * (len(ns) + 1) + "|"]
    keys = ["particles", "equations", "jacobian_nnz", "Rhs_s", "Jacobian_s", "Jacobian_over_Rhs",
            "Factorise_klu_s", "Factorise_umfpack_s", "Factorise_umfpack_over_klu", "Factorise_umfpack_mmap_s",
            "Factorise_umfpack_mmap_over_umfpack", "Factorise_klu_lu_nnz",
            "Factorise_umfpack_lu_nnz", "Solve_klu_s", "Solve_umfpack_s", "Solve_umfpack_over_klu",
            "Schur_s", "Factorise_umfpack_reduced_s", "Factorise_umfpack_reduced_lu_nnz",
            "Factorise_umfpack_reduced_with_Schur_over_umfpack", "Solve_umfpack_reduced_s",
            "Solve_umfpack_reduced_over_umfpack", "Factorise_symmetric_reduced_s", "Solve_symmetric_reduced_s"]
    for pc in PRECONDITIONERS:
        keys += [f"Precond_{pc}_{q}" for q in ("setup_s", "s", "gmres_iterations", "converged")
                 + (("lu_nnz",) if pc == "ilu" else ()) + ("with_setup_over_umfpack",)
                 + (("with_setup_over_symmetric",) if pc == "boomeramg_symmetric_reduced" else ())]
    for key in keys:
        md.append(f"| {key} | " + " | ".join(fmt(k["by_particles"][n].get(key)) if k["by_particles"][n].get(key)
                                             is not None else "—" for n in ns) + " |")
    md.append("")
    return md


def fmt(v):
    if isinstance(v, bool):
        return "yes" if v else "no"
    if v is None:
        return "—"
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def process_text(p):
    if not p:
        return "no run.json (not run by scripts/bench)"
    return (f"process (GNU time): {p['process_wall_s']:.4g} s wall, {p['cpu_user_s']:.4g} + {p['cpu_system_s']:.3g} s "
            f"user + system CPU ({fmt(p['cpu_over_wall'])} of the wall time), peak RSS {p['max_rss_bytes'] / 2 ** 20:.0f} MiB, started {p['start_utc']}, "
            f"load average {p['load_average_before'][0]} before / {p['load_average_after'][0]} after"
            + (" — **taken under load** (another job shared the cores: the wall times are upper bounds, "
               "the CPU time is the run's own)" if p["under_load"] else ""))


def state(reached):
    return {True: "reached", False: "not reached", None: "not run"}[reached]


def targets(res):
    """Every target of issue 5 with its state and the measured figure (module docstring for the definitions)."""
    T = []
    rs, ea, sc = res.get("real_speed"), res.get("equal_accuracy"), res.get("scaling")
    t = {"target": f"real-speed default case >= {REAL_SPEED_RATIO_MIN:.0e}x faster than explicit on the same machine",
         "benchmark": "real-speed"}
    if rs:
        r = rs["wall_time_ratio_explicit_over_implicit"]
        ex = " (**extrapolated**: explicit run to " + f"{rs['explicit_simulated_until_s']:.3g} s of " \
             f"{rs['explicit_protocol_end_s']:.3g} s)" if rs["extrapolated"] else " (measured)"
        t.update(reached=r >= REAL_SPEED_RATIO_MIN, extrapolated=rs["extrapolated"], value=r,
                 figure=f"{r:.3g}x{ex}: explicit {rs['explicit_wall_s_whole_protocol']:.3g} s for the whole protocol, "
                        f"implicit {rs['implicit_wall_s']:.4g} s measured")
    else:
        t.update(reached=None, figure="real-speed not run in this invocation")
    T.append(t)
    t = {"target": f"equal accuracy: implicit curve within {100 * EQUAL_ACCURACY_RMS_MAX:g} % RMS of the peak of the "
                   "explicit one", "benchmark": "equal-accuracy"}
    t2 = {"target": f"at equal accuracy >= {EQUAL_ACCURACY_RATIO_MIN:g}x faster than explicit",
          "benchmark": "equal-accuracy"}
    if ea:
        e = ea["rms_force_difference_over_explicit_peak"]
        t.update(reached=e <= EQUAL_ACCURACY_RMS_MAX, value=e,
                 figure=f"RMS {e:.2g} of the explicit peak (measured; {ea['broken_bonds_same_order_prefix']} of the "
                        f"first {ea['broken_bonds_compared']} broken bonds in the same order)")
        r = ea["wall_time_ratio_explicit_over_implicit"]
        t2.update(reached=r >= EQUAL_ACCURACY_RATIO_MIN and e <= EQUAL_ACCURACY_RMS_MAX, value=r,
                  figure=f"{r:.3g}x (measured: explicit {ea['explicit_wall_s']:.3g} s, implicit "
                         f"{ea['implicit_integrator']} {ea['implicit_wall_s']:.3g} s at the case's rtol)")
        if "at_equal_accuracy" in ea:
            b = ea["at_equal_accuracy"]
            if b is None:
                t2.update(reached=False, value=None, figure="no implicit run of the rtol sweep within 1 % RMS")
            else:
                rb = b["wall_time_ratio_explicit_over_implicit"]
                t2.update(reached=rb >= EQUAL_ACCURACY_RATIO_MIN, value=rb,
                          figure=f"{rb:.3g}x (measured: the cheapest implicit run within 1 % RMS of the rtol sweep, "
                                 f"rtol = {b['rtol']:g}: {b['implicit_wall_s']:.3g} s against explicit "
                                 f"{b['explicit_wall_s']:.3g} s, RMS "
                                 f"{b['rms_force_difference_over_explicit_peak']:.2g}; "
                                 f"at the case's rtol {r:.3g}x)")
    else:
        t.update(reached=None, figure="equal-accuracy not run in this invocation")
        t2.update(reached=None, figure="equal-accuracy not run in this invocation")
    T += [t, t2]
    if sc:
        for st in sc["targets"]:
            lim = f"<= {st['wall_s_max']:.0f} s" + (f" and <= {st['peak_rss_bytes_max'] / 2 ** 30:.0f} GiB"
                                                   if st["peak_rss_bytes_max"] else "")
            T.append({"target": f"N = {st['particles']} real-speed compression to {100 * sc['target_strain']:.3g} % "
                                f"strain {lim}, on 2 cores", "benchmark": "scaling", "reached": st["reached"],
                      "figure": st["figure"]})
    else:
        for n, lim in ((10000, "<= 120 s"), (100000, "<= 1800 s and <= 8 GiB")):
            T.append({"target": f"N = {n} real-speed compression to 20 % strain {lim}, on 2 cores",
                      "benchmark": "scaling", "reached": None, "figure": "scaling not run in this invocation"})
    t = {"target": f"cost per Newton iteration <= {NEWTON_COST_OVER_KLU_MAX:g}x the KLU refactor + solve time "
                   "(default case, implicit run of real-speed)", "benchmark": "real-speed"}
    if rs:
        nc = rs["implicit_newton_cost"]
        q = nc["newton_cost_over_klu"]
        t.update(reached=q is not None and q <= NEWTON_COST_OVER_KLU_MAX, value=q,
                 figure=f"{fmt(q)}x (measured: {1e3 * nc['wall_s_per_newton_iteration']:.3g} ms of wall time per "
                        f"Newton iteration against {1e3 * nc['klu_s_per_newton_iteration']:.3g} ms of KLU factorisation "
                        f"+ solve per iteration; {fmt(nc['newton_cost_over_klu_without_event_handling'])}x without the "
                        "event handling, whose relaxations' KLU the KLU timers do not count; "
                        f"{fmt(nc.get('wall_over_all_sparse_lu'))}x against all the sparse LU time, the relaxations' "
                        "included; one factorisation "
                        f"{1e3 * nc['klu_s_per_factorization']:.3g} ms, kept over "
                        f"{nc['newton_iterations_per_factorization']:.3g} Newton iterations on average)")
    else:
        t.update(reached=None, figure="real-speed not run in this invocation")
    T.append(t)
    t = {"target": "Jacobian evaluations / factorisations as few as the integrator's heuristics allow (msbp/dgmax "
                   "tuned, symbolic analysis reused)", "benchmark": "real-speed", "reached": None,
         "state": "partly: symbolic analysis reused between pattern changes (a neighbour-list rebuild without slip "
                  "states keeps the pattern, README 'Neighbour list'); the GMRES path keeps its KLU "
                  "preconditioner while c_j stays within x100 under IDAS and gamma within x10 under CVODES "
                  "(explicit_comparison: 277 factorisations instead of 2 937 KLU setups, README 'Linear "
                  "algebra'); msbp/dgmax (CVODES' heuristics for its KLU setups) measured on the inertial "
                  "explicit_comparison case and left at SUNDIALS' defaults (at most 17 % faster with 9x the "
                  "Newton failures, README 'Targets'); no numeric target to mark"}
    if rs:
        nc = rs["implicit_newton_cost"]
        t["figure"] = (f"{nc['integrator_klu_factorizations']} integrator factorisations for {nc['steps']} steps and "
                       f"{nc['newton_iterations']} Newton iterations (measured)")
    else:
        t["figure"] = "real-speed not run in this invocation"
    T.append(t)
    for what, st in (
            ("KLU with AMD ordering", "used below 300 equations of the factorised matrix (sparse_lu = auto), and "
                                      "wherever sparse_lu = klu"),
            ("KLU with METIS nested dissection (klu_ordering = metis, CHOLMOD's cholmod_l_metis as KLU's user "
             "ordering)", "implemented; the default from 5 000 equations of the factorised matrix on "
                          "(klu_ordering = auto, with either package): measured at N = 1000 0.41 s instead of 0.62 s per KLU factorisation, L+U -9 % "
                          "(README 'Linear algebra')"),
            ("supernodal CHOLMOD / UMFPACK with METIS nested dissection behind a custom SUNLinearSolver",
             "UMFPACK implemented (sparse_lu = umfpack; auto from 300 equations of the factorised matrix; OpenBLAS; "
             "the factor's memory kept "
             "in the heap): kernel benchmark 0.84x KLU's refactorisation time at N = 150, 0.19x at N = 1000, 12.4 s "
             "at N = 10^4 where one KLU factorisation did not end in 6 min (README 'Linear algebra'; the kernels "
             "variant measures it in its own run); CHOLMOD's supernodal Cholesky as the quasi-static GMRES path's "
             "preconditioner (solver.preconditioner, default auto: the Schur complement row-scaled to the Hessian "
             "of the potential, symmetric at equilibrium): kernels at N = 1000 54 against 69 ms per factorisation, "
             "1.06 against 2.48 ms per solve, at N = 10^4 2.27 s against 4.59 s and 38 against 78 ms; the N = 1000 "
             "template 21 % faster on the same path; in the event relaxation the matrices were not positive "
             "definite (README 'Linear algebra')"),
            ("Newton system reduced to the position/rotation block (Schur complement)",
             "implemented (solver.schur_reduction, default on; src/solver/schur_lu.hpp): the integrators factorise "
             "the Schur complement of the Maxwell variables, the event relaxation its fast block; measured on "
             "2026-12-23 at N = 1000 75.6 ms instead of 112.7 ms per integrator factorisation, and the default case "
             "(with UMFPACK on the reduced matrices) 20.7 s instead of 26.4 s (README 'Linear algebra'; the kernels "
             "variant gives the Eigen-product kernels' ratios)"),
            ("Jacobian / factorisation reuse across steps", "implemented (the GMRES path keeps its KLU factorisation)"),
            ("SPGMR with a preconditioner", "implemented with the kept KLU factorisation as the preconditioner "
                                            "(linear_solver gmres; auto from 10^4 equations)"),
            ("block-Jacobi, incomplete-factorisation or algebraic-multigrid (hypre) preconditioner",
             "block-Jacobi and hypre BoomerAMG measured, not adopted: the kernels Precond/K (GMRES to 1e-8 without a "
             "sparse LU; 2026-12-20): block-Jacobi does not converge at any N, scalar AMG only at N = 150, systems "
             "AMG in 80 / 182 / 450 iterations at N = 150 / 10^3 / 10^4, at N = 10^4 4.7x one UMFPACK "
             "factorisation; SuperLU's ILUTP: at N = 150 7 iterations but L+U 1.75x the full LU's, unstable at "
             "N = 10^3 (README 'Linear algebra'; the kernels variant gives this run's figures)"),
            ("threads for RHS / Jacobian assembly",
             "implemented for the Jacobian's bond loop (solver.assembly_threads, default 2): measured on 2026-12-23 "
             "10.1 ms instead of 14.6 ms per assembly at N = 1000, 1.33 instead of 1.75 ms on the default case; the "
             "right-hand side, 30x cheaper, on one thread (README 'Linear algebra')")):
        T.append({"target": f"factorisation floor: {what}", "benchmark": None, "reached": None, "state": st,
                  "figure": ""})
    for t in T:
        t.setdefault("state", state(t["reached"]) + (" (extrapolated)" if t.get("extrapolated") else ""))
    return T


def markdown_targets(T):
    md = ["## Targets (issue 5)", ""]
    for t in T:
        md.append(f"- {t['target']}: **{t['state']}**" + (f" — {t['figure']}" if t.get("figure") else ""))
    md.append("")
    return md


def main():
    case_file, out = sys.argv[1:3]
    args = sys.argv[3:]
    res = {"machine": bench_scaling_report.machine()}
    peers = []
    opts = ("--explicit", "--real-speed", "--equal-accuracy", "--equal-accuracy-rtol", "--peer", "--kernels",
            "--scaling")
    sweep = []
    while args[:1] and args[0] in opts:
        if len(args) < 2:
            sys.exit(f"bench_report: {args[0]} needs a value")
        o, v = args[:2]
        if o in ("--explicit", "--real-speed"):
            res["real_speed"] = real_speed_section(v)
        elif o == "--equal-accuracy":
            res["equal_accuracy"] = equal_accuracy_section(v)
            ea_dir = v
        elif o == "--equal-accuracy-rtol":
            sweep.append(v)
        elif o == "--peer":
            peers.append(peer_section(v))
        elif o == "--kernels":
            res["kernels"] = kernels_section(v)
        else:
            res["scaling"] = bench_scaling_report.section(v)
        args = args[2:]
    if peers:
        res["peer"] = peers
    if sweep:
        if "equal_accuracy" not in res:
            sys.exit("bench_report: --equal-accuracy-rtol needs --equal-accuracy (the case's own run)")
        ea = res["equal_accuracy"]
        ea["rtol_sweep"], ea["at_equal_accuracy"] = equal_accuracy_sweep(ea_dir, ea, case_rtol(ea["case"]), sweep)
    m = res["machine"]
    md = ["# Benchmark (scripts/bench)", "",
          f"Machine: {m['nproc']} cores (`nproc`), CPU {m['cpu_model']} (/proc/cpuinfo), kernel {m['kernel']}.", ""]
    runs = [arg.split("=", 1) for arg in args]
    if runs:
        loaded = {name: load(d) for name, d in runs}
        names = [name for name, _ in runs]
        ref = names[-1]
        rows = {n: row(loaded[n][0]) for n in names}
        R = rows[ref]
        for n in names:
            rows[n]["wall_time_ratio_over_default"] = rows[n]["wall_s"] / R["wall_s"]
            rows[n]["step_ratio_over_default"] = rows[n]["steps"] / R["steps"]
            rms = rms_before_break(loaded[n], loaded[ref])
            rows[n]["pre_breakage_rms_force_difference_over_peak"] = rms / max(R["peak_force_N"], 1e-300)
        res.update({"case": case_file, "default": ref, "runs": rows})
        keys = list(R.keys())
        md += [f"## Quasi-static solver variants: {case_file}", "",
               "Variants (scripts/bench): cvode = CVODES, all components under the error test; ida-no-chord = IDAS "
               "with the slaved coordinates out of the error test, one factorisation per event-relaxation iteration; "
               "ida-gmres = IDAS with KLU-preconditioned GMRES (factorisations kept across steps); ida-residual = ida "
               "with the relaxations on the residual merit alone; ida = IDAS with KLU at every linear setup, chord "
               f"steps and the energy merit in the event relaxation. Ratios are against `{ref}`.", "",
               "| quantity | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
        md += [f"| {k} | " + " | ".join(fmt(rows[n][k]) for n in names) + " |" for k in keys]
        md.append("")
    rs = res.get("real_speed")
    if rs:
        md += [f"## Real speed (benchmark 1): `ibond compare {rs['case']} --explicit-until-s`", "",
               "The implicit run goes to the end of the protocol (measured); the explicit cost of the whole protocol "
               "is " + ("**extrapolated** from the capped explicit run." if rs["extrapolated"] else "measured."),
               process_text(rs["process"]) + ".", "", "| quantity | value |", "|---|---|"]
        md += [f"| {k} | {fmt(v)} |" for k, v in rs.items() if k not in ("implicit_newton_cost", "process")]
        md += [f"| newton_cost.{k} | {fmt(v)} |" for k, v in rs["implicit_newton_cost"].items()]
        md.append("")
    ea = res.get("equal_accuracy")
    if ea:
        md += [f"## Equal accuracy (benchmark 2): `ibond compare {ea['case']}`", "",
               "Both integrators to the end (measured). " + process_text(ea["process"]) + ".", "",
               "| quantity | value |", "|---|---|"]
        md += [f"| {k} | {fmt(v)} |" for k, v in ea.items()
               if k not in ("process", "rtol_sweep", "at_equal_accuracy")]
        md.append("")
        if "rtol_sweep" in ea:
            cols = list(ea["rtol_sweep"][0].keys())
            best = ea["at_equal_accuracy"]
            cheapest = (f"rtol = {best['rtol']:g}, {best['wall_time_ratio_explicit_over_implicit']:.3g}x." if best
                        else "none.")
            md += ["Work-precision sweep: the same comparison at other implicit tolerances `solver.rtol` (the first "
                   "row is the case's own; each row one `ibond compare` process, its ratio against its own explicit "
                   "run). At equal accuracy (within 1 % RMS of the explicit peak, the same first broken bonds in the "
                   "same order, the energy balance within 1 % of the plate work), the cheapest: " + cheapest, "",
                   "| " + " | ".join(cols) + " |", "|---" * len(cols) + "|"]
            md += ["| " + " | ".join(fmt(w[c]) for c in cols) + " |" for w in ea["rtol_sweep"]]
            md.append("")
    if peers:
        md += ["## Peer (benchmark 4): the peer-yade sets against Yade's recorded cost", "",
               "ibond runs the cases' own integrator (explicit, inertial, Yade's plate speed). Yade's cost is its "
               "recorded loading wall time (meta.json `wall_s_protocol`, 1 thread, the same machine class) when ibond "
               "ran its whole stroke; otherwise **derived**: its steps to the same displacement times its measured "
               "mean wall time per step. `n1000_short` is the **short variant** of n1000 (loaded to 1.5 µm).", "",
               "| quantity | " + " | ".join(p["set"] for p in peers) + " |", "|---" * (len(peers) + 1) + "|"]
        prow = [("particles / bonds", lambda p: f"{p['particles']} / {p['bonds']}"),
                ("loaded to displacement [m]", lambda p: fmt(p["to_displacement_m"])),
                ("ibond integrator (mode)", lambda p: f"{p['integrator']} ({p['mode']})"),
                ("ibond wall time [s] / steps / wall per step [s]",
                 lambda p: f"{fmt(p['ibond_wall_s'])} / {p['ibond_steps']} / {fmt(p['ibond_wall_s_per_step'])}"),
                ("ibond process CPU user + system [s]",
                 lambda p: f"{fmt(p['process']['cpu_s'])}" if p["process"] else "—"),
                ("ibond run under load", lambda p: fmt(p["process"]["under_load"]) if p["process"] else "—"),
                ("Yade wall time [s] / steps to the same displacement",
                 lambda p: f"{fmt(p['yade']['wall_s'])} / {fmt(float(p['yade']['steps']))}"
                           + (" (**derived**)" if p["yade"]["derived"] else " (measured)")),
                ("Yade wall per step [s] (measured mean) / whole stroke wall [s] (measured)",
                 lambda p: f"{fmt(p['yade']['wall_s_per_step'])} / {fmt(p['yade']['wall_s_whole_stroke'])}"),
                ("wall time ibond / Yade", lambda p: fmt(p["ibond_wall_over_yade_wall"])),
                ("steps ibond / Yade", lambda p: fmt(p["ibond_steps_over_yade_steps"])),
                ("initial stiffness ibond / Yade [N/m] (slope over d <= min(2 um, reached))",
                 lambda p: f"{p['ibond_initial_stiffness_N_per_m']:.0f} / {p['yade_initial_stiffness_N_per_m']:.0f}"),
                ("RMS force difference to Yade's peak (or the end) / Yade peak",
                 lambda p: fmt(p["rms_force_difference_pre_peak_over_yade_peak"])),
                ("Yade data", lambda p: p["yade_dir"])]
        md += [f"| {label} | " + " | ".join(f(p) for p in peers) + " |" for label, f in prow]
        md.append("")
    if res.get("kernels"):
        md += kernels_markdown(res["kernels"])
    sc = res.get("scaling")
    if sc:
        md += bench_scaling_report.markdown(sc)
    res["targets"] = targets(res)
    md += markdown_targets(res["targets"])
    write(out, res, md)


def write(out, res, md):
    for name, text in (("results.json", json.dumps(res, indent=2) + "\n"), ("results.md", "\n".join(md))):
        tmp = os.path.join(out, name + ".tmp")
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, os.path.join(out, name))


if __name__ == "__main__":
    main()
