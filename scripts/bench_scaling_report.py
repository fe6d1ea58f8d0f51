"""The "Scaling" section of scripts/bench (issue 5, benchmark 3), from the directory scripts/bench_scaling writes:
one <N>/ per size with run.json (budget, exit status, GNU time of the process: wall, user and system CPU [s], peak
RSS [bytes], load average) and, when ibond got as far as writing it, run/ (solver_stats.json, steps.csv).

Per size: particles, bonds, equations, Jacobian nnz, KLU factor nnz (L+U and off-diagonal blocks), process wall
time, CPU time, peak RSS, integrator steps, Newton iterations and failures, bonds broken, steps needed after a
breakage to regain the step size (median and mean over the breakage events: steps until h is back to half its
value before the event), the share of the run's wall time in RHS / Jacobian assembly / KLU factorisation / KLU solve
/ root functions / event handling / before the first step (the settling under the preload, whose relaxation no
timer books), and how far the run got (protocol time and plate displacement reached over the
whole protocol, the strain reached). A run stopped by its wall-time budget has `extrapolated_process_wall_s` =
setup + (run wall time) / (protocol time fraction reached): the cost per protocol time of the part measured, held
constant (labelled extrapolated; the runs of the case library got more expensive after the first breakage, so this
is likely an underestimate).

Exponent of wall time vs N (least squares on log-log): "measured" over the sizes that ran, at the largest protocol
time fraction they all reached (the wall time to that point read from steps.csv's wall_s, plus the setup), and
"extrapolated" on the full-protocol times (measured where complete, extrapolated otherwise); each is stated with
the sizes and the fraction it used. The targets of issue 5 (N = 10^4 to 20 % in <= 120 s; N = 10^5 in <= 1800 s and
<= 8 GiB, on 2 cores) are marked reached or not with the measured figure.
Units: seconds, bytes, metres; counts are plain numbers.
"""
import csv
import json
import math
import os
import platform
import re
import subprocess
import tomllib

TEMPLATE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bench_scaling.toml")
GIB = 1024 ** 3
TARGETS = [  # (particles requested, wall time limit [s], peak RSS limit [bytes] or None), issue 5 "Targets"
    (10000, 120.0, None),
    (100000, 1800.0, 8 * GIB),
]


def machine():
    cpu = ""
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    nproc = subprocess.run(["nproc"], capture_output=True, text=True).stdout.strip()
    return {"nproc": int(nproc) if nproc.isdigit() else nproc, "cpu_model": cpu, "kernel": platform.release()}


def target_height_fraction():
    with open(TEMPLATE, "rb") as f:
        t = tomllib.load(f)
    return t["protocol"][-1]["to_height_fraction"]


def wall_at_fraction(run_dir, stats, fraction):
    """Run wall time [s] (from steps.csv wall_s) when the protocol time fraction `fraction` was first reached."""
    wl = stats["wall_time_limit"]
    with open(os.path.join(run_dir, "steps.csv")) as f:
        rows = [(float(r["time_s"]), float(r["wall_s"])) for r in csv.DictReader(f)]
    if not rows:
        return None
    t_end = wl["protocol_end_s"]
    t0 = 0.0  # protocols start at t = 0 (io/setup.cpp)
    t_goal = t0 + fraction * (t_end - t0)
    prev = (t0, 0.0)
    for t, w in rows:
        if t >= t_goal * (1 - 1e-12):
            # linear in protocol time between the two steps around the goal
            (ta, wa) = prev
            return wa + (w - wa) * (t_goal - ta) / (t - ta) if t > ta else w
        prev = (t, w)
    return None


