"""Checks the scaling section of a scripts/bench results.json (tests/bench.cmake): one size N, given on the command
line, with its measured quantities present and plausible. Usage: check_bench_scaling.py RESULTS_JSON N"""
import json
import sys


def main():
    res, n = json.load(open(sys.argv[1])), int(sys.argv[2])
    sc = res["scaling"]
    problems = []
    rows = [r for r in sc["sizes"] if r["particles_requested"] == n]
    if len(rows) != 1:
        sys.exit(f"check_bench_scaling: expected one row for N = {n}, got {len(rows)}")
    r = rows[0]
    if r["status"] not in ("complete", "stopped"):
        problems.append(f"status {r['status']}: {r.get('status_text')}")
    else:
        for k in ("bonds", "equations", "steps", "newton_iterations", "share_rhs", "share_klu_factorization",
                  "steps_per_breakage_event_median", "strain_reached"):
            if k not in r:
                problems.append(f"missing {k}")
        if not 0 < r["particles"] <= n:
            problems.append(f"particles {r['particles']}")
        if r["klu_factor_lu_nnz_max"] + r["klu_factor_offdiagonal_nnz_max"] < r["jacobian_nnz"]:
            problems.append("KLU factor nnz below the Jacobian nnz")
        if not r["peak_rss_bytes_solver_stats"] > 0 or not r["max_rss_bytes"] > 0:
            problems.append("peak RSS not positive")
        if r["status"] == "stopped" and not r.get("extrapolated_process_wall_s"):
            problems.append("a stopped run without its extrapolation")
        if not 0 < r["protocol_time_fraction_reached"] <= 1:
            problems.append(f"protocol time fraction {r['protocol_time_fraction_reached']}")
    if [t["particles"] for t in sc["targets"]] != [10000, 100000]:
        problems.append("targets of issue 5 not listed")
    if not sc["machine"]["cpu_model"]:
        problems.append("no CPU model")
    if problems:
        sys.exit("check_bench_scaling: " + "; ".join(problems))
    print(f"check_bench_scaling: N = {n}: {r['status_text']}")


if __name__ == "__main__":
    main()
