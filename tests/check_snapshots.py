#!/usr/bin/env python3
"""CTest snapshots.<case>: the particle snapshots of a real run, read back by an XML parser (io/snapshots.hpp).

usage: check_snapshots.py IBOND CASE OUT

Runs `IBOND run CASE --out OUT --set output.snapshots_per_segment=S` three times into the same directory and checks:
  S = 4: snapshots.pvd lists 1 + 4 x (protocol segments) files with strictly increasing times, the first at the
         first sample's time; each file is well-formed XML (xml.etree), its time_s equals its pvd timestep and a
         time of force_displacement.csv (the sample grid, 200 per segment, holds the snapshot grid; within 1e-9 of
         the protocol's end time); the declared counts match the arrays (3 coordinates per point, one vertex per
         point, offsets 1..N and 2, 4, ..., 2 L, connectivity within the points); its lines are as many as the
         intact_bonds of that sample and the per-point `bonds` sum to twice their number; plate_z_m +
         plate_displacement_m is the same in every file (the plate's face moves by its displacement); the fragment
         labels are 0..F-1 with sizes that do not increase; the last snapshot's points are final_particles.csv's particles
         that were not removed, at their positions within 1e-9 of their radius;
  S = 2: the files beyond 1 + 2 x segments that the first run left are gone, the pvd lists the new ones;
  S = 0: snapshots.pvd and snapshots/ are gone.
SI units: times in s, positions and radii in m.
"""
import csv
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path


def fail(msg):
    print(f"check_snapshots: FAIL: {msg}")
    sys.exit(1)


def run(ibond, case, out, s):
    cmd = [ibond, "run", case, "--out", out, "--no-plot", "--quiet", "--set", f"output.snapshots_per_segment={s}"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"{' '.join(cmd)} exited with {p.returncode}: {p.stderr}")


def numbers(array, kind=float):
    return [kind(v) for v in (array.text or "").split()]


def data_array(parent, name):
    for a in parent.iter("DataArray"):
        if a.get("Name") == name:
            return a
    fail(f"no DataArray {name}")


def pvd_entries(out):
    root = ET.parse(Path(out) / "snapshots.pvd").getroot()
    if root.get("type") != "Collection":
        fail("snapshots.pvd is not a VTK collection")
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def check_file(path, t_pvd, samples, t_scale):
    root = ET.parse(path).getroot()
    if root.get("type") != "PolyData":
        fail(f"{path}: not PolyData")
    poly = root.find("PolyData")
    t = numbers(data_array(poly.find("FieldData"), "time_s"))
    if len(t) != 1 or t[0] != t_pvd:
        fail(f"{path}: time_s {t} against the pvd's {t_pvd}")
    piece = poly.find("Piece")
    n, nv, nl = (int(piece.get(k)) for k in ("NumberOfPoints", "NumberOfVerts", "NumberOfLines"))
    pts = numbers(data_array(piece.find("Points"), "position_m"))
    ids = numbers(data_array(piece.find("PointData"), "id"), int)
    radii = numbers(data_array(piece.find("PointData"), "radius_m"))
    bonds = numbers(data_array(piece.find("PointData"), "bonds"), int)
    frag = numbers(data_array(piece.find("PointData"), "fragment"), int)
    if len(pts) != 3 * n or not (len(ids) == len(radii) == len(bonds) == len(frag) == n) or nv != n:
        fail(f"{path}: declared {n} points / {nv} verts, arrays of {len(pts) / 3}, {len(ids)}, {len(radii)}")
    verts = piece.find("Verts")
    if numbers(data_array(verts, "connectivity"), int) != list(range(n)) or \
       numbers(data_array(verts, "offsets"), int) != list(range(1, n + 1)):
        fail(f"{path}: vertices are not 0..N-1 with offsets 1..N")
    lines = piece.find("Lines")
    conn = numbers(data_array(lines, "connectivity"), int)
    if len(conn) != 2 * nl or numbers(data_array(lines, "offsets"), int) != list(range(2, 2 * nl + 1, 2)):
        fail(f"{path}: {nl} lines declared, connectivity of {len(conn)} and offsets not 2, 4, ...")
    if conn and (min(conn) < 0 or max(conn) >= n):
        fail(f"{path}: a line end outside the points")
    if sum(bonds) != 2 * nl:
        fail(f"{path}: per-point bonds sum to {sum(bonds)}, against 2 x {nl} lines")
    sizes = [frag.count(k) for k in range(max(frag) + 1)] if frag else []
    if any(s == 0 for s in sizes) or sizes != sorted(sizes, reverse=True):
        fail(f"{path}: fragment sizes {sizes} are not 0..F-1 by decreasing size")
    match = [s for s in samples if abs(float(s["time_s"]) - t_pvd) <= 1e-9 * t_scale]
    if len(match) != 1:
        fail(f"{path}: t = {t_pvd} s is not one sample time of force_displacement.csv")
    if int(match[0]["intact_bonds"]) != nl:
        fail(f"{path}: {nl} lines against intact_bonds = {match[0]['intact_bonds']} at t = {t_pvd} s")
    field = poly.find("FieldData")
    plate_top = numbers(data_array(field, "plate_z_m"))[0] + numbers(data_array(field, "plate_displacement_m"))[0]
    return dict(zip(ids, zip(pts[0::3], pts[1::3], pts[2::3], radii))), nl, plate_top


