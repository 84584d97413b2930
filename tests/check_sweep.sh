#!/bin/sh
# `rbcshape sweep` on a 4-case study (a discocyte, then three continuations from it, at level 3
# by Verlet so that each case takes a second or two): killed with SIGKILL while its second case
# runs, then run again. The finished case must be skipped (its summary untouched), the case that
# was running must resume from its checkpoint (the sweep's death sends it SIGTERM), and
# results.csv must end with one complete row per case, every one converged and certified a minimum.
set -eu
exe="$1"; scene="$2"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cat > "$out/study.toml" <<TOML
name = "sweep_test"
scene = "$scene"
jobs = 1
plot = false
start_from = "D"
[set]
"mesh.level" = 3
"solver.method" = "verlet"
"solver.gtol" = 3e-3
"solver.checkpoint_every" = 500
"solver.stability" = "on"    # off in sweeps unless asked: asked here, so results.csv has lambda_min
[[case]]
name = "D"
[grid]
"targets.dA0" = [0.15, 0.17, 0.19]
TOML
"$exe" sweep "$out/study.toml" --out "$out/s" > "$out/first.log" 2>&1 &
pid=$!
# Events, not delays: the kill waits for the second case's first checkpoint (so it is mid-run),
# and the rerun waits for that case's interrupted summary (written when SIGTERM reaches it).
second="$out/s/cases/000_dA0=0.15"
wait_for() {  # FILE [PATTERN]: polls up to 60 s
  i=0
  until [ -f "$1" ] && { [ -z "${2:-}" ] || grep -q "$2" "$1"; }; do
    sleep 0.1; i=$((i + 1)); [ $i -lt 600 ] || { echo "never appeared: $1 ${2:-}"; cat "$out/first.log"; exit 1; }
  done
}
wait_for "$second/checkpoint.bin"
kill -KILL "$pid"
wait "$pid" 2>/dev/null || true
wait_for "$second/summary.json" '"interrupted"'
sum_before=$(md5sum "$out/s/cases/D/summary.json")
"$exe" sweep "$out/study.toml" --out "$out/s" > "$out/second.log" 2>&1 || { cat "$out/second.log"; exit 1; }
cat "$out/second.log"
[ "$sum_before" = "$(md5sum "$out/s/cases/D/summary.json")" ] || { echo "case D was run again"; exit 1; }
grep -q "1 already finished" "$out/second.log" || { echo "the rerun did not skip case D"; exit 1; }
grep -q ": resumed" "$out/second.log" || { echo "no case resumed from its checkpoint"; exit 1; }
/usr/bin/python3 - "$out/s/results.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#")))
assert [r["case"] for r in rows] == ["D", "000_dA0=0.15", "001_dA0=0.17", "002_dA0=0.19"], [r["case"] for r in rows]
for r in rows:
    assert r["status"] == "converged", (r["case"], r["status"], r["note"])
    empty = [k for k, v in r.items() if k not in ("start_from", "note", "targets.dA0") and v in ("", "NA")]
    assert not empty, (r["case"], empty)
    assert r["class"] == "discocyte", (r["case"], r["class"])
    assert r["is_minimum"] == "true" and float(r["lambda_min"]) > 0, (r["case"], r["lambda_min"], r["is_minimum"])
assert all(r["start_from"] == "D" for r in rows[1:])
# Continuation: ΔA follows the target from the same discocyte.
da = [float(r["delta_a"]) for r in rows[1:]]
assert da[0] < da[1] < da[2], da
print("sweep resumed: 4 complete rows")
PY
