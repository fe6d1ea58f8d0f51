#!/usr/bin/env python3
"""Compare a run's solver_stats.json with a stored answer file (JSON).

Answer file format:
  {"origin": "...how the stored values were produced...",
   "checks": [{"path": "results.peak_force_N", "value": 0.0123, "rel_tol": 0.02, "why": "..."},
              {"path": "results.bonds_broken", "value": 40, "abs_tol": 4, "why": "..."}, ...]}
`path` is a dot path into solver_stats.json; list items are addressed as name[key=value] (e.g.
results.segments[name=hold].plate_force_end_N). Every check prints a line; the exit status is 1 if any fails.
"""
import json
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
    stats = json.load(open(stats_file))
    answer = json.load(open(answer_file))
    failed = 0
    for c in answer["checks"]:
        got = lookup(stats, c["path"])
        want = c["value"]
        tol = c.get("abs_tol", 0.0) + c.get("rel_tol", 0.0) * abs(want)
        ok = abs(got - want) <= tol
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {c['path']}: got {got:.6g}, stored {want:.6g}, tolerance {tol:.3g}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