def size_row(d, height_fraction):
    with open(os.path.join(d, "run.json")) as f:
        meta = json.load(f)
    row = {k: meta[k] for k in ("particles_requested", "budget_s", "grace_s", "memory_limit_bytes", "exit_status",
                                "process_wall_s", "cpu_user_s", "cpu_system_s", "max_rss_bytes",
                                "load_average_before", "load_average_after", "start_utc", "radius_m")}
    run_dir = os.path.join(d, "run")
    stats_file = os.path.join(run_dir, "solver_stats.json")
    if not os.path.exists(stats_file):
        log = os.path.join(d, "ibond.log")
        lines = []
        if os.path.exists(log):
            with open(log, errors="replace") as f:
                lines = [l.strip() for l in f if l.strip()]
        # What the progress log says: the system's size (first line of a run) and the last progress line.
        for l in lines:
            m = re.search(r": (\d+) particles, (\d+) bonds, (\d+) equations, Jacobian nnz (\d+)", l)
            if m:
                row.update(dict(zip(("particles", "bonds", "equations", "jacobian_nnz"), map(int, m.groups()))))
                break
        progress = [l for l in lines if re.match(r"\[\s*[\d.]+%\]", l)]
        if progress:
            row["protocol_time_fraction_reached"] = float(re.match(r"\[\s*([\d.]+)%\]", progress[-1]).group(1)) / 100
            row["last_progress_line"] = progress[-1]
        how = ("killed by the hard limit (budget + grace)" if meta["exit_status"] in (124, 137)
               else f"failed (exit status {meta['exit_status']})")
        row.update({"status": "no_result",
                    "status_text": f"{how}; no solver_stats.json; last log line: {lines[-1] if lines else ''}"})
        return row, None
    with open(stats_file) as f:
        s = json.load(f)
    wl = s["wall_time_limit"]
    ts = s["time_s"]
    c = s["integrator_counters"]
    e = s["events"]
    kf = s["klu_factor"]
    frac_t = wl["protocol_time_fraction_reached"]
    frac_d = wl["reached_plate_displacement_m"] / wl["protocol_max_plate_displacement_m"]
    run_wall = ts["wall"]
    setup = row["process_wall_s"] - run_wall  # generation, System build, output writing
    stopped = bool(wl["stopped"])
    row.update({
        "particles": s["particles"], "bonds": s["bonds"], "equations": s["equations"],
        "sparse_lu": "{package} ({ordering})".format(**s["sparse_lu"]) if "sparse_lu" in s else "klu (before the key)",
        "jacobian_nnz": s["jacobian_nnz"],
        "klu_factor_lu_nnz_max": kf["lu_nnz_max"], "klu_factor_offdiagonal_nnz_max": kf["offdiagonal_nnz_max"],
        "klu_fill_over_jacobian_nnz": kf["fill_over_jacobian_nnz"],
        "peak_rss_bytes_solver_stats": s["memory"]["peak_rss_bytes"],
        "run_wall_s": run_wall, "setup_and_output_wall_s": setup,
        "steps": c["steps"], "newton_iterations": c["newton_iterations"],
        "newton_convergence_failures": c["newton_convergence_failures"],
        "linear_iterations": c["linear_iterations"],
        "klu_factorizations_integrator": ts["integrator_klu_factorizations"],
        "klu_factorizations_event_relaxation": e["relaxation_factorizations"],
        "bonds_broken": e["bonds_broken"], "breakage_events": e["breakage_events"],
        "steps_per_breakage_event_median": e["steps_per_breakage_event_median"],
        "steps_per_breakage_event_mean": e["steps_per_breakage_event_mean"],
        "share_rhs": ts["rhs"] / run_wall, "share_jacobian_assembly": ts["jacobian_assembly"] / run_wall,
        "share_klu_factorization": ts["klu_factorization"] / run_wall,
        "share_klu_solve": ts["klu_solve"] / run_wall,
        "share_root_functions": ts["root_functions"] / run_wall,
        "share_event_handling": ts["event_handling"] / run_wall,
        "protocol_time_fraction_reached": frac_t,
        "plate_displacement_fraction_reached": frac_d,
        "strain_reached": height_fraction * frac_d,
        "stopped_by_budget": stopped,
    })
    with open(os.path.join(run_dir, "steps.csv")) as f:
        first = next(csv.DictReader(f), None)
    # Wall time before the first accepted step: the settling under the preload (a relaxation, not in the timers).
    row["wall_s_before_first_step"] = float(first["wall_s"]) if first else run_wall
    row["share_before_first_step"] = row["wall_s_before_first_step"] / run_wall
    if stopped:
        row["status"] = "stopped"
        if frac_t and frac_t > 0:
            row["extrapolated_process_wall_s"] = setup + run_wall / frac_t
        row["status_text"] = (f"stopped by its budget at {100 * frac_t:.3g} % of the protocol time (strain "
                              f"{100 * row['strain_reached']:.3g} %, target {100 * height_fraction:.3g} %)")
    elif meta["exit_status"] == 0:
        row["status"] = "complete"
        row["status_text"] = f"reached {100 * height_fraction:.3g} % strain"
    else:
        row["status"] = "no_result"
        row["status_text"] = f"exit status {meta['exit_status']} with a solver_stats.json (unexpected)"
    return row, (run_dir, s)


