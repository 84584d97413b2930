#!/bin/sh
# A sweep split across machines gives the serial sweep's results: a 12-case study (level-3
# discocytes, each a second or less) run whole, then as 3 concurrent shards, then as 12 --index
# tasks, each split gathered by --collect into a results.csv equal to the serial one. --collect
# exits 4 while a case is missing and 3 when one failed. A task killed (SIGKILL) mid-case and re-submitted repeats
# nothing it had finished and resumes the interrupted case from its checkpoint.
set -eu
exe="$1"; scene="$2"; here=$(dirname "$0")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cat > "$out/study.toml" <<TOML
name = "split_test"
scene = "$scene"
plot = false
[set]
"mesh.level" = 3
[grid]
"targets.dA0" = [0.15, 0.16, 0.17, 0.19]
"moduli.kb" = [40.0, 50.0, 60.0]
TOML
[ "$("$exe" sweep "$out/study.toml" --list 2>/dev/null | wc -l)" -eq 12 ] || { echo "--list: not 12 lines"; exit 1; }
"$exe" sweep "$out/study.toml" --out "$out/serial" --quiet
for k in 0 1 2; do "$exe" sweep "$out/study.toml" --out "$out/shards" --shard $k/3 --quiet & done
wait
"$exe" sweep "$out/study.toml" --out "$out/shards" --collect --quiet
"$here/compare_results.py" "$out/serial/results.csv" "$out/shards/results.csv"
# Twelve array tasks, one case each; before the last one runs, --collect must say a case is missing.
for i in 0 1 2 3 4 5 6 7 8 9 10; do "$exe" sweep "$out/study.toml" --out "$out/array" --index $i --quiet; done
rc=0
"$exe" sweep "$out/study.toml" --out "$out/array" --collect > "$out/collect.log" 2>&1 || rc=$?
[ "$rc" -eq 4 ] || { echo "--collect with a missing case: expected exit 4, got $rc"; cat "$out/collect.log"; exit 1; }
grep -q "011_kb=60.0_dA0=0.19: missing: not run yet" "$out/collect.log" || { cat "$out/collect.log"; exit 1; }
grep -q ",missing," "$out/array/results.csv" || { echo "results.csv does not mark the missing case"; exit 1; }
"$exe" sweep "$out/study.toml" --out "$out/array" --index 11 --quiet
"$exe" sweep "$out/study.toml" --out "$out/array" --collect --quiet
"$here/compare_results.py" "$out/serial/results.csv" "$out/array/results.csv"

# The killed task: two Verlet cases (seconds each, checkpoints every 500 steps) in one task.
cat > "$out/slow.toml" <<TOML
name = "slow"
scene = "$scene"
plot = false
[set]
"mesh.level" = 3
"solver.method" = "verlet"
"solver.gtol" = 3e-3
"solver.checkpoint_every" = 500
[grid]
"targets.dA0" = [0.15, 0.17]
TOML
"$exe" sweep "$out/slow.toml" --out "$out/slow" --index 0 --per-task 2 > "$out/first.log" 2>&1 &
pid=$!
second="$out/slow/cases/001_dA0=0.17"
i=0
until [ -f "$second/checkpoint.bin" ]; do
  sleep 0.1; i=$((i + 1)); [ $i -lt 600 ] || { echo "no checkpoint of the second case"; cat "$out/first.log"; exit 1; }
done
kill -KILL "$pid"
wait "$pid" 2>/dev/null || true
i=0
until grep -q '"interrupted"' "$second/summary.json" 2>/dev/null; do
  sleep 0.1; i=$((i + 1)); [ $i -lt 600 ] || { echo "the killed case never wrote its summary"; exit 1; }
done
first_sum=$(md5sum "$out/slow/cases/000_dA0=0.15/summary.json")
"$exe" sweep "$out/slow.toml" --out "$out/slow" --index 0 --per-task 2 > "$out/second.log" 2>&1 || { cat "$out/second.log"; exit 1; }
[ "$first_sum" = "$(md5sum "$out/slow/cases/000_dA0=0.15/summary.json")" ] || { echo "the finished case ran again"; exit 1; }
grep -q "1 already finished" "$out/second.log" || { cat "$out/second.log"; exit 1; }
grep -q "001_dA0=0.17: converged.*: resumed" "$out/second.log" || { cat "$out/second.log"; exit 1; }
"$exe" sweep "$out/slow.toml" --out "$out/slow" --collect --quiet
# A case whose process fails (a start outside a spring's barrier: `run` exits 2) is collected as
# failed, with the run's own message, and --collect exits 3.
cat > "$out/bad.toml" <<TOML
scene = "$scene"
plot = false
[set]
"mesh.level" = 3
"model.references" = "uniform"
"model.element_sizes" = "given"
"model.l0" = 0.1
[[case]]
name = "outside"
TOML
rc=0
"$exe" sweep "$out/bad.toml" --out "$out/bad" --index 0 --quiet || rc=$?
[ "$rc" -eq 3 ] || { echo "a failed task: expected exit 3, got $rc"; exit 1; }
rc=0
"$exe" sweep "$out/bad.toml" --out "$out/bad" --collect > "$out/bad.log" 2>&1 || rc=$?
[ "$rc" -eq 3 ] || { echo "--collect of a failed case: expected exit 3, got $rc"; cat "$out/bad.log"; exit 1; }
grep -q "outside: failed: .*the start mesh is outside the limits of term 'spring'" "$out/bad.log" || { cat "$out/bad.log"; exit 1; }
grep -q "^outside,,failed,NA,2," "$out/bad/results.csv" || { echo "results.csv: no failed row"; cat "$out/bad/results.csv"; exit 1; }
echo "split sweeps: shards and array tasks equal the serial sweep; the killed task resumed"
