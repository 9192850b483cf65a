#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Plans one problem for seeds 1..N, one run at a time, validates every plan, and prints a
# summary line (the D2 acceptance figures in docs/BENCHMARKS.md).
# Usage: scripts/acceptance.sh DEXPLAN PROBLEM.yaml RUNS TIME_LIMIT OUT_DIR
# Each run's output, plan and validation report stay in OUT_DIR (seed.log, seed.json,
# seed.val); OUT_DIR/runs.tsv has one row per run: seed, status, time_s, nodes, regrasps,
# validation (passed / failed / -).
# Batch benchmarks (several planners and tasks, limits per run, tables, OMPL logs, plots)
# are `dexplan bench` (docs/bench-format.md); this script stays for plan validation per seed.
set -euo pipefail
dexplan=$1
problem=$2
runs=$3
limit=$4
out=$5
mkdir -p "$out"
printf 'seed\tstatus\ttime_s\tnodes\tregrasps\tvalidation\n' > "$out/runs.tsv"
for seed in $(seq 1 "$runs"); do
  rm -f "$out/$seed.json"
  "$dexplan" plan "$problem" --seed "$seed" --time-limit "$limit" --quiet \
    --out "$out/$seed.json" > "$out/$seed.log" 2>&1 || true
  status=$(awk '$1 == "status" {print $2}' "$out/$seed.log")
  time_s=$(awk '$1 == "time" {print $2}' "$out/$seed.log")
  nodes=$(awk '$1 == "graph" {print $2}' "$out/$seed.log")
  regrasps=$(awk '$1 == "plan" {print $4}' "$out/$seed.log")
  validation=-
  if [[ -f "$out/$seed.json" ]]; then
    if "$dexplan" validate "$out/$seed.json" --problem "$problem" > "$out/$seed.val" 2>&1; then
      validation=passed
    else
      validation=failed
    fi
  fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$seed" "${status:-crash}" "${time_s:--}" \
    "${nodes:--}" "${regrasps:--}" "$validation" >> "$out/runs.tsv"
  echo "seed $seed: ${status:-crash} ${time_s:--} s, validation $validation" >&2
done
# Summary: success rate; min/mean/max time over all runs (a failed run counts with its
# time, i.e. about the limit); nodes and regrasps over the solved runs.
awk -F'\t' -v name="$(basename "$problem" .yaml)" 'NR > 1 {
  n++; t = $3 + 0; sum += t; if (n == 1 || t < tmin) tmin = t; if (t > tmax) tmax = t
  if ($2 == "solved") {
    s++; nd = $4 + 0; rg = $5 + 0; nsum += nd; rsum += rg
    if (s == 1 || nd < nmin) nmin = nd; if (nd > nmax) nmax = nd
    if (s == 1 || rg < rmin) rmin = rg; if (rg > rmax) rmax = rg
  }
  if ($6 == "passed") v++
} END {
  printf "%s: solved %d/%d (%.0f %%), time min/mean/max %.2f / %.2f / %.2f s", name, s, n, 100 * s / n, tmin, sum / n, tmax
  if (s > 0) printf ", nodes %d / %.0f / %d, regrasps %d / %.1f / %d", nmin, nsum / s, nmax, rmin, rsum / s, rmax
  printf ", plans passing validation %d/%d\n", v, s
}' "$out/runs.tsv"
