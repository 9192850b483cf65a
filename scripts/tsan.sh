#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds the planning tests with ThreadSanitizer (clang 14, every report fatal) and runs the
# tests that plan with threads (DmpPlannerOptions::threads, planning/sample_pool.h): the
# sample pool's own tests, the planner's with two and three threads, and the plan
# validator's with two and three (PlanValidationOptions::threads). docs/errors.md,
# "Sanitizers".
#
#   scripts/tsan.sh [GTEST FILTER]        default: 'SamplePool*:ThreadedValidation*'
#
# Environment: BUILD_DIR (default build-tsan), JOBS (default 2), CC/CXX (default clang-14,
# clang++-14), DEXPLAN_TEST_TIME_SCALE (default 8, as scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build-tsan}
jobs=${JOBS:-2}
filter=${1:-SamplePool*:ThreadedValidation*}
# Only the planning test binary (the threads live in the planner) at -O1 -g1, as the ASan
# build; no benchmarks and no Python module.
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDEXPLAN_WERROR=ON \
  -DCMAKE_C_COMPILER="${CC:-clang-14}" -DCMAKE_CXX_COMPILER="${CXX:-clang++-14}" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DDEXPLAN_SANITIZE=thread -DDEXPLAN_BUILD_BENCHMARKS=OFF -DDEXPLAN_PYTHON=OFF >/dev/null
cmake --build "$build" -j"$jobs" --target dexplan_planning_tests
# Ipopt, MUMPS, FCL and the other Debian libraries are not instrumented: TSan sees the
# accesses dexplan's code makes and the synchronisation of every mutex and thread.
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:abort_on_error=1:second_deadlock_stack=1}
export DEXPLAN_TEST_TIME_SCALE=${DEXPLAN_TEST_TIME_SCALE:-8}
"$build/tests/dexplan_planning_tests" --gtest_brief=1 --gtest_filter="$filter"
echo "tsan.sh: passed ($filter)"
