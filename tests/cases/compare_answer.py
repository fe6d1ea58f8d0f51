#!/usr/bin/env python3
"""Compare a run's solver_stats.json (or a driver script's summary.json) with a stored answer file (JSON).

Answer file format:
  {"origin": "...how the stored values were produced...",
   "checks": [{"path": "results.peak_force_N", "value": 0.0123, "rel_tol": 0.02, "why": "..."},
              {"path": "results.bonds_broken", "value": 40, "abs_tol": 4, "why": "..."},
              {"path": "net_force_relative_to_preload", "file": "placement.json", "max": 1e-6, "why": "..."},
              {"monotone": ["runs[name=slow].peak_force_N", "runs[name=fast].peak_force_N"],
               "direction": "increasing", "why": "..."}, ...]}
`path` is a dot path into the JSON; list items are addressed as name[key=value] (e.g.
results.segments[name=hold].plate_force_end_N). `file` (optional) names another JSON file in the same directory as
the first argument. A check has a stored value with a tolerance, or bounds (`min`, `max`), or is a `monotone`
sequence of paths (strictly increasing or decreasing). Every check prints a line; the exit status is 1 if any fails.
"""
import json
import os
import sys


def lookup(doc, path):
    node = doc
    for part in path.split("."):
        if "[" in part:
            key, sel = part[:-1].split("[")
            field, want = sel.split("=")
            node = next(item for item in node[key] if str(item[field]) == want)
        else:
            node = node[part]
    return node


def main(stats_file, answer_file):
    docs = {}

    def doc(name):
        if name not in docs:
            docs[name] = json.load(open(stats_file if name is None else os.path.join(os.path.dirname(stats_file), name)))
        return docs[name]

    answer = json.load(open(answer_file))
    failed = 0
    for c in answer["checks"]:
        d = doc(c.get("file"))
        if "monotone" in c:
            vals = [lookup(d, p) for p in c["monotone"]]
            inc = c["direction"] == "increasing"
            ok = all((b > a) if inc else (b < a) for a, b in zip(vals, vals[1:]))
            print(f"{'ok  ' if ok else 'FAIL'} {c['direction']}: " + ", ".join(f"{v:.6g}" for v in vals))
        elif "value" in c:
            got, want = lookup(d, c["path"]), c["value"]
            tol = c.get("abs_tol", 0.0) + c.get("rel_tol", 0.0) * abs(want)
            ok = abs(got - want) <= tol
            print(f"{'ok  ' if ok else 'FAIL'} {c['path']}: got {got:.6g}, stored {want:.6g}, tolerance {tol:.3g}")
        else:
            got = lookup(d, c["path"])
            ok = c.get("min", -float("inf")) <= got <= c.get("max", float("inf"))
            print(f"{'ok  ' if ok else 'FAIL'} {c['path']}: got {got:.6g}, allowed [{c.get('min', '-inf')}, "
                  f"{c.get('max', 'inf')}]")
        failed += not ok
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
