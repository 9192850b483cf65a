# SPDX-License-Identifier: BSD-3-Clause
# Every dependency is a Debian 12 package installed by scripts/setup.sh.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)            # target: Threads::Threads (the planner's sample threads)
find_package(yaml-cpp REQUIRED)           # target: yaml-cpp (0.7)
find_package(fmt REQUIRED)                # target: fmt::fmt
find_package(fcl REQUIRED)                # target: fcl (use the target: fcl.pc forces -std=c++11)
find_package(assimp REQUIRED)             # target: assimp::assimp
find_package(urdfdom REQUIRED)            # variables: urdfdom_INCLUDE_DIRS, urdfdom_LIBRARIES
find_package(CLI11 REQUIRED)              # target: CLI11::CLI11
find_package(nlohmann_json 3 REQUIRED)    # target: nlohmann_json::nlohmann_json
# OMPL's config needs the Boost serialization/filesystem/system -dev packages; ompl.pc forces
# -std=c++14, so use the CMake variables instead of pkg-config.
find_package(ompl REQUIRED)               # variables: OMPL_INCLUDE_DIRS, OMPL_LIBRARIES

find_package(Qhull REQUIRED)             # target: Qhull::qhull_r (reentrant qhull)

find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)   # Ipopt 3.11 ships only ipopt.pc

find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(dexplan_cholmod INTERFACE)
target_include_directories(dexplan_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(dexplan_cholmod INTERFACE ${CHOLMOD_LIBRARY})

add_library(dexplan_urdfdom INTERFACE)
target_include_directories(dexplan_urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(dexplan_urdfdom INTERFACE ${urdfdom_LIBRARIES})

add_library(dexplan_ompl INTERFACE)
target_include_directories(dexplan_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(dexplan_ompl INTERFACE ${OMPL_LIBRARIES})

# The static libraries' private dependencies are link dependencies of their users: export
# the wrappers too (cmake/dexplanConfig.cmake.in finds the rest).
install(TARGETS dexplan_cholmod dexplan_urdfdom dexplan_ompl EXPORT dexplanTargets)

if(DEXPLAN_BUILD_TESTS)
  find_package(GTest REQUIRED)            # targets: GTest::gtest, GTest::gtest_main
endif()
if(DEXPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)        # target: benchmark::benchmark
  # KDL's IK solvers are the benchmarks' peer for dexplan's finger IK (benchmark-only).
  find_package(orocos_kdl REQUIRED)       # variables: orocos_kdl_INCLUDE_DIRS, _LIBRARIES
endif()
