#!/usr/bin/env python3
"""Runs the four variants of cases/multisphere_vs_bpm and draws their force-displacement curves on one plot.

Usage: plot_multisphere_vs_bpm.py [IBOND [OUT_DIR]]   (defaults: build/ibond, out/multisphere_vs_bpm)
  -> OUT_DIR/<variant>/ (the runs) and OUT_DIR/multisphere_vs_bpm.png; prints each variant's peak force.
Log force axis: the rigid clumps carry ~100x the force of the breakable bonded agglomerates (README).
Uses Debian's python3-matplotlib (Agg backend). Units: displacement in um, force in mN.
"""
import csv
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.join(HERE, "..", "cases", "multisphere_vs_bpm")
VARIANTS = [
    ("a_multisphere_viscoelastic", "(a) multi-sphere, Hertz + dashpot (e = 0.5)"),
    ("b_multisphere_plastic", "(b) multi-sphere, Thornton-Ning"),
    ("c_bpm_elastic", "(c) bonded, elastic bonds"),
    ("d_bpm_maxwell", "(d) bonded, Maxwell bonds"),
]


def main(ibond, out_dir):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, label in VARIANTS:
        run = os.path.join(out_dir, name)
        subprocess.run([ibond, "run", os.path.join(CASES, name + ".toml"), "--out", run, "--no-plot", "--quiet"],
                       check=True)
        with open(os.path.join(run, "force_displacement.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        d = [float(r["plate_displacement_m"]) * 1e6 for r in rows]
        fp = [max(float(r["plate_force_N"]) * 1e3, 1e-6) for r in rows]
        ax.plot(d, fp, "-", lw=1.2, label=label)
        peak = json.load(open(os.path.join(run, "solver_stats.json")))["results"]["peak_force_N"]
        print(f"{name}: peak plate force {peak:.4g} N")
    ax.set_yscale("log")
    ax.set_ylim(1e-3, None)
    ax.set_xlabel("plate displacement [um]")
    ax.set_ylabel("plate force [mN]")
    ax.set_title("one ellipsoidal agglomerate shape, four representations")
    ax.legend(fontsize=8)
    fig.tight_layout()
    png = os.path.join(out_dir, "multisphere_vs_bpm.png")
    fig.savefig(png + ".tmp.png", dpi=130)
    os.replace(png + ".tmp.png", png)
    print(png)


if __name__ == "__main__":
    args = sys.argv[1:]
    main(args[0] if args else os.path.join(HERE, "..", "build", "ibond"),
         args[1] if len(args) > 1 else os.path.join(HERE, "..", "out", "multisphere_vs_bpm"))
