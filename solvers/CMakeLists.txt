# SPDX-License-Identifier: BSD-3-Clause
# Numerical engines: finger IK, GS_n sample projection (Ipopt), the force-closure LP,
# CHOLMOD-based geodesics. Depends only on core.
dexplan_add_library(solvers
  SOURCES
    allocator_tuning.cc
    dense_lp.cc
    finger_ik.cc
    gs_projection.cc
    gs_projection_options.cc
    heat_geodesic.cc
    heat_geodesic_path.cc
    ipopt_finger_ik.cc
    ipopt_nlp.cc
    solver_status.cc
    surface_path.cc
  PUBLIC_DEPS dexplan::core
  PRIVATE_DEPS PkgConfig::IPOPT dexplan_cholmod)
