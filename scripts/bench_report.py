"""Tabulates runs of one case (solver_stats.json + force_displacement.csv + events.csv), one per solver variant,
the last being the default (the reference of the ratios).

Usage: bench_report.py CASE OUTDIR [--explicit COMPAREDIR] [--scaling SCALINGDIR] [NAME=RUNDIR ...]
--explicit: an `ibond compare --explicit-until-s` directory; its explicit steps, step size, wall time per step,
extrapolated cost of the whole protocol and the ratio to the implicit run of that compare (measured in one run)
become the "explicit" section.
--scaling: the directory of scripts/bench_scaling (one <N>/ per size, with run.json and run/); becomes the "scaling"
section (scripts/bench_scaling_report.py: per size the measured quantities, the extrapolation of a run stopped by its
budget, marked as such, the fitted exponent of wall time vs N, and the targets of issue 5).
Rows: wall time [s], steps, Newton convergence failures, error-test failures, KLU factorisations (integrator +
event relaxations), median step [s] and its ratio to the explicit critical step, steps and wall time per
breakage event (median), bonds broken, peak force [N], energy balance error (fraction of the plate work), and the
RMS difference [N] of each plate-force curve from the default's over the samples before the first breakage
(where all follow the same path; after it the cascade is path dependent). Writes OUTDIR/results.json and
OUTDIR/results.md atomically.
"""
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_scaling_report  # noqa: E402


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


def fmt(v):
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def explicit_section(d):
    with open(os.path.join(d, "compare.json")) as f:
        c = json.load(f)
    keys = {"implicit": ["integrator", "mode", "wall_s"],
            "explicit": ["steps", "simulated_until_s", "wall_s", "protocol_end_s", "steps_whole_protocol",
                         "wall_s_whole_protocol", "wall_s_whole_protocol_extrapolated"]}
    out = {f"{side}_{k}": c[side][k] for side, ks in keys.items() for k in ks}
    out.update({f"explicit_{k}": v for k, v in c["explicit"]["explicit"].items() if k != "scheme"})
    out["real_speed_ratio_explicit_over_implicit"] = c["wall_time_ratio_explicit_over_implicit"]
    out["extrapolated"] = c["wall_time_ratio_extrapolated"]
    return out


def main():
    case_file, out = sys.argv[1:3]
    args = sys.argv[3:]
    explicit = scaling = None
    explicit_dir = None
    while args[:1] in (["--explicit"], ["--scaling"]):
        if args[0] == "--explicit":
            explicit_dir = args[1]
            explicit = explicit_section(explicit_dir)
        else:
            scaling = bench_scaling_report.section(args[1])
        args = args[2:]
    runs = [arg.split("=", 1) for arg in args]
    if not runs and explicit_dir:  # the explicit section only: the compare's implicit run is the reference
        runs = [["implicit", os.path.join(explicit_dir, "implicit")]]
    if not runs:  # the scaling section only
        res = {"scaling": scaling}
        md = ["# Benchmark (scripts/bench)", ""] + bench_scaling_report.markdown(scaling)
        write(out, res, md)
        return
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
    res = {"case": case_file, "default": ref, "runs": rows}
    if explicit:
        res["explicit"] = explicit
    keys = list(R.keys())
    md = [f"# Quasi-static solver benchmark: {case_file}", "",
          "Variants (scripts/bench): cvode = CVODES, all components under the error test; ida-no-chord = IDAS with "
          "the slaved coordinates out of the error test, one factorisation per event-relaxation iteration; "
          "ida-gmres = IDAS with KLU-preconditioned GMRES (factorisations kept across steps); ida = IDAS with KLU "
          f"at every linear setup and chord steps in the event relaxation. Ratios are against `{ref}`.", "",
          "| quantity | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
    md += [f"| {k} | " + " | ".join(fmt(rows[n][k]) for n in names) + " |" for k in keys]
    md.append("")
    if explicit:
        md += ["## Explicit integrator at the real speed (`ibond compare --explicit-until-s`)", "",
               "Measured in one run with the case's implicit integrator; the explicit cost of the whole protocol is "
               + ("**extrapolated** from the capped run." if explicit["extrapolated"] else "measured."), "",
               "| quantity | value |", "|---|---|"]
        md += [f"| {k} | {fmt(v)} |" for k, v in explicit.items()]
        md.append("")
    if scaling:
        res["scaling"] = scaling
        md += bench_scaling_report.markdown(scaling)
    write(out, res, md)


def write(out, res, md):
    for name, text in (("results.json", json.dumps(res, indent=2) + "\n"), ("results.md", "\n".join(md))):
        tmp = os.path.join(out, name + ".tmp")
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, os.path.join(out, name))


if __name__ == "__main__":
    main()
