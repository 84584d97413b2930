#!/bin/sh
# Compares `rbcshape coefficients --json` on the Table II parameter set with the values printed in
# the paper's Table II (J). Independent reason: these numbers are the paper's, typed in by hand.
set -eu
out=$(mktemp)
trap 'rm -f "$out"' EXIT
"$1" coefficients "$2" --json > "$out"
/usr/bin/python3 - "$out" <<'PY'
import json, sys
paper = {  # Table II of [T], n = 1, 2, 3, in J
    "spring": [1.9840e-19, 1.0821e-19, 0.5902e-19],
    "bending": [2.3578e-17, 2.0326e-17, 1.7522e-17],
    "local_area": [1.1390e-19, 0.9504e-19, 0.7930e-19],
    "total_area": [1.1682e-13, 0.9747e-13, 0.8134e-13],
    "volume": [8.7452e-15, 8.1812e-15, 7.6537e-15],
    "ddad": [1.6172e-13, 3.1713e-18, 6.2191e-23],
    "diad": [0.5390e-13, 1.0571e-18, 2.0730e-23],
}
rows = {r["property"]: r["khat_J"] for r in json.load(open(sys.argv[1]))["coefficients"]}
worst = 0.0
for k, vals in paper.items():
    for n, v in enumerate(vals):
        rel = abs(rows[k][n] - v) / v
        worst = max(worst, rel)
        print(f"{k:11s} n={n+1}: computed {rows[k][n]:.5e} paper {v:.4e} rel {rel:.2e}")
assert worst < 2e-4, worst
print(f"all 21 Table II entries within 2e-4 (worst {worst:.2e})")
PY
