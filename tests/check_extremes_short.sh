#!/bin/sh
# Short cases of the extremes matrix (tools/studies/extremes runs the whole of it): stiff and soft
# moduli, n = 1 and 4, hard shapes, at level 3 with lbfgs. Each must end converged (exit 0) or
# report why not (exit 3), with no NaN/inf in its summary and its final state inside 98 % of
# every limit.
set -eu
exe="$1"; scene="$2"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
i=0
for sets in "moduli.kb=9600" "moduli.kb=4.8" "moduli.ks=60000" "moduli.ka=120" "moduli.kad=180000" \
            "moduli.kad_prime=0.0018" "model.n=1" "model.n=4" "limits.alpha_L=0.9" "limits.beta_L=0.45" \
            "terms.spring=off" "targets.V0=70.11" "targets.V0=152.69 targets.dA0=0.17 targets.dA0_prime=0.17" \
            "model.form=classic moduli.kb=9600"; do
  i=$((i + 1))
  args=""
  for kv in $sets; do args="$args --set $kv"; done
  rc=0
  "$exe" run "$scene" --set mesh.level=3 --set solver.max_evaluations=5000 $args --out "$out/$i" --quiet --no-plot || rc=$?
  [ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || { echo "case '$sets': exit code $rc"; exit 1; }
  /usr/bin/python3 - "$out/$i/summary.json" "$sets" "$rc" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
def walk(o, path=""):
    if isinstance(o, dict):
        for k, v in o.items(): walk(v, f"{path}.{k}")
    elif isinstance(o, list):
        for v in o: walk(v, path)
    elif isinstance(o, float) and not math.isfinite(o):
        sys.exit(f"case '{sys.argv[2]}': non-finite {path}")
walk(s)
assert s["worst_limit"]["fraction"] < 0.98, (sys.argv[2], s["worst_limit"])
assert (sys.argv[3] == "0") == s["converged"], (sys.argv[2], s["stop_reason"])
assert s["converged"] or s["message"] or s["stop_reason"], sys.argv[2]
PY
  echo "$sets: exit $rc"
done
echo "extremes-short: $i cases ended cleanly"
