#!/bin/sh
# An SDE stage config, cold as shipped (at its own level: E IV at level 5, ~80 s): it must
# converge (exit 0), end in its intended class by the classifier, and not cross itself. The
# classes were judged by eye on these states (configs/sde/README.md); the test keeps the configs
# and the model from drifting apart.
# Usage: check_sde_stage.sh RBCSHAPE CONFIG "CLASS"   e.g. … configs/sde/E4.toml "E IV"
set -eu
exe="$1"; scene="$2"; want="$3"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$exe" run "$scene" --quiet --no-plot --set solver.stability=off --out "$out/run"
/usr/bin/python3 - "$out/run/summary.json" "$want" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["shape"]["subclass"] == sys.argv[2], f"expected class {sys.argv[2]}, got {s['shape']['subclass']}"
assert s["converged"], s["stop_reason"]
assert s["self_intersections"] == 0, s["self_intersections"]
assert s["worst_limit"]["fraction"] < 0.98, s["worst_limit"]
PY
echo "stage $want: converged, classified $want, no crossing face pair"
