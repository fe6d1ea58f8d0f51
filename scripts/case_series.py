"""Shared helpers of the case-library driver scripts (scripts/run_rate_series, scripts/run_stiffness_study):
run one variant of a case through `ibond run --set ...`, read its force-displacement curve and summary, and write
files atomically (temporary name + rename). SI units throughout."""
import csv
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_variant(ibond, case, out, settings):
    """Runs `ibond run case --out out --set k=v ...`; returns (curve columns, solver_stats dict)."""
    cmd = [ibond, "run", case, "--out", out, "--no-plot", "--quiet"]
    for k, v in settings.items():
        cmd += ["--set", f"{k}={v!r}" if isinstance(v, float) else f"{k}={v}"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    with open(os.path.join(out, "force_displacement.csv")) as f:
        rows = list(csv.DictReader(f))
    cols = {k: [float(row[k]) for row in rows] for k in rows[0]}
    with open(os.path.join(out, "solver_stats.json")) as f:
        stats = json.load(f)
    return cols, stats


def loading_branch(cols, drop=None):
    """(displacement, force) of the first loading from the settled start up to its peak force: the largest force
    while the plate moves down, or (drop = 0.2) the first peak, the largest force before the force first falls
    below (1 - drop) times its running maximum (the first major load drop, the breakage force of a test)."""
    d, F = cols["plate_displacement_m"], cols["plate_force_true_N"]
    end = next((i for i in range(1, len(d)) if d[i] < d[i - 1]), len(d))
    k = max(range(end), key=lambda i: F[i])
    if drop is not None:
        best = 0
        for i in range(end):
            if F[i] > F[best]:
                best = i
            elif F[i] < (1 - drop) * F[best]:
                k = best
                break
    return d[: k + 1], F[: k + 1]


def write_atomic(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def default_ibond():
    return os.path.join(ROOT, "build", "ibond")

