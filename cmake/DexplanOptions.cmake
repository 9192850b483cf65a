# SPDX-License-Identifier: BSD-3-Clause
# Compiler flags shared by every dexplan target, applied through dexplan_set_target_options().

add_library(dexplan_compile_options INTERFACE)
target_compile_options(dexplan_compile_options INTERFACE -Wall -Wextra -Wpedantic)
if(DEXPLAN_WERROR)
  target_compile_options(dexplan_compile_options INTERFACE -Werror)
endif()
# DEXPLAN_SANITIZE: a comma-separated list for -fsanitize= (ON = address,undefined). Every
# finding is fatal (-fno-sanitize-recover), so undefined behaviour fails a test.
# scripts/sanitize.sh builds and tests this way; docs/errors.md says what is instrumented.
if(DEXPLAN_SANITIZE)
  if(DEXPLAN_SANITIZE MATCHES "^(ON|on|On|TRUE|true|YES|yes|1)$")
    set(DEXPLAN_SANITIZERS "address,undefined")
  else()
    set(DEXPLAN_SANITIZERS "${DEXPLAN_SANITIZE}")
  endif()
  message(STATUS "dexplan: sanitizers ${DEXPLAN_SANITIZERS}")
  target_compile_options(dexplan_compile_options INTERFACE
    -fsanitize=${DEXPLAN_SANITIZERS} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(dexplan_compile_options INTERFACE -fsanitize=${DEXPLAN_SANITIZERS})
endif()
# DEXPLAN_FUZZ: every library gets libFuzzer's coverage instrumentation; fuzz/ links the
# fuzzers with -fsanitize=fuzzer.
if(DEXPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DEXPLAN_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  target_compile_options(dexplan_compile_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
set(DEXPLAN_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/dexplan)
set(DEXPLAN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/dexplan)
install(TARGETS dexplan_compile_options EXPORT dexplanTargets)

# Adds a dexplan library from one folder: target dexplan_<name>, alias dexplan::<name>, the
# same name once installed (find_package(dexplan) then dexplan::<name>). Its headers install
# to include/dexplan/<folder>/, so `#include "core/problem.h"` works in both trees.
function(dexplan_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(dexplan_${name} ${ARG_SOURCES})
  add_library(dexplan::${name} ALIAS dexplan_${name})
  set_target_properties(dexplan_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(dexplan_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${DEXPLAN_INSTALL_INCLUDEDIR}>)
  target_link_libraries(dexplan_${name}
    PUBLIC ${ARG_PUBLIC_DEPS}
    PRIVATE dexplan_compile_options ${ARG_PRIVATE_DEPS})
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  install(TARGETS dexplan_${name} EXPORT dexplanTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${DEXPLAN_INSTALL_INCLUDEDIR}/${folder}
          FILES_MATCHING PATTERN "*.h" PATTERN "micro" EXCLUDE PATTERN "python" EXCLUDE)
endfunction()
