#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs every Debian 12 package dexplan needs to build, test and benchmark. Idempotent:
# run it as often as you like. Needs root (or sudo).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # core
  libeigen3-dev libyaml-cpp-dev libfmt-dev libassimp-dev liburdfdom-dev
  # solvers: Ipopt (with MUMPS), SuiteSparse (CHOLMOD)
  coinor-libipopt-dev libsuitesparse-dev
  # grasp: qhull (reentrant) for wrench-space hulls
  libqhull-dev
  # planning: FCL, OMPL and the Boost -dev packages OMPL's CMake config needs
  libfcl-dev libompl-dev libboost-serialization-dev libboost-filesystem-dev
  libboost-system-dev
  # apps
  libcli11-dev nlohmann-json3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # benchmark-only peer: KDL's IK solvers, measured beside dexplan's
  liborocos-kdl-dev
  # dexplan bench: OMPL's ompl_benchmark_statistics (log -> SQLite), GNU parallel for
  # sharded runs, gnuplot for the time-distribution plots
  ompl-demos parallel gnuplot-nox
  # reliability: clang with libFuzzer and the sanitizer runtimes, valgrind memcheck
  clang libclang-rt-14-dev valgrind
  # viewer tests: headless Chromium
  chromium
  # the Python module (python/, docs/python.md): headers, pybind11, numpy, pytest for its
  # tests; scipy for its benchmark's linprog peer (bench/python)
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-scipy
)

if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "setup.sh: needs root or sudo to install packages" >&2
  exit 1
fi

bash "$(dirname "${BASH_SOURCE[0]}")/setup_web.sh"  # npm: three.js (viewer), playwright-core (its test)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup.sh: all ${#packages[@]} packages are installed"
  exit 0
fi

echo "setup.sh: installing ${#missing[@]} packages: ${missing[*]}"
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends \
  "${missing[@]}"
echo "setup.sh: done"
