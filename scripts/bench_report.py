"""Tabulates two runs of one case (solver_stats.json + force_displacement.csv): CVODES (before) and IDAS (after).

Columns: wall time [s], steps, Newton convergence failures, error-test failures, KLU factorisations, median step
[s] and its ratio to the explicit critical step, steps per breakage event (median), bonds broken, peak force [N],
energy balance error (fraction of the plate work), and the RMS difference of the two plate-force curves [N] over
the loading segment's samples before the first breakage (where both follow the same path; after it the cascade is
path dependent). Writes <out>/results.json and <out>/results.md atomically.
"""
import csv
import json
import os
import sys


def load(d):
    with open(os.path.join(d, "solver_stats.json")) as f:
        s = json.load(f)
    with open(os.path.join(d, "force_displacement.csv")) as f:
        rows = list(csv.DictReader(f))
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
        "klu_factorizations": s["time_s"]["integrator_klu_factorizations"] + s["events"]["relaxation_factorizations"],
        "median_step_s": s["step_size_s"]["median"],
        "median_step_over_explicit": s["median_step_over_explicit_critical_step"],
        "steps_per_breakage_event_median": e["steps_per_breakage_event_median"],
        "bonds_broken": e["bonds_broken"],
        "peak_force_N": s["results"]["peak_force_N"],
        "energy_balance_error": s["energy_J"]["balance_error_relative_to_max_plate_work"],
    }


def main():
    case_file, before, after, out = sys.argv[1:5]
    (sb, rb, tb), (sa, ra, ta) = load(before), load(after)
    t_cut = min(tb, ta)
    diffs = [float(x["plate_force_N"]) - float(y["plate_force_N"])
             for x, y in zip(rb, ra) if float(x["time_s"]) < t_cut]
    rms = (sum(d * d for d in diffs) / len(diffs)) ** 0.5 if diffs else float("nan")
    B, A = row(sb), row(sa)
    res = {"case": case_file, "before": B, "after": A,
           "wall_time_ratio_before_over_after": B["wall_s"] / A["wall_s"],
           "step_ratio_before_over_after": B["steps"] / A["steps"],
           "pre_breakage_rms_force_difference_N": rms,
           "pre_breakage_rms_over_peak": rms / max(B["peak_force_N"], 1e-300)}
    keys = list(B.keys())
    md = [f"# Quasi-static integrator benchmark: {case_file}", "",
          "| quantity | before (CVODES) | after (IDAS, slaved coordinates out of the error test) |",
          "|---|---|---|"]
    for k in keys[1:]:
        md.append(f"| {k} | {B[k]:.6g} | {A[k]:.6g} |" if isinstance(B[k], float) else f"| {k} | {B[k]} | {A[k]} |")
    md += ["", f"wall-time ratio before/after: {res['wall_time_ratio_before_over_after']:.2f}; "
           f"step ratio: {res['step_ratio_before_over_after']:.2f}; RMS plate-force difference before the first "
           f"breakage: {rms:.3g} N ({res['pre_breakage_rms_over_peak']:.2g} of the peak force)", ""]
    for name, text in (("results.json", json.dumps(res, indent=2) + "\n"), ("results.md", "\n".join(md))):
        tmp = os.path.join(out, name + ".tmp")
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, os.path.join(out, name))


if __name__ == "__main__":
    main()