def fit_exponent(points):
    """Least-squares slope of log(wall) vs log(N) over (N, wall) points; None with fewer than 2."""
    pts = [(math.log(n), math.log(w)) for n, w in points if n > 0 and w and w > 0]
    if len(pts) < 2:
        return None
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sxx if sxx > 0 else None


def section(scaling_dir):
    hf = target_height_fraction()
    sizes = sorted((int(n) for n in os.listdir(scaling_dir) if n.isdigit()))
    rows, runs = [], {}
    for n in sizes:
        row, run = size_row(os.path.join(scaling_dir, str(n)), hf)
        rows.append(row)
        if run:
            runs[n] = (row, run)
    fits = {}
    ran = [n for n in runs if runs[n][0]["protocol_time_fraction_reached"]]
    if len(ran) >= 2:
        f_common = min(runs[n][0]["protocol_time_fraction_reached"] for n in ran)
        pts, used = [], []
        for n in ran:
            row, (run_dir, s) = runs[n]
            w = wall_at_fraction(run_dir, s, f_common)
            if w is not None:
                pts.append((row["particles"], row["setup_and_output_wall_s"] + w))
                used.append({"particles": row["particles"], "process_wall_s_to_fraction": row["setup_and_output_wall_s"] + w})
        fits["measured"] = {"exponent": fit_exponent(pts), "protocol_time_fraction": f_common,
                            "strain": hf * f_common, "points": used,
                            "note": "wall time to the largest protocol time fraction every size reached (steps.csv "
                                    "wall_s + setup), measured"}
        pts, used = [], []
        for n in ran:
            row = runs[n][0]
            w = row["process_wall_s"] if row["status"] == "complete" else row.get("extrapolated_process_wall_s")
            pts.append((row["particles"], w))
            used.append({"particles": row["particles"], "process_wall_s": w,
                         "extrapolated": row["status"] != "complete"})
        fits["to_target"] = {"exponent": fit_exponent(pts), "strain": hf, "points": used,
                             "extrapolated": any(p["extrapolated"] for p in used),
                             "note": "wall time to the target strain: measured where the run got there, "
                                     "extrapolated (linear in protocol time) where it was stopped by its budget"}
    targets = []
    for n_req, wall_max, rss_max in TARGETS:
        row = next((r for r in rows if r["particles_requested"] == n_req), None)
        t = {"particles": n_req, "wall_s_max": wall_max, "peak_rss_bytes_max": rss_max}
        if row is None:
            t.update({"reached": None, "figure": "not run"})
        elif row["status"] == "complete":
            ok = row["process_wall_s"] <= wall_max and (rss_max is None or row["max_rss_bytes"] <= rss_max)
            t.update({"reached": ok, "figure": f"{row['process_wall_s']:.0f} s, peak RSS "
                                                f"{row['max_rss_bytes'] / GIB:.2f} GiB (measured)"})
        elif row["status"] == "stopped":
            ex = row.get("extrapolated_process_wall_s")
            t.update({"reached": False,
                      "figure": f"stopped at {100 * row['strain_reached']:.3g} % strain after "
                                f"{row['process_wall_s']:.0f} s (measured); whole load "
                                + (f"{ex:.3g} s (extrapolated)" if ex else "not extrapolated")
                                + f"; peak RSS {row['max_rss_bytes'] / GIB:.2f} GiB"})
        else:
            t.update({"reached": False, "figure": f"{row['status_text']} after {row['process_wall_s']:.0f} s, "
                                                  f"peak RSS {row['max_rss_bytes'] / GIB:.2f} GiB"})
        targets.append(t)
    return {"template": "scripts/bench_scaling.toml", "target_strain": hf, "machine": machine(), "sizes": rows,
            "exponent_wall_time_vs_N": fits, "targets": targets}


def fmt(v):
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, list):
        return ", ".join(fmt(x) for x in v)
    return str(v)


