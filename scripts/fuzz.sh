#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds the libFuzzer targets (fuzz/) with clang-14 under AddressSanitizer +
# UndefinedBehaviorSanitizer and runs each for SECONDS (default 60).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]      (targets: fuzz/seed_dirs.txt; default all)
#
# Environment: BUILD_DIR (default build-fuzz), FUZZ_JOBS (parallel targets, default 1).
# Each target's corpus grows in BUILD_DIR/corpus/TARGET (seeded from fuzz/seed_dirs.txt and
# fuzz/regressions/TARGET); a crash input lands in BUILD_DIR/artifacts/TARGET/ — fix the
# bug, then keep the input in fuzz/regressions/TARGET/ (replayed by the CTest
# fuzz_replay_TARGET). Prints one line per target (seconds, executions, corpus size,
# result) and exits 1 if any target found a crash. docs/errors.md, "Fuzzing".
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
build=${BUILD_DIR:-build-fuzz}
jobs=${FUZZ_JOBS:-1}
if ! [[ $seconds =~ ^[0-9]+$ ]] || (( seconds < 1 )); then
  echo "fuzz.sh: SECONDS must be a positive integer, got '$seconds'" >&2
  exit 2
fi

mapfile -t all_targets < <(grep -E '^[a-z]' fuzz/seed_dirs.txt | cut -d' ' -f1)
targets=("$@")
(( ${#targets[@]} )) || targets=("${all_targets[@]}")

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DDEXPLAN_FUZZ=ON -DDEXPLAN_SANITIZE=address,undefined \
  -DDEXPLAN_BUILD_TESTS=OFF -DDEXPLAN_BUILD_BENCHMARKS=OFF -DDEXPLAN_PYTHON=OFF >/dev/null
cmake --build "$build" -j2 --target "${targets[@]/%/_fuzzer}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Leaks inside uninstrumented libraries, each with its reason: cmake/lsan.supp.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/cmake/lsan.supp:print_suppressions=0}

run_one() {
  local name=$1 seconds=$2 build=$3
  local corpus="$build/corpus/$name" artifacts="$build/artifacts/$name" log="$build/fuzz_$name.log"
  mkdir -p "$corpus" "$artifacts"
  local seeds=()
  for dir in $(grep -E "^$name " fuzz/seed_dirs.txt | cut -d' ' -f2-) "fuzz/regressions/$name"; do
    [[ -d $dir ]] && seeds+=("$dir")
  done
  local code=0
  "$build/fuzz/${name}_fuzzer" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=4096 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/" \
    "$corpus" "${seeds[@]}" >"$log" 2>&1 || code=$?
  local execs units
  execs=$(grep -m1 'stat::number_of_executed_units' "$log" | awk '{print $2}')
  units=$(ls "$corpus" | wc -l)
  local result=ok
  (( code == 0 )) || result="CRASH (exit $code, see $log and $artifacts/)"
  printf '%-8s %5s s  %10s executions  %6s corpus files  %s\n' "$name" "$seconds" \
    "${execs:-?}" "$units" "$result"
  (( code == 0 ))
}
export -f run_one

status=0
if (( jobs > 1 )); then
  printf '%s\n' "${targets[@]}" | parallel --will-cite -j "$jobs" --keep-order \
    run_one {} "$seconds" "$build" || status=1
else
  for name in "${targets[@]}"; do run_one "$name" "$seconds" "$build" || status=1; done
fi
exit $status
