#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# CTest bench_shard_merge: a tiny benchmark (tests/bench/data/tiny_sphere.yaml) once whole
# and once as two shards run through GNU parallel, then `dexplan bench merge`: the merged
# runs.csv must have the same rows as the whole run in every deterministic column (all but
# the times, memory, host and start time), and the merge's reports must exist.
# Usage: bench_shard_merge_test.sh DEXPLAN SOURCE_DIR WORK_DIR
set -euo pipefail
dexplan=$1
src=$2
work=$3
bench=$src/tests/bench/data/tiny_sphere.yaml
rm -rf "$work"
mkdir -p "$work"
fail() { echo "bench_shard_merge: FAILED: $*"; exit 1; }

"$dexplan" bench "$bench" --out "$work/whole" --jobs 1
parallel --halt now,fail=1 -j2 "$dexplan" bench "$bench" --out "$work/shard{}" --shard {}/2 \
  ::: 1 2
"$dexplan" bench merge "$work/shard1" "$work/shard2" --out "$work/merged"

for d in shard1 shard2; do
  [[ $(($(wc -l < "$work/$d/runs.csv") - 1)) -eq 2 ]] || fail "$d has not 2 of the 4 runs"
done
! grep -q ',crash,' "$work/whole/runs.csv" || fail "a run crashed: $(grep ',crash,' "$work/whole/runs.csv")"
# experiment..status, nodes..samples with valid (not time_s, time_graph_s, time_search_s,
# max_rss_mb, host, start_time).
deterministic() { cut -d, -f1-6,8-19,22-23 "$1"; }
deterministic "$work/whole/runs.csv" > "$work/whole.cols"
deterministic "$work/merged/runs.csv" > "$work/merged.cols"
[[ $(wc -l < "$work/whole.cols") -eq 5 ]] || fail "the whole run has not 4 rows"
diff "$work/whole.cols" "$work/merged.cols" > "$work/diff.txt" ||
  fail "merged rows differ from the whole run: $(cat "$work/diff.txt")"
for f in summary.md ompl/sphere.dmp.log plots/sphere_times.dat; do
  [[ -s $work/merged/$f ]] || fail "merge did not write $f"
done
# A run in two inputs is refused (bad input, exit code 2).
set +e
"$dexplan" bench merge "$work/shard1" "$work/shard1" --out "$work/twice" 2> "$work/twice.txt"
code=$?
set -e
[[ $code -eq 2 ]] || fail "merging a shard with itself: exit code $code, expected 2"
echo "bench_shard_merge: passed"
