# SPDX-License-Identifier: BSD-3-Clause
# The Python package `dexplan` (docs/python.md): the compiled module dexplan._core (pybind11)
# and the package files, laid out in the build tree as an importable package:
#   PYTHONPATH=build/python python3 -c "import dexplan"
# `cmake --install` puts the package in Debian's site directory for the install prefix
# (DEXPLAN_PYTHON_INSTALL_DIR, by default lib/python3.X/dist-packages: /usr/local/... is on
# Debian's python3 path).
set(DEXPLAN_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/dexplan)
set(DEXPLAN_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the Python package, relative to the prefix")

pybind11_add_module(dexplan_python MODULE NO_EXTRAS
  module.cc
  conversions.cc
  bind_problem.cc
  bind_planning.cc
  bind_quality.cc)
# NO_EXTRAS: no link-time optimisation (a serial LTO link of the whole library stack, for
# nothing the planner measures) and no stripping.
target_include_directories(dexplan_python PRIVATE ${PROJECT_SOURCE_DIR}
                                                  ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(dexplan_python PRIVATE dexplan::planning dexplan::plan_validator
                      dexplan::viewer dexplan::grasp fmt::fmt yaml-cpp dexplan_compile_options)
set_target_properties(dexplan_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${DEXPLAN_PYTHON_PACKAGE_DIR})

# The pure-Python files next to the module, copied at build time so edits reach the build.
set(dexplan_python_files __init__.py __init__.pyi py.typed)
set(dexplan_python_outputs "")
foreach(file IN LISTS dexplan_python_files)
  add_custom_command(
    OUTPUT ${DEXPLAN_PYTHON_PACKAGE_DIR}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/dexplan/${file}
            ${DEXPLAN_PYTHON_PACKAGE_DIR}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dexplan/${file})
  list(APPEND dexplan_python_outputs ${DEXPLAN_PYTHON_PACKAGE_DIR}/${file})
endforeach()
add_custom_target(dexplan_python_files ALL DEPENDS ${dexplan_python_outputs})
add_dependencies(dexplan_python dexplan_python_files)

install(TARGETS dexplan_python LIBRARY DESTINATION ${DEXPLAN_PYTHON_INSTALL_DIR}/dexplan)
install(FILES ${dexplan_python_outputs} DESTINATION ${DEXPLAN_PYTHON_INSTALL_DIR}/dexplan)
