#!/usr/bin/python3
"""Two sweeps' results.csv agree case by case: same cases, same status, every number equal to
`rtol` relative (wall time and notes aside, which say how and when a case ran, not what it gave).
Usage: compare_results.py A.csv B.csv [rtol]"""
import csv
import math
import sys


def rows(path):
    with open(path) as f:
        return {r["case"]: r for r in csv.DictReader(l for l in f if not l.startswith("#"))}


a, b = rows(sys.argv[1]), rows(sys.argv[2])
rtol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-12
assert list(a) == list(b), ("different cases", list(a), list(b))
worst = 0.0
for case, ra in a.items():
    rb = b[case]
    assert ra["status"] == "converged", (case, ra["status"], ra["note"])
    for k, va in ra.items():
        if k in ("wall_time_s", "note"):
            continue
        vb = rb[k]
        try:
            x, y = float(va), float(vb)
        except ValueError:
            assert va == vb, (case, k, va, vb)
            continue
        if math.isnan(x) and math.isnan(y):
            continue
        rel = abs(x - y) / max(abs(x), abs(y), 1e-300)
        worst = max(worst, rel)
        assert rel <= rtol, (case, k, x, y, rel)
print(f"{len(a)} cases agree: worst relative difference {worst:.1e} (limit {rtol:g})")
