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
# ForceClosureLp must round exactly as DenseLpSolver: no fused multiply-add, also in its
# AVX-512 clone (GCC's avx512f target implies FMA, and contracts a * b + c by default).
set_source_files_properties(force_closure_lp.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
