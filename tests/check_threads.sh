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
# OpenMP waits passively unless told otherwise (libgomp's own report of its settings).
env -u OMP_WAIT_POLICY OMP_DISPLAY_ENV=true "$exe" --version 2>&1 | grep -q "OMP_WAIT_POLICY = 'PASSIVE'" ||
  { echo "default wait policy is not passive"; exit 1; }
OMP_WAIT_POLICY=active OMP_DISPLAY_ENV=true "$exe" --version 2>&1 | grep -q "OMP_WAIT_POLICY = 'ACTIVE'" ||
  { echo "OMP_WAIT_POLICY=active not honoured"; exit 1; }
echo "thread choices recorded"