def main():
    ibond, case, out = sys.argv[1:4]
    segments = len(tomllib.load(open(case, "rb"))["protocol"])
    run(ibond, case, out, 4)
    entries = pvd_entries(out)
    if len(entries) != 1 + 4 * segments:
        fail(f"{len(entries)} snapshots, expected 1 + 4 x {segments}")
    times = [t for t, _ in entries]
    if any(b <= a for a, b in zip(times, times[1:])):
        fail(f"snapshot times not increasing: {times}")
    samples = list(csv.DictReader(open(Path(out) / "force_displacement.csv")))
    if times[0] != float(samples[0]["time_s"]):
        fail(f"first snapshot at {times[0]} s, first sample at {samples[0]['time_s']} s")
    t_scale = max(abs(times[-1]), 1e-300)
    lines, plate_tops = [], []
    for t, f in entries:
        last, nl, plate_top = check_file(Path(out) / f, t, samples, t_scale)
        lines.append(nl)
        plate_tops.append(plate_top)
    if max(plate_tops) - min(plate_tops) > 1e-12 * max(abs(v) for v in plate_tops):
        fail(f"plate_z_m + plate_displacement_m is not constant: {plate_tops}")
    final = {int(r["id"]): r for r in csv.DictReader(open(Path(out) / "final_particles.csv")) if r["removed"] == "0"}
    if set(final) != set(last):
        fail(f"last snapshot holds {len(last)} particles, final_particles.csv {len(final)} not removed")
    for pid, (x, y, z, r) in last.items():
        f = final[pid]
        d = max(abs(x - float(f["x_m"])), abs(y - float(f["y_m"])), abs(z - float(f["z_m"])))
        if d > 1e-9 * r or r != float(f["radius_m"]):
            fail(f"particle {pid}: last snapshot {x, y, z, r} against final_particles.csv {dict(f)}")
    print(f"check_snapshots: {len(entries)} snapshots, {len(last)} particles at the end, lines {lines[0]} -> "
          f"{lines[-1]}")
    run(ibond, case, out, 2)
    files = sorted(p.name for p in (Path(out) / "snapshots").iterdir())
    listed = sorted(Path(f).name for _, f in pvd_entries(out))
    if len(listed) != 1 + 2 * segments or files != listed:
        fail(f"after the rerun with 2 per segment: files {files}, pvd {listed}")
    run(ibond, case, out, 0)
    if (Path(out) / "snapshots.pvd").exists() or (Path(out) / "snapshots").exists():
        fail("a run without snapshots left the earlier run's")
    print("check_snapshots: OK")


if __name__ == "__main__":
    main()
