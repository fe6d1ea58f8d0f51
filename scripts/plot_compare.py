#!/usr/bin/env python3
"""Plot the implicit and explicit force-displacement curves of an `ibond compare` directory on one figure.

Usage: plot_compare.py DIR   (DIR/implicit/force_displacement.csv, DIR/explicit/force_displacement.csv,
DIR/compare.json) -> DIR/compare.png (written atomically). Debian's python3-matplotlib, Agg backend. Units in the
plot: displacement in um, force in mN; lines starting with '#' (non-physical settings) are skipped.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main(d):
    info = json.load(open(os.path.join(d, "compare.json")))
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for name, style in (("implicit", "-"), ("explicit", "--")):
        rows = read(os.path.join(d, name, "force_displacement.csv"))
        run = info[name]
        label = f"{name}: {run['integrator']}, {run['mode']}, {run['steps']} steps, {run['wall_s']:.3g} s"
        ax.plot([float(r["plate_displacement_m"]) * 1e6 for r in rows],
                [float(r["plate_force_N"]) * 1e3 for r in rows], style, lw=1.2, label=label)
        bx.plot([float(r["time_s"]) for r in rows], [float(r["plate_force_N"]) * 1e3 for r in rows], style, lw=1.2)
    diff = info["difference"]
    ax.set_title(f"RMS difference {diff['rms_force_over_implicit_peak']:.2g} of the peak", fontsize=10)
    ax.set_xlabel("plate displacement [um]")
    ax.set_ylabel("plate force [mN]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    bx.set_xlabel("time [s]")
    bx.set_ylabel("plate force [mN]")
    bx.grid(alpha=0.3)
    fig.tight_layout()
    tmp = os.path.join(d, "compare.png.tmp.png")
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, os.path.join(d, "compare.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
