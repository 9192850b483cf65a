#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The seed tables (configs/benchmarks/seed_tables.yaml) in growing rounds into one output
# directory, so that a batch stopped at any point (SIGINT/SIGTERM; see docs/BENCHMARKS.md,
# "Seed tables") has the most useful runs: every round resumes the previous one and adds
# runs 0..N-1 of the experiments it names (the seeds of run i do not depend on N). Rounds
# already done take a second each, so the script can be restarted.
# Usage: scripts/bench_seed_tables.sh DEXPLAN OUT_DIR [JOBS]
set -euo pipefail
dexplan=$1
out=$2
jobs=${3:-1}
config=$(dirname "$0")/../configs/benchmarks/seed_tables.yaml
round() {  # round RUNS EXPERIMENT...
  local runs=$1
  shift
  local only=()
  for e in "$@"; do only+=(--only "$e"); done
  echo "== round: --runs $runs ${only[*]} ($(date -u +%H:%M:%S) UTC)" >&2
  "$dexplan" bench "$config" --out "$out" --jobs "$jobs" --runs "$runs" --resume "${only[@]}"
}
round 50 sphere.dmp box.dmp
round 10 sphere.classic box.classic
round 10 pencil.dmp
round 200 sphere.dmp box.dmp
for runs in 20 30 40 50 75 100 150 200; do
  round "$runs" sphere.classic box.classic pencil.dmp
done