ROWS = [("status", "status_text"), ("particles", "particles"), ("bonds", "bonds"), ("equations", "equations"),
        ("budget [s]", "budget_s"), ("process wall time [s]", "process_wall_s"),
        ("extrapolated wall time to the target strain [s] (**extrapolated**)", "extrapolated_process_wall_s"),
        ("CPU time user / system [s]", ("cpu_user_s", "cpu_system_s")),
        ("setup + output wall time [s] (generation, system build)", "setup_and_output_wall_s"),
        ("peak RSS [GiB]", "max_rss_gib"), ("strain reached", "strain_reached"),
        ("protocol time fraction reached", "protocol_time_fraction_reached"),
        ("integrator steps", "steps"), ("Newton iterations", "newton_iterations"),
        ("Newton convergence failures", "newton_convergence_failures"),
        ("GMRES iterations", "linear_iterations"),
        ("sparse LU (solver.sparse_lu resolved; the KLU rows below count its factorisations and factor)", "sparse_lu"),
        ("KLU factorisations (integrator + event relaxations)",
         ("klu_factorizations_integrator", "klu_factorizations_event_relaxation")),
        ("Jacobian nnz", "jacobian_nnz"), ("KLU factor nnz L+U (largest)", "klu_factor_lu_nnz_max"),
        ("KLU off-diagonal-block nnz", "klu_factor_offdiagonal_nnz_max"),
        ("KLU fill (L+U+off)/nnz(J)", "klu_fill_over_jacobian_nnz"),
        ("bonds broken / breakage events", ("bonds_broken", "breakage_events")),
        ("steps to regain the step size after a breakage, median / mean",
         ("steps_per_breakage_event_median", "steps_per_breakage_event_mean")),
        ("share of the run's wall time: RHS", "share_rhs"), ("— Jacobian assembly", "share_jacobian_assembly"),
        ("— KLU factorisation", "share_klu_factorization"), ("— KLU solve", "share_klu_solve"),
        ("— root functions", "share_root_functions"),
        ("— event handling (relaxations incl. their KLU)", "share_event_handling"),
        ("— before the first step (settling under the preload, incl. the first step)", "share_before_first_step"),
        ("load average before / after (1 min)", "load")]


def markdown(sc):
    m = sc["machine"]
    sizes = sc["sizes"]
    for r in sizes:
        r["max_rss_gib"] = r["max_rss_bytes"] / GIB
        r["load"] = f"{r['load_average_before'][0]} / {r['load_average_after'][0]}"
    md = ["## Scaling (issue 5, benchmark 3)", "",
          f"`{sc['template']}` with N particles, 10 µm/s to {100 * sc['target_strain']:.3g} % strain, each size under "
          f"its wall-time budget. Machine: {m['nproc']} cores, {m['cpu_model']}; first run started "
          f"{sizes[0]['start_utc'] if sizes else '—'}. Wall and CPU times are of the whole ibond process (GNU time); "
          "a load average above 1 before a run means another job shared the 2 cores.", "",
          "| quantity | " + " | ".join(f"N = {r['particles_requested']}" for r in sizes) + " |",
          "|---" * (len(sizes) + 1) + "|"]
    for label, key in ROWS:
        cells = []
        for r in sizes:
            if isinstance(key, tuple):
                cells.append(" / ".join(fmt(r.get(k)) for k in key))
            else:
                cells.append(fmt(r.get(key)))
        md.append(f"| {label} | " + " | ".join(cells) + " |")
    md.append("")
    fits = sc["exponent_wall_time_vs_N"]
    if not fits:
        md.append("Exponent of wall time vs N: fewer than two sizes produced results; not fitted.")
    for name, f in fits.items():
        pts = ", ".join(f"N = {p['particles']}" for p in f["points"])
        md.append(f"- exponent of wall time vs N, {name}: **{fmt(f['exponent'])}** over {pts}, to "
                  f"{100 * f['strain']:.3g} % strain; {f['note']}"
                  + (" (**extrapolated**)" if f.get("extrapolated") else ""))
    md.append("")
    for t in sc["targets"]:
        lim = f"≤ {t['wall_s_max']:.0f} s" + (f" and ≤ {t['peak_rss_bytes_max'] / GIB:.0f} GiB"
                                             if t["peak_rss_bytes_max"] else "")
        state = {True: "**reached**", False: "**not reached**", None: "not measured"}[t["reached"]]
        md.append(f"- target N = {t['particles']} to {100 * sc['target_strain']:.3g} % strain {lim}: {state} — "
                  f"{t['figure']}")
    md.append("")
    return md
