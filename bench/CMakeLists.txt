# SPDX-License-Identifier: BSD-3-Clause
# Batch experiments from YAML: run lists, seeds, sharding, reports.
dexplan_add_library(bench
  SOURCES
    run_list.cc
  PUBLIC_DEPS dexplan::planning
  PRIVATE_DEPS fmt::fmt)

if(DEXPLAN_BUILD_BENCHMARKS)
  add_executable(dexplan_micro_benchmarks micro/kinematics_benchmark.cc)
  target_link_libraries(dexplan_micro_benchmarks PRIVATE dexplan::core benchmark::benchmark
                                                         dexplan_compile_options)
  target_compile_definitions(dexplan_micro_benchmarks PRIVATE
    DEXPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
