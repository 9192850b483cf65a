# SPDX-License-Identifier: BSD-3-Clause
# The plan viewer: per-frame poses from the hand's forward kinematics, eps_L1 along the plan,
# and one self-contained HTML page with three.js and the viewer's web files (viewer/web/)
# embedded into the library at build time.
set(DEXPLAN_THREE_DIR ${PROJECT_SOURCE_DIR}/third_party/web/node_modules/three)
set(dexplan_web_files
  three.core.js=${DEXPLAN_THREE_DIR}/build/three.core.js
  three.module.js=${DEXPLAN_THREE_DIR}/build/three.module.js
  OrbitControls.js=${DEXPLAN_THREE_DIR}/examples/jsm/controls/OrbitControls.js
  viewer.html=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.html
  viewer.css=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.css
  viewer.js=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.js)
set(dexplan_web_paths "")
foreach(entry IN LISTS dexplan_web_files)
  string(REGEX REPLACE "^[^=]*=" "" path "${entry}")
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR
      "The plan viewer needs ${path}, which is missing. three.js comes from npm: run "
      "scripts/setup.sh (or scripts/setup_web.sh) to install it into third_party/web/node_modules.")
  endif()
  list(APPEND dexplan_web_paths "${path}")
endforeach()
string(REPLACE ";" "|" dexplan_web_inputs "${dexplan_web_files}")
set(dexplan_web_cc ${PROJECT_BINARY_DIR}/generated/viewer/web_assets.cc)
add_custom_command(
  OUTPUT ${dexplan_web_cc}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${dexplan_web_cc} "-DINPUTS=${dexplan_web_inputs}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  DEPENDS ${dexplan_web_paths} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  COMMENT "Embedding three.js and the viewer's web files"
  VERBATIM)

dexplan_add_library(viewer
  SOURCES
    plan_viewer.cc
    ${dexplan_web_cc}
  PUBLIC_DEPS dexplan::planning
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json)
