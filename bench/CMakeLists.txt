# SPDX-License-Identifier: BSD-3-Clause
# Batch experiments from YAML: run lists, seeds, sharding, reports.
dexplan_add_library(bench
  SOURCES
    bench_config.cc
    bench_report.cc
    bench_runner.cc
    problem_generator.cc
    run_list.cc
    run_record.cc
  PUBLIC_DEPS dexplan::planning dexplan::plan_validator
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json Qhull::qhull_r)

if(DEXPLAN_BUILD_BENCHMARKS)
  # One binary for every inner-loop benchmark; KDL is a benchmark-only peer for the IK.
  add_executable(dexplan_micro
    micro/geodesic_benchmark.cc
    micro/grasp_benchmark.cc
    micro/ik_benchmark.cc
    micro/kinematics_benchmark.cc
    micro/planning_benchmark.cc)
  target_link_libraries(dexplan_micro PRIVATE dexplan::planning dexplan::plan_validator
                                              benchmark::benchmark
                                              ${orocos_kdl_LIBRARIES} dexplan_compile_options)
  target_include_directories(dexplan_micro SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_compile_definitions(dexplan_micro PRIVATE
    DEXPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
