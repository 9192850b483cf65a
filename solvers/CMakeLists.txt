# SPDX-License-Identifier: BSD-3-Clause
# Numerical engines: finger IK, GS_n sample projection (Ipopt), the force-closure LP,
# CHOLMOD-based geodesics. Depends only on core.
dexplan_add_library(solvers
  SOURCES
    solver_status.cc
  PUBLIC_DEPS dexplan::core
  PRIVATE_DEPS PkgConfig::IPOPT dexplan_cholmod)
