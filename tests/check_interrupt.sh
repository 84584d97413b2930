#!/bin/sh
# SIGINT during a long run (sent when the progress rows reach step 2000): exit code 4, and a
# complete summary.json marked interrupted.
set -eu
exe="$1"; scene="$2"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
here=$(dirname "$0")
rc=0
"$here/interrupt_after.py" 2000 "$exe" run "$scene" --solver verlet --out "$out/run" --verbose --no-plot || rc=$?
[ "$rc" -eq 4 ] || { echo "expected exit code 4 after SIGINT, got $rc"; exit 1; }
/usr/bin/python3 - "$out/run" <<'PY'
import json, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "summary.json")))
assert s["stop_reason"] == "interrupted" and s["converged"] is False, s["stop_reason"]
assert s["evaluations"] > 0 and s["measures"]["area"] > 0
for f in ("final.ply", "final.vtp", "history.csv", "config.toml"):
    assert os.path.getsize(os.path.join(d, f)) > 0, f
assert not [f for f in os.listdir(d) if ".tmp." in f], os.listdir(d)
print(f"interrupted cleanly after {s['evaluations']} evaluations")
PY
