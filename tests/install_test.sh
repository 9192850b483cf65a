#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the build tree into a temporary prefix, builds examples/consumer against it with
# find_package(dexplan), runs its kinematics and planner examples, and imports the installed
# Python package (when built); prints
# "install_test: passed" last. Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/include/dexplan/core/problem.h"
test -f "$work/prefix/include/dexplan/core/version.h"
test -f "$work/prefix/lib/cmake/dexplan/dexplanConfig.cmake"
cmake -S "$src/examples/consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/build" -j2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
kinematics=$("$work/build/kinematics_example" "$src/configs/problems/sphere_reorientation.yaml")
echo "$kinematics"
grep -q "radial point along" <<< "$kinematics"
# The planner through the installed package: plan the sphere (fixed seed), validate, write.
"$work/build/plan_example" "$src/configs/problems/sphere_reorientation.yaml" 1 \
  "$work/plan.json" || { echo "plan_example exited with code $?, expected 0"; exit 1; }
test -s "$work/plan.json"
# The Python package, when the build has it: imported from the installed site directory
# alone (no build tree on the path), it loads a problem and reads the plan written above.
if [ -d "$build/python/dexplan" ]; then
  site=$(echo "$work"/prefix/lib/python3*/dist-packages)
  test -f "$site/dexplan/__init__.pyi"
  (cd "$work" && PYTHONPATH="$site" /usr/bin/python3 -c "
import sys, dexplan
assert dexplan.__file__.startswith('$site'), dexplan.__file__
problem = dexplan.load_problem(sys.argv[1])
plan = dexplan.load_plan(sys.argv[2], problem)
print('installed python package:', plan)
assert dexplan.validate_plan(problem, plan).passed
" "$src/configs/problems/sphere_reorientation.yaml" "$work/plan.json")
fi
echo "install_test: passed"
