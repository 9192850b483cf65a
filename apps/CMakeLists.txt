# SPDX-License-Identifier: BSD-3-Clause
# The dexplan command-line tool. The CLI logic is a library so tests can run it in-process.
dexplan_add_library(cli
  SOURCES
    bench_command.cc
    cli.cc
    generate_command.cc
    signals.cc
    inspect_command.cc
    plan_command.cc
    quality_command.cc
    validate_command.cc
    view_command.cc
  PUBLIC_DEPS dexplan::bench
  PRIVATE_DEPS dexplan::viewer CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
# g++ 12 with -fsanitize=address warns maybe-uninitialized inside libstdc++'s <regex>
# (std::function in std::__detail::_State), a false positive of its instrumented code, which
# stopped the sanitizer build under DEXPLAN_WERROR (docs/errors.md, "Sanitizers").
if(DEXPLAN_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(bench_command.cc PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

add_executable(dexplan main.cc)
target_link_libraries(dexplan PRIVATE dexplan::cli dexplan_compile_options)
set_target_properties(dexplan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
