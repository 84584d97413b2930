#!/bin/sh
# Short cases of the extremes matrix (tools/studies/extremes runs the whole of it) at level 3 with
# lbfgs. Each line names what the case must do: "converge" (exit 0, stop reason gradient), or
# "stop REASON" (exit 3 with that stop reason and its residual ‖∇U‖∞ above gtol in the
# summary). Every case: no NaN/inf in its summary, final state inside 98 % of
# every limit. kb = 4.8 ends on the DIAD |θ| kink and converges by the corner continuation
# (docs/model.md §6); ks = 60000 and v = 0.45 need more than their 5000 evaluations (the full
# matrix gives 20 000 and they converge).
set -eu
exe="$1"; scene="$2"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
i=0
while IFS=: read -r expect sets; do
  [ -n "$expect" ] || continue
  i=$((i + 1))
  args=""
  for kv in $sets; do args="$args --set $kv"; done
  rc=0
  "$exe" run "$scene" --set mesh.level=3 --set solver.max_evaluations=5000 $args --out "$out/$i" --quiet --no-plot || rc=$?
  /usr/bin/python3 - "$out/$i/summary.json" "$sets" "$rc" "$expect" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
case, rc, expect = sys.argv[2], int(sys.argv[3]), sys.argv[4].split()
def walk(o, path=""):
    if isinstance(o, dict):
        for k, v in o.items(): walk(v, f"{path}.{k}")
    elif isinstance(o, list):
        for v in o: walk(v, path)
    elif isinstance(o, float) and not math.isfinite(o):
        sys.exit(f"case '{case}': non-finite {path}")
walk(s)
if s["worst_limit"]["fraction"] >= 0.98:
    sys.exit(f"case '{case}': final state at {s['worst_limit']} of a limit")
if expect == ["converge"]:
    if rc != 0 or not s["converged"] or s["stop_reason"] != "gradient":
        sys.exit(f"case '{case}': must converge, got exit {rc} ({s['stop_reason']}: {s['message']})")
else:
    reason = expect[1]
    if rc != 3 or s["converged"] or s["stop_reason"] != reason:
        sys.exit(f"case '{case}': must stop with {reason} (exit 3), got exit {rc} ({s['stop_reason']})")
    r = s["residuals"]
    if not r["gradient_inf_norm"] > r["gtol"]:
        sys.exit(f"case '{case}': not converged, yet its residual {r['gradient_inf_norm']} is not above gtol")
print(f"{case}: exit {rc} ({s['stop_reason']}), as required")
PY
done <<CASES
converge:moduli.kb=9600
converge:moduli.kb=4.8
stop max_evaluations:moduli.ks=60000
converge:moduli.ka=120
converge:moduli.kad=180000
converge:moduli.kad_prime=0.0018
converge:model.n=1
converge:model.n=4
converge:limits.alpha_L=0.9
converge:limits.beta_L=0.45
converge:terms.spring=off
stop max_evaluations:targets.V0=70.11
converge:targets.V0=152.69 targets.dA0=0.17 targets.dA0_prime=0.17
converge:model.form=classic moduli.kb=9600
CASES
echo "extremes-short: $i cases ended as required"
