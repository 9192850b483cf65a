# SPDX-License-Identifier: BSD-3-Clause
# The Python module (python/, docs/python.md): built when DEXPLAN_PYTHON is on (the default)
# and Debian's Python 3 headers and pybind11 are found; sets DEXPLAN_BUILD_PYTHON.
#
# The interpreter is Debian's /usr/bin/python3 unless Python3_EXECUTABLE says otherwise: the
# module is tested with Debian's numpy and pytest (scripts/setup.sh installs them), which
# another python3 earlier on PATH (pyenv, a venv) need not have.
set(DEXPLAN_BUILD_PYTHON OFF)
if(DEXPLAN_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.10 CONFIG)     # Debian: pybind11-dev
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(DEXPLAN_BUILD_PYTHON ON)
    message(STATUS "dexplan: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), "
                   "pybind11 ${pybind11_VERSION}")
    # The module is a shared object that links the static libraries: they must be
    # position-independent. -fno-semantic-interposition lets the compiler inline calls to
    # the libraries' own global functions as it does without -fPIC (nothing interposes on
    # them: the module exports only its init function).
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    target_compile_options(dexplan_compile_options INTERFACE -fno-semantic-interposition)
  else()
    message(STATUS "dexplan: Python 3 headers or pybind11 not found, the Python module is not "
                   "built (scripts/setup.sh installs python3-dev and pybind11-dev)")
  endif()
endif()
