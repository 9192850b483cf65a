# SPDX-License-Identifier: BSD-3-Clause
# Fuzz targets (docs/errors.md, "Fuzzing"). Each <name>_fuzzer.cc defines
# LLVMFuzzerTestOneInput for one loader.
#  - DEXPLAN_FUZZ=ON (clang only; scripts/fuzz.sh configures build-fuzz): <name>_fuzzer,
#    libFuzzer executables, with the sanitizers of DEXPLAN_SANITIZE.
#  - With the tests: <name>_replay, the same code with fuzz/replay_main.cc, and a CTest
#    fuzz_replay_<name> that runs every seed input and every kept crash input
#    (fuzz/seed_dirs.txt, fuzz/regressions/<name>/) through it.
# fuzz/seed_dirs.txt: `TARGET DIR...` per line.
set(DEXPLAN_FUZZ_TARGETS "")
file(STRINGS seed_dirs.txt seed_lines REGEX "^[a-z]")
foreach(line ${seed_lines})
  string(REPLACE " " ";" words "${line}")
  list(POP_FRONT words name)
  list(APPEND DEXPLAN_FUZZ_TARGETS ${name})
  set(dexplan_fuzz_seeds_${name} "")
  foreach(dir ${words} fuzz/regressions/${name})
    if(EXISTS ${PROJECT_SOURCE_DIR}/${dir})
      list(APPEND dexplan_fuzz_seeds_${name} ${PROJECT_SOURCE_DIR}/${dir})
    endif()
  endforeach()
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS seed_dirs.txt)
set(dexplan_fuzz_deps_problem dexplan::core)
set(dexplan_fuzz_deps_hand dexplan::core)
set(dexplan_fuzz_deps_plan dexplan::plan)
set(dexplan_fuzz_deps_quality dexplan::grasp)
set(dexplan_fuzz_deps_mesh dexplan::core)

foreach(name ${DEXPLAN_FUZZ_TARGETS})
  if(DEXPLAN_FUZZ)
    add_executable(${name}_fuzzer ${name}_fuzzer.cc)
    target_link_libraries(${name}_fuzzer PRIVATE ${dexplan_fuzz_deps_${name}}
                                                 dexplan_compile_options)
    target_compile_definitions(${name}_fuzzer PRIVATE DEXPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  endif()
  if(DEXPLAN_BUILD_TESTS AND NOT DEXPLAN_FUZZ)
    add_executable(${name}_replay ${name}_fuzzer.cc replay_main.cc)
    target_link_libraries(${name}_replay PRIVATE ${dexplan_fuzz_deps_${name}}
                                                 dexplan_compile_options)
    target_compile_definitions(${name}_replay PRIVATE DEXPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME fuzz_replay_${name} COMMAND ${name}_replay ${dexplan_fuzz_seeds_${name}})
    set_tests_properties(fuzz_replay_${name} PROPERTIES
                         PASS_REGULAR_EXPRESSION "replay: [0-9]+ inputs ran" TIMEOUT 300)
  endif()
endforeach()
