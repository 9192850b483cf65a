# SPDX-License-Identifier: BSD-3-Clause
# Compiler flags shared by every dexplan target, applied through dexplan_set_target_options().

add_library(dexplan_compile_options INTERFACE)
target_compile_options(dexplan_compile_options INTERFACE -Wall -Wextra -Wpedantic)
if(DEXPLAN_WERROR)
  target_compile_options(dexplan_compile_options INTERFACE -Werror)
endif()
if(DEXPLAN_SANITIZE)
  target_compile_options(dexplan_compile_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(dexplan_compile_options INTERFACE -fsanitize=address,undefined)
endif()

# Adds a dexplan library from one folder: target dexplan_<name>, alias dexplan::<name>.
function(dexplan_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(dexplan_${name} ${ARG_SOURCES})
  add_library(dexplan::${name} ALIAS dexplan_${name})
  target_include_directories(dexplan_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
  target_link_libraries(dexplan_${name}
    PUBLIC ${ARG_PUBLIC_DEPS}
    PRIVATE dexplan_compile_options ${ARG_PRIVATE_DEPS})
endfunction()
