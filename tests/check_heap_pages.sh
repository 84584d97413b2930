#!/bin/sh
# A run that starts itself again for its threads (cli/main.cpp) asks the C library for huge pages
# under its heap (util/heap_pages.h), and leaves a GLIBC_TUNABLES that names the tunable alone.
# Measured by the page faults of the level-4 discocyte: with the default, 1400-1600 on the
# benchmark machine; with the user's glibc.malloc.hugetlb=0, ~2640 (both start twice).
set -eu
exe="$1"; scene="$2"
if grep -q '\[never\]' /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null; then
  echo "heap pages not available here (transparent_hugepage: never)"
  exit 0
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
/usr/bin/python3 - "$exe" "$scene" "$out" <<'PY'
import os, resource, subprocess, sys
exe, scene, out = sys.argv[1:]
def faults(name, **extra):
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GLIBC_TUNABLES")}
    env.update(OMP_NUM_THREADS="2", **extra)
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_minflt
    subprocess.run([exe, "run", scene, "--set", "mesh.level=4", "--set", 'solver.stability="off"', "--no-plot",
                    "--quiet", "--out", f"{out}/{name}"], env=env, check=True)
    return resource.getrusage(resource.RUSAGE_CHILDREN).ru_minflt - before
default, declined = faults("default"), faults("declined", GLIBC_TUNABLES="glibc.malloc.hugetlb=0")
assert default < 0.8 * declined, f"huge pages not taken: {default} against {declined} page faults"
print(f"heap pages asked for: {default} against {declined} page faults")
PY
