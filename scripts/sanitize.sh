#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds dexplan with AddressSanitizer + UndefinedBehaviorSanitizer (clang 14, every finding
# fatal) and runs the whole test suite in that build.
#
#   scripts/sanitize.sh [CTEST ARGS...]        e.g. scripts/sanitize.sh -R errors
#
# Environment: BUILD_DIR (default build-asan), JOBS (default 2), CC/CXX (default clang-14,
# clang++-14), DEXPLAN_TEST_TIME_SCALE (default 8: the factor on the tests' time limits,
# see below); TEST_BINARIES (e.g.
# "dexplan_core_tests dexplan_solvers_tests"): build and run only these test executables
# instead of the whole suite (.ci/run runs the whole suite). docs/errors.md, "Sanitizers".
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build-asan}
jobs=${JOBS:-2}
# No Google Benchmark micro-benchmarks (bench/micro): no test runs them, and their sanitizer
# build is CI time for nothing. clang 14 at -O1 -g1 (line tables, enough for the reports'
# stack traces): the sanitized build with g++ 12 at -O2 -g takes about three times as long
# (docs/errors.md, "CI time"). CC/CXX choose another compiler. No Python module either: an
# instrumented extension loaded into Debian's uninstrumented python3 needs the ASan runtime
# preloaded into the interpreter; the Release suite runs its tests (docs/python.md).
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDEXPLAN_WERROR=ON \
  -DCMAKE_C_COMPILER="${CC:-clang-14}" -DCMAKE_CXX_COMPILER="${CXX:-clang++-14}" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DDEXPLAN_SANITIZE=address,undefined -DDEXPLAN_BUILD_BENCHMARKS=OFF -DDEXPLAN_PYTHON=OFF >/dev/null
if [[ -n ${TEST_BINARIES:-} ]]; then
  read -r -a binaries <<<"$TEST_BINARIES"
  cmake --build "$build" -j"$jobs" --target "${binaries[@]}"
else
  cmake --build "$build" -j"$jobs"
fi
# Ipopt, MUMPS, OMPL, FCL, assimp and the other Debian libraries are not instrumented: ASan
# still checks every access dexplan makes; cmake/lsan.supp lists the leak reports that come
# from inside those libraries (each with the reason).
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/cmake/lsan.supp:print_suppressions=0}
# The planner runs several times slower under the sanitizers: the tests scale the time
# limits of the queries they expect to solve, and the slack of their time bounds, by this
# factor (tests/test_utils.h, TimeScale(); docs/errors.md, "Sanitizers").
export DEXPLAN_TEST_TIME_SCALE=${DEXPLAN_TEST_TIME_SCALE:-8}
if [[ -n ${TEST_BINARIES:-} ]]; then
  for b in "${binaries[@]}"; do
    echo "sanitize.sh: $b"
    "$build/tests/$b" --gtest_brief=1
  done
else
  ctest --test-dir "$build" -j"$jobs" --output-on-failure "$@"
fi
