#!/usr/bin/env python3
"""Plot the particle snapshots of an ibond run directory (output.snapshots_per_segment > 0; README "Outputs").

Usage: plot_snapshots.py OUT_DIR   -> OUT_DIR/snapshots.png (written atomically)
Three side views (x-z plane) from snapshots.pvd: the start, the snapshot at the largest plate displacement and the
last one. Each sphere (a particle, or a member of a multi-sphere clump) is a circle of its radius at its centre,
coloured by its fragment at that time (grey: the
largest fragment; colours: the others), intact bonds as thin lines, the plate and the pin (face and radius) in
light grey. Reads the .vtp files with Python's XML parser; uses Debian's python3-matplotlib (Agg backend). Units: um.
"""
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plotting import save_atomically  # noqa: E402  (scripts/plotting.py)
from matplotlib.collections import LineCollection, PatchCollection  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402


def read_vtp(path):
    root = ET.parse(path).getroot()
    arrays = {}
    for a in root.iter("DataArray"):
        arrays.setdefault(a.get("Name"), [float(v) for v in (a.text or "").split()])
    piece = root.find("PolyData/Piece")
    lines = [int(v) for v in piece.find("Lines/DataArray[@Name='connectivity']").text.split()] \
        if piece.find("Lines/DataArray[@Name='connectivity']").text else []
    return arrays, lines


def panel(ax, arrays, lines, title, limits):
    um = 1e6
    xyz = arrays["position_m"]
    x, z = [v * um for v in xyz[0::3]], [v * um for v in xyz[2::3]]
    r = [v * um for v in arrays["radius_m"]]
    frag = [int(v) for v in arrays["fragment"]]
    cmap = plt.get_cmap("tab10")
    colours = ["0.75" if f == 0 else cmap((f - 1) % 10) for f in frag]
    ax.add_collection(PatchCollection([Circle((x[k], z[k]), r[k]) for k in range(len(x))], facecolors=colours,
                                      edgecolors="0.3", linewidths=0.3, alpha=0.85))
    ax.add_collection(LineCollection([((x[i], z[i]), (x[j], z[j])) for i, j in zip(lines[0::2], lines[1::2])],
                                     colors="k", linewidths=0.4, alpha=0.6))
    (x0, x1), (z0, z1) = limits
    pin_top, plate = arrays["pin_top_z_m"][0] * um, arrays["plate_z_m"][0] * um
    pr, pc = arrays["pin_radius_m"][0] * um, arrays["pin_center_x_m"][0] * um
    ax.add_patch(Rectangle((pc - pr, z0), 2 * pr, pin_top - z0, facecolor="0.9", edgecolor="k", lw=0.8))
    ax.add_patch(Rectangle((x0, plate), x1 - x0, max(z1 - plate, 0), facecolor="0.9", edgecolor="k", lw=0.8))
    ax.set_xlim(x0, x1)
    ax.set_ylim(z0, z1)
    ax.set_aspect("equal")
    nfrag = max(frag) + 1 if frag else 0
    ax.set_title(f"{title}\nt = {arrays['time_s'][0]:.3g} s, d = {arrays['plate_displacement_m'][0] * um:.3g} um, "
                 f"{len(x)} spheres, {len(lines) // 2} bonds, {nfrag} fragments", fontsize=8)
    ax.set_xlabel("x [um]")
    ax.set_ylabel("z [um]")


def main(out_dir):
    root = ET.parse(os.path.join(out_dir, "snapshots.pvd")).getroot()
    files = [os.path.join(out_dir, d.get("file")) for d in root.iter("DataSet")]
    snaps = [read_vtp(f) for f in files]
    peak = max(range(len(snaps)), key=lambda k: snaps[k][0]["plate_displacement_m"][0])
    chosen = [(0, "start"), (peak, "largest plate displacement"), (len(snaps) - 1, "end")]
    # common limits: every particle of the chosen snapshots, the pin face and the plate
    xs, zs = [], []
    for k, _ in chosen:
        a = snaps[k][0]
        p, r = a["position_m"], a["radius_m"]
        xs += [p[3 * i] + s * r[i] for i in range(len(r)) for s in (-1, 1)]
        zs += [p[3 * i + 2] + s * r[i] for i in range(len(r)) for s in (-1, 1)]
        zs += [a["plate_z_m"][0], a["pin_top_z_m"][0]]
    pad = 0.05 * (max(xs) - min(xs))
    limits = ((min(xs) * 1e6 - pad * 1e6, max(xs) * 1e6 + pad * 1e6), (min(zs) * 1e6 - pad * 1e6,
                                                                        max(zs) * 1e6 + pad * 1e6))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.8))
    for ax, (k, title) in zip(axes, chosen):
        panel(ax, *snaps[k], title, limits)
    fig.suptitle(f"{os.path.basename(os.path.normpath(out_dir))}: side view (x-z), colour = fragment "
                 "(grey: the largest)", fontsize=10)
    fig.tight_layout()
    save_atomically(fig, os.path.join(out_dir, "snapshots.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
