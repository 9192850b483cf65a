#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# valgrind memcheck on a short planning run: no memory errors and no definite leaks, else
# exit code 1. docs/errors.md, "Sanitizers".
#
#   scripts/memcheck.sh [DEXPLAN] [PLAN ARGS...]
#
# DEXPLAN defaults to build/dexplan (a Release build); the plan arguments default to the
# sphere with seed 1. valgrind's log goes to ${DEXPLAN%/*}/memcheck.log.
set -euo pipefail
cd "$(dirname "$0")/.."
dexplan=${1:-build/dexplan}
shift || true
args=("$@")
(( ${#args[@]} )) || args=(plan configs/problems/sphere_reorientation.yaml --seed 1 --time-limit 600 --quiet)
log="$(dirname "$dexplan")/memcheck.log"
code=0
# --errors-for-leak-kinds=definite: reachable blocks at exit (Ipopt's, OMPL's and glibc's
# static state) are not leaks; a definitely lost block is.
valgrind --tool=memcheck --error-exitcode=99 --leak-check=full --show-leak-kinds=definite \
  --errors-for-leak-kinds=definite --track-origins=yes --num-callers=30 \
  --suppressions=cmake/valgrind.supp --log-file="$log" "$dexplan" "${args[@]}" || code=$?
grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost" "$log" || true
if (( code == 99 )); then
  echo "memcheck.sh: valgrind found errors or definite leaks (see $log)" >&2
  exit 1
elif (( code != 0 )); then
  echo "memcheck.sh: dexplan exited with code $code under valgrind (see $log)" >&2
  exit 1
fi
echo "memcheck.sh: passed"
