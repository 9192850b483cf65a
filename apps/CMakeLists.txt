# SPDX-License-Identifier: BSD-3-Clause
# The dexplan command-line tool. The CLI logic is a library so tests can run it in-process.
dexplan_add_library(cli
  SOURCES
    bench_command.cc
    cli.cc
    signals.cc
    inspect_command.cc
    plan_command.cc
    quality_command.cc
    validate_command.cc
    view_command.cc
  PUBLIC_DEPS dexplan::bench
  PRIVATE_DEPS dexplan::viewer CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)

add_executable(dexplan main.cc)
target_link_libraries(dexplan PRIVATE dexplan::cli dexplan_compile_options)
set_target_properties(dexplan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
