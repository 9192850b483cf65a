#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# CTest bench_interrupt_resume: SIGINT stops a batch (exit code 1, the finished runs kept in
# runs.csv, the running one not recorded) and --resume completes it: 8 runs, each once.
# Usage: bench_interrupt_resume_test.sh DEXPLAN SOURCE_DIR WORK_DIR
set -euo pipefail
dexplan=$1
src=$2
work=$3
bench=$src/tests/bench/data/tiny_sphere.yaml
rm -rf "$work"
mkdir -p "$work"
fail() { echo "bench_interrupt_resume: FAILED: $*"; exit 1; }

"$dexplan" bench "$bench" --out "$work/out" --runs 8 > "$work/first.txt" 2>&1 &
pid=$!
sleep 2
kill -INT "$pid" 2> /dev/null || true
set +e
wait "$pid"
code=$?
set -e
before=$(($(wc -l < "$work/out/runs.csv") - 1))
if [[ $code -eq 1 ]]; then
  grep -q "interrupted" "$work/first.txt" || fail "no 'interrupted' message: $(cat "$work/first.txt")"
  [[ $before -lt 8 ]] || fail "interrupted, but all 8 runs recorded"
elif [[ $code -eq 0 ]]; then
  echo "note: the batch finished before the signal"
else
  fail "exit code $code after SIGINT (expected 1)"
fi
"$dexplan" bench "$bench" --out "$work/out" --runs 8 --resume > "$work/second.txt" 2>&1 ||
  fail "resume: $(cat "$work/second.txt")"
grep -q "$((8 - before)) runs to do ($before already" "$work/second.txt" ||
  fail "resume did not skip the $before recorded runs: $(head -3 "$work/second.txt")"
runs=$(awk -F, 'NR > 1 {print $4}' "$work/out/runs.csv" | sort -n | tr '\n' ' ')
[[ $runs == "0 1 2 3 4 5 6 7 " ]] || fail "runs after resume: $runs"
echo "bench_interrupt_resume: passed ($before runs before the signal)"
