#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# CTest bench_smoke: configs/benchmarks/smoke.yaml through `dexplan bench`, then checks that
# every output exists and is well formed (not that the runs succeed in their 3 s): runs.csv
# has the header and one row per run, summary.md one table per problem, the OMPL logs turn
# into ompl_benchmark_statistics' SQLite database with one row per run, the plots are SVG,
# --resume has nothing left to do and a second batch into the same directory is refused.
# Usage: bench_smoke_test.sh DEXPLAN SOURCE_DIR WORK_DIR
set -euo pipefail
dexplan=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
out=$work/out
fail() { echo "bench_smoke: FAILED: $*"; exit 1; }

"$dexplan" bench "$src/configs/benchmarks/smoke.yaml" --out "$out" --jobs 2

header=$(head -1 "$out/runs.csv")
[[ $header == experiment,problem,planner,run,seed,status,time_s,nodes,edges,components,regrasps,regrasps_before_min,ik_solves,fc_tests,collision_checks,path_length,* ]] ||
  fail "runs.csv header: $header"
rows=$(($(wc -l < "$out/runs.csv") - 1))
[[ $rows -eq 10 ]] || fail "runs.csv has $rows rows, expected 10 (5 experiments x 2 runs)"
# Every row: a known status other than crash, a non-negative time, a passed re-check when
# solved, and sorted by experiment, run.
awk -F, 'NR > 1 {
  if ($6 !~ /^(solved|timeout|invalid_start|invalid_goal|graph_limit|interrupted|failure|crash)$/) {
    print "bad status " $6; exit 1 }
  if ($7 + 0 < 0 || $7 == "") { print "bad time " $7; exit 1 }
  if ($6 == "crash") { print "run " $1 " " $4 " crashed"; exit 1 }
  # Column 17, valid: every solved plan re-checked by ValidatePlan and passed.
  if (($6 == "solved") != ($17 == "true") || ($6 != "solved" && $17 != "")) {
    print "run " $1 " " $4 ": status " $6 ", valid \"" $17 "\""; exit 1 }
  key = sprintf("%s %09d", $1, $4); if (key <= prev) { print "not sorted at " key; exit 1 }
  prev = key }' "$out/runs.csv" || fail "runs.csv rows"
for t in "## Problem: sphere" "## Problem: box" "## Problem: pencil" "resolution time (s)" \
         "generated nodes" "| solved |"; do
  grep -q -F "$t" "$out/summary.md" || fail "summary.md lacks '$t'"
done
logs=("$out"/ompl/*.log)
[[ ${#logs[@]} -eq 5 ]] || fail "expected 5 OMPL logs, got ${#logs[@]}"
ompl_benchmark_statistics "${logs[@]}" -d "$work/bench.db" > "$work/ompl_stats.txt" 2>&1 ||
  fail "ompl_benchmark_statistics: $(tail -3 "$work/ompl_stats.txt")"
python3 - "$work/bench.db" <<'PY' || fail "SQLite database"
import sqlite3, sys
c = sqlite3.connect(sys.argv[1])
runs = c.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
experiments = c.execute("SELECT COUNT(*) FROM experiments").fetchone()[0]
per = c.execute("SELECT e.name, COUNT(*) FROM runs r JOIN experiments e "
                "ON r.experimentid = e.id GROUP BY e.name").fetchall()
assert runs == 10, runs
assert experiments == 5, experiments
assert all(n == 2 for _, n in per), per
bad = c.execute("SELECT COUNT(*) FROM runs WHERE time IS NULL OR solved IS NULL").fetchone()[0]
assert bad == 0, bad
PY
if command -v gnuplot > /dev/null; then
  for svg in "$out"/plots/*_times.svg; do
    [[ -e $svg ]] || continue
    grep -q "<svg" "$svg" || fail "$svg is not SVG"
  done
fi
[[ -e $out/plots/sphere_times.gp || $(awk -F, '$3 == "sphere" && $6 == "solved"' "$out/runs.csv") == "" ]] ||
  fail "no plot script for the sphere although a sphere run solved"

# --resume: nothing left to do, the same rows.
"$dexplan" bench "$src/configs/benchmarks/smoke.yaml" --out "$out" --resume 2> "$work/resume.txt"
grep -q "0 runs to do" "$work/resume.txt" || fail "resume: $(cat "$work/resume.txt")"
[[ $(($(wc -l < "$out/runs.csv") - 1)) -eq 10 ]] || fail "resume changed the row count"
# Without --resume, a directory that holds runs is refused with exit code 2.
set +e
"$dexplan" bench "$src/configs/benchmarks/smoke.yaml" --out "$out" > /dev/null 2> "$work/again.txt"
code=$?
set -e
[[ $code -eq 2 ]] || fail "second batch into the same --out: exit code $code, expected 2"
grep -q -- "--resume" "$work/again.txt" || fail "message: $(cat "$work/again.txt")"
echo "bench_smoke: passed"
