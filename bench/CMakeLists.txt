# SPDX-License-Identifier: BSD-3-Clause
# Batch experiments from YAML: run lists, seeds, sharding, reports.
dexplan_add_library(bench
  SOURCES
    run_list.cc
  PUBLIC_DEPS dexplan::planning
  PRIVATE_DEPS fmt::fmt)
