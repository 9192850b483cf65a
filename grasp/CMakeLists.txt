# SPDX-License-Identifier: BSD-3-Clause
# Contact models, grasp wrench matrix, force closure, quality measures.
dexplan_add_library(grasp
  SOURCES
    contact_model.cc
    force_closure.cc
    force_closure_lp.cc
    grasp_io.cc
    quality.cc
    wrench.cc
  PUBLIC_DEPS dexplan::solvers
  PRIVATE_DEPS fmt::fmt Qhull::qhull_r nlohmann_json::nlohmann_json)
