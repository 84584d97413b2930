#!/bin/sh
# The stability certificate end to end: `rbcshape run` writes it into summary.json and final.vtp;
# `rbcshape stability RUN_DIR` recomputes it from the folder (same verdict and eigenvalues, to
# the LOBPCG tolerance), writes stability.json and mode.vtp, exits 0 for a minimum; a folder that
# is not a finished run is refused with exit 2 and the missing file named.
set -eu
exe="$1"; scene="$2"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$exe" run "$scene" --set mesh.level=3 --no-plot --quiet --out "$out/run"
"$exe" stability "$out/run" --modes 3 --no-plot > "$out/stability.log" || { cat "$out/stability.log"; exit 1; }
cat "$out/stability.log"
grep -q "^$out/run: minimum" "$out/stability.log" || { echo "no minimum verdict"; exit 1; }
grep -q 'Name="softest_mode" NumberOfComponents="3"' "$out/run/final.vtp" || { echo "final.vtp: no softest_mode"; exit 1; }
grep -q 'Name="softest_mode"' "$out/run/mode.vtp" || { echo "mode.vtp: no softest_mode"; exit 1; }
/usr/bin/python3 - "$out/run" <<'PY'
import json, sys
run = json.load(open(sys.argv[1] + "/summary.json"))["stability"]
again = json.load(open(sys.argv[1] + "/stability.json"))
assert run["verdict"] == again["verdict"] == "minimum", (run["verdict"], again["verdict"])
assert run["rigid_modes_removed"] == 6 and run["is_minimum"] is True and run["equilibrium"] is True
assert len(run["lowest_eigenvalues"]) == 2 and len(again["lowest_eigenvalues"]) == 3
for a, b in zip(run["lowest_eigenvalues"], again["lowest_eigenvalues"]):
    assert abs(a - b) <= 1e-3 * abs(a), (a, b)
assert 0 < run["tolerance"] < run["lowest_eigenvalues"][0], run["tolerance"]
assert "ε/µm²" in run["units"] and again["code_version"]
PY
mkdir "$out/empty"
code=0
"$exe" stability "$out/empty" > "$out/refused.log" 2>&1 || code=$?
[ "$code" -eq 2 ] || { echo "exit $code, expected 2"; exit 1; }
grep -q "empty: no config.toml (not a finished run folder)" "$out/refused.log" || { cat "$out/refused.log"; exit 1; }
echo "stability certified twice, refused once"
