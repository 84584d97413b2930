#!/bin/sh
# Nothing lost: a run interrupted by SIGINT (verlet) or stopped by its evaluation budget (lbfgs)
# continues with `run --resume DIR` and ends where the uninterrupted run ends. Verlet's checkpoint
# is its whole state, so the energy must agree to 1e-12 relative. L-BFGS restarts its curvature
# memory, so it lands on the same equilibrium, not on the same bits: among the nearly degenerate
# minima energy and observables agree to 5e-3 (measured at level 3: energy
# 1.6e-3, ΔA′ 1.9e-3 apart).
set -eu
exe="$1"; scene="$2"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# gtol 3e-5: ~12 000 steps; the SIGINT is sent when the progress rows reach step 5000.
V="--solver verlet --set mesh.level=3 --set solver.gtol=3e-5 --set solver.checkpoint_every=2000"
"$exe" run "$scene" $V --out "$out/whole" --quiet --no-plot
rc=0
"$(dirname "$0")/interrupt_after.py" 5000 "$exe" run "$scene" $V --out "$out/cut" --verbose --no-plot || rc=$?
[ "$rc" -eq 4 ] || { echo "expected exit code 4 after SIGINT, got $rc"; exit 1; }
"$exe" run --resume "$out/cut" --quiet --no-plot
L="--set mesh.level=3"
"$exe" run "$scene" $L --out "$out/lbfgs_whole" --quiet --no-plot
rc=0
"$exe" run "$scene" $L --set solver.max_evaluations=40 --out "$out/lbfgs_cut" --quiet --no-plot || rc=$?
[ "$rc" -eq 3 ] || { echo "expected exit code 3 (not converged) at the budget, got $rc"; exit 1; }
"$exe" run --resume "$out/lbfgs_cut" --set solver.max_evaluations=100000 --quiet --no-plot
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
d = sys.argv[1]
s = {k: json.load(open(os.path.join(d, k, "summary.json"))) for k in ("whole", "cut", "lbfgs_whole", "lbfgs_cut")}
for k, v in s.items():
    assert v["converged"], (k, v["stop_reason"])
rel = abs(s["cut"]["energy"]["total"] / s["whole"]["energy"]["total"] - 1)
assert rel <= 1e-12, f"verlet resumed energy differs by {rel:.2e}"
assert s["cut"]["iterations"] == s["whole"]["iterations"], (s["cut"]["iterations"], s["whole"]["iterations"])
rel_l = abs(s["lbfgs_cut"]["energy"]["total"] / s["lbfgs_whole"]["energy"]["total"] - 1)
assert rel_l <= 5e-3, f"lbfgs resumed energy differs by {rel_l:.2e}"
for k in ("area", "volume", "delta_a", "delta_a_prime", "diameter"):
    r = abs(s["lbfgs_cut"]["measures"][k] / s["lbfgs_whole"]["measures"][k] - 1)
    assert r <= 5e-3, f"lbfgs resumed {k} differs by {r:.2e}"
rows = [l for l in open(os.path.join(d, "cut", "history.csv")) if l[0].isdigit()]
assert int(rows[-1].split(",")[0]) == s["cut"]["iterations"], "history.csv does not run to the end"
print(f"resumed: verlet energy equal to {rel:.1e} after {s['cut']['iterations']} steps; lbfgs to {rel_l:.1e}")
PY
