# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.22)
project(dexplan VERSION 0.1.0 LANGUAGES C CXX)

option(DEXPLAN_WERROR "Treat compiler warnings as errors (CI turns this on)." OFF)
set(DEXPLAN_SANITIZE "" CACHE STRING
  "Sanitizers for every target, e.g. address,undefined (ON means address,undefined; docs/errors.md).")
option(DEXPLAN_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang; docs/errors.md)." OFF)
option(DEXPLAN_BUILD_TESTS "Build the GoogleTest suite." ON)
option(DEXPLAN_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks." ON)
option(DEXPLAN_PYTHON
  "Build the Python module dexplan when Python 3 and pybind11 are found (docs/python.md)." ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(cmake/DexplanOptions.cmake)
include(cmake/DexplanDependencies.cmake)
include(cmake/DexplanPython.cmake)

configure_file(core/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h @ONLY)

add_subdirectory(core)
add_subdirectory(solvers)
add_subdirectory(grasp)
add_subdirectory(planning)
add_subdirectory(bench)
add_subdirectory(viewer)
add_subdirectory(apps)
add_subdirectory(examples)
if(DEXPLAN_BUILD_PYTHON)
  add_subdirectory(python)
endif()

install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h
        DESTINATION ${DEXPLAN_INSTALL_INCLUDEDIR}/core)
install(TARGETS dexplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT dexplanTargets NAMESPACE dexplan:: DESTINATION ${DEXPLAN_INSTALL_CMAKEDIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/dexplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dexplanConfig.cmake INSTALL_DESTINATION ${DEXPLAN_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dexplanConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dexplanConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/dexplanConfigVersion.cmake
        DESTINATION ${DEXPLAN_INSTALL_CMAKEDIR})

if(DEXPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The libFuzzer targets (DEXPLAN_FUZZ) and, with the tests, their corpus replays.
if(DEXPLAN_BUILD_TESTS OR DEXPLAN_FUZZ)
  add_subdirectory(fuzz)
endif()
