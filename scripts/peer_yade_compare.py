#!/usr/bin/env python3
"""Peer comparison with Yade (README "Peer comparison with Yade"): key numbers of Yade's curve and of ibond runs.

    scripts/peer_yade_compare.py --yade cases/peer_yade/n250 --run implicit=OUT1 --run explicit=OUT2 \
        [--md table.md] [--json table.json] [--png curves.png]

Yade: <yade>/curve.csv (time_s, displacement_m, force_N, phase) and <yade>/meta.json (bond count, broken fraction,
cost). ibond: <run>/force_displacement.csv (plate_displacement_m, plate_force_N, intact_bonds; '#' lines skipped)
and <run>/solver_stats.json (wall time). The numbers, the same definitions for both (Yade's agglo_post.py):
  k_init    least-squares slope (with intercept) of F(d) over the loading points with d <= 2e-6 m, before the peak [N/m]
  F_peak    largest force of the loading [N], d_peak its displacement [m]
  broken    broken-bond fraction at the end of the loading (15 % of D): 1 - intact_end / intact_start
  rms_pre   RMS of F_ibond - F_yade (ibond interpolated at Yade's points) over d <= Yade's d_peak, / Yade's F_peak
SI units throughout.
"""
import argparse
import csv
import json
import math
import os


def linfit_slope(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / sxx


def key_numbers(d, F, dwin=2e-6):
    ipk = max(range(len(F)), key=lambda k: F[k])
    pre = [(a, b) for a, b in zip(d[:ipk + 1], F[:ipk + 1]) if a <= dwin]
    return dict(k_init_N_per_m=linfit_slope([p[0] for p in pre], [p[1] for p in pre]),
                F_peak_N=F[ipk], d_peak_m=d[ipk])


def read_rows(fn):
    with open(fn) as f:
        lines = [l for l in f if not l.startswith('#')]
    return list(csv.DictReader(lines))


def yade_numbers(folder):
    rows = [r for r in read_rows(os.path.join(folder, 'curve.csv')) if r['phase'] == 'load']
    d = [float(r['displacement_m']) for r in rows]
    F = [float(r['force_N']) for r in rows]
    meta = json.load(open(os.path.join(folder, 'meta.json')))
    out = key_numbers(d, F)
    out.update(broken_fraction=meta['result']['bonds_broken_frac'], wall_s=meta['wall_s_protocol'],
               steps=meta['steps_total'], label='Yade 2023.02a (explicit, local damping 0.2)')
    return out, d, F


def interp(x, xs, ys):
    if x <= xs[0]:
        return ys[0]
    for k in range(1, len(xs)):
        if xs[k] >= x:
            a = (x - xs[k - 1]) / (xs[k] - xs[k - 1]) if xs[k] > xs[k - 1] else 1.0
            return ys[k - 1] + a * (ys[k] - ys[k - 1])
    return ys[-1]


def ibond_numbers(folder, yd, yF, ypeak):
    rows = read_rows(os.path.join(folder, 'force_displacement.csv'))
    d = [float(r['plate_displacement_m']) for r in rows]
    F = [float(r['plate_force_N']) for r in rows]
    intact = [int(float(r['intact_bonds'])) for r in rows]
    out = key_numbers(d, F)
    out['broken_fraction'] = 1 - intact[-1] / intact[0]
    out['d_end_m'] = d[-1]
    pre = [(a, b) for a, b in zip(yd, yF) if a <= ypeak['d_peak_m'] and a <= d[-1]]
    out['rms_pre_peak_over_yade_peak'] = math.sqrt(
        sum((interp(a, d, F) - b) ** 2 for a, b in pre) / len(pre)) / ypeak['F_peak_N']
    st = os.path.join(folder, 'solver_stats.json')
    if os.path.exists(st):
        s = json.load(open(st))
        out['wall_s'] = s.get('time_s', {}).get('wall', float('nan'))
        out['steps'] = s.get('integrator_counters', {}).get('steps', s.get('steps'))
        out['integrator'] = s.get('integrator', '')
    return out, d, F


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--yade', required=True, help='peer folder with curve.csv and meta.json')
    ap.add_argument('--run', action='append', default=[], help='LABEL=DIR of an ibond run (repeatable)')
    ap.add_argument('--md', help='Markdown table to write')
    ap.add_argument('--json', help='JSON to write')
    ap.add_argument('--png', help='plot of the curves')
    a = ap.parse_args()
    y, yd, yF = yade_numbers(a.yade)
    table = [('Yade', y)]
    curves = [('Yade', yd, yF)]
    for spec in a.run:
        label, folder = spec.split('=', 1)
        n, d, F = ibond_numbers(folder, yd, yF, y)
        table.append((label, n))
        curves.append((label, d, F))
    hdr = ('| run | k_init [N/m] | F_peak [mN] | d at peak [um] | broken at end | RMS pre-peak / Yade peak '
           '| wall [s] |\n|---|---|---|---|---|---|---|\n')
    md = hdr
    for label, n in table:
        rms = n.get('rms_pre_peak_over_yade_peak')
        md += '| {} | {:.0f} | {:.2f} | {:.2f} | {:.1f} % | {} | {} |\n'.format(
            label, n['k_init_N_per_m'], 1e3 * n['F_peak_N'], 1e6 * n['d_peak_m'], 100 * n['broken_fraction'],
            '—' if rms is None else '{:.3f}'.format(rms),
            '{:.1f}'.format(n['wall_s']) if isinstance(n.get('wall_s'), (int, float)) else '—')
    print(md, end='')
    if a.md:
        open(a.md, 'w').write(md)
    if a.json:
        json.dump({label: n for label, n in table}, open(a.json, 'w'), indent=1)
    if a.png:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for label, d, F in curves:
            ax.plot([1e6 * x for x in d], [1e3 * f for f in F], label=label, lw=1)
        ax.set_xlabel('plate displacement [um]')
        ax.set_ylabel('plate force [mN]')
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(a.png, dpi=120)


if __name__ == '__main__':
    main()
