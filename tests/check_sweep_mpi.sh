#!/bin/sh
# `mpirun -n 3 rbcshape sweep --mpi` (rank 0 hands out chains to two workers) gives the serial
# sweep's results.csv, on a 6-case study with one continuation chain of three.
set -eu
exe="$1"; scene="$2"; mpirun="$3"; here=$(dirname "$0")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cat > "$out/study.toml" <<TOML
name = "mpi_test"
scene = "$scene"
plot = false
[set]
"mesh.level" = 3
[[case]]
name = "D"
[[case]]
name = "D1"
start_from = "D"
set = { "targets.dA0" = 0.16 }
[[case]]
name = "D2"
start_from = "D1"
set = { "targets.dA0" = 0.17 }
[grid]
"moduli.kb" = [40.0, 50.0, 60.0]
TOML
"$exe" sweep "$out/study.toml" --out "$out/serial" --quiet
"$mpirun" --allow-run-as-root --oversubscribe -n 3 "$exe" sweep "$out/study.toml" --out "$out/mpi" --mpi > "$out/mpi.log" 2>&1 ||
  { cat "$out/mpi.log"; exit 1; }
grep -q "4 chains to run on 2 worker ranks" "$out/mpi.log" || { cat "$out/mpi.log"; exit 1; }
"$here/compare_results.py" "$out/serial/results.csv" "$out/mpi/results.csv"
