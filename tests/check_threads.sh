#!/bin/sh
# The thread choice a run records in summary.json (util/threads.h): OMP_NUM_THREADS decides when
# set, else SLURM_CPUS_PER_TASK, else the cores minus the other runnable tasks, never below one
# and never above the cores this process may use; OpenMP waits passively unless the user says.
set -eu
exe="$1"; scene="$2"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() { "$exe" run "$scene" --set mesh.level=2 --set solver.stability=\"off\" --no-plot --quiet --out "$out/$1"; }
OMP_NUM_THREADS=1 run omp
env -u OMP_NUM_THREADS SLURM_CPUS_PER_TASK=3 "$exe" run "$scene" --set mesh.level=2 --set solver.stability=\"off\" \
  --no-plot --quiet --out "$out/slurm"
env -u OMP_NUM_THREADS -u SLURM_CPUS_PER_TASK "$exe" run "$scene" --set mesh.level=2 --set solver.stability=\"off\" \
  --no-plot --quiet --out "$out/load"
/usr/bin/python3 - "$out" "$(nproc)" <<'PY'
import json, sys
t = {k: json.load(open(f"{sys.argv[1]}/{k}/summary.json"))["threads"] for k in ("omp", "slurm", "load")}
cores = int(sys.argv[2])
assert t["omp"] == {"count": 1, "reason": "OMP_NUM_THREADS"}, t["omp"]
assert t["slurm"] == {"count": 3, "reason": "SLURM_CPUS_PER_TASK"}, t["slurm"]
assert 1 <= t["load"]["count"] <= cores and t["load"]["reason"].startswith(f"{cores} cores, "), t["load"]
print("threads:", t["load"])
PY
# OpenMP waits passively unless told otherwise. libgomp reports its settings at start; the last
# report is the running process's (a run with threads and no policy starts itself again). Its
# OMP_WAIT_POLICY line reads 'PASSIVE' for an unset policy too, so the spin count is checked:
# 0 when passive, 300000 when unset, 30000000000 when active.
spin() {
  env "$@" OMP_NUM_THREADS=2 OMP_DISPLAY_ENV=verbose "$exe" --version 2>&1 |
    sed -n "s/.*GOMP_SPINCOUNT = '\([0-9]*\)'.*/\1/p" | tail -n 1
}
[ "$(spin -u OMP_WAIT_POLICY)" = 0 ] || { echo "default wait policy is not passive: spin $(spin -u OMP_WAIT_POLICY)"; exit 1; }
[ "$(spin OMP_WAIT_POLICY=active)" = 30000000000 ] || { echo "OMP_WAIT_POLICY=active not honoured"; exit 1; }
echo "thread choices recorded"
