#!/usr/bin/env python3
"""Plot force_displacement.csv (and breakage events from events.csv) of an ibond run directory.

Usage: plot_force_displacement.py OUT_DIR   -> OUT_DIR/force_displacement.png (written atomically)
Uses Debian's python3-matplotlib (Agg backend, no display needed). Units: displacement in um, force in mN.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plotting import save_atomically  # noqa: E402  (scripts/plotting.py)


def read(path):
    with open(path, newline="") as f:  # lines starting with '#' (non-physical settings) are skipped
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main(out_dir):
    rows = read(os.path.join(out_dir, "force_displacement.csv"))
    events = read(os.path.join(out_dir, "events.csv"))
    d = [float(r["plate_displacement_m"]) * 1e6 for r in rows]
    fp = [float(r["plate_force_N"]) * 1e3 for r in rows]
    fq = [float(r["pin_force_N"]) * 1e3 for r in rows]
    t = [float(r["time_s"]) for r in rows]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    ax.plot(d, fp, "-", lw=1.2, label="plate force")
    ax.plot(d, fq, "--", lw=0.8, label="pin force")
    br = [e for e in events if e["kind"].startswith("bond_")]
    if br:
        bd = [float(e["plate_displacement_m"]) * 1e6 for e in br]
        # force at the event: interpolate the plate force in time
        bt = [float(e["time_s"]) for e in br]
        bf = []
        for te in bt:
            k = max(1, min(len(t) - 1, next((i for i, tt in enumerate(t) if tt >= te), len(t) - 1)))
            w = 0 if t[k] == t[k - 1] else (te - t[k - 1]) / (t[k] - t[k - 1])
            bf.append(fp[k - 1] + w * (fp[k] - fp[k - 1]))
        ax.plot(bd, bf, "rx", ms=4, label=f"bond breakage ({len(br)})")
    ax.set_xlabel("plate displacement [um]")
    ax.set_ylabel("force [mN]")
    ax.grid(alpha=0.3)
    ax.legend()
    bx.plot(t, fp, "-", lw=1.2)
    bx.set_xlabel("time [s]")
    bx.set_ylabel("plate force [mN]")
    bx.grid(alpha=0.3)
    fig.suptitle(os.path.basename(os.path.normpath(out_dir)))
    fig.tight_layout()
    save_atomically(fig, os.path.join(out_dir, "force_displacement.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
