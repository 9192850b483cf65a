# SPDX-License-Identifier: BSD-3-Clause
# Validity checks, local paths, the manipulation graph and the planners.
dexplan_add_library(planning
  SOURCES
    collision.cc
    dmp_planner.cc
    configuration.cc
    finger_motion.cc
    local_paths.cc
    manipulation_graph.cc
    plan.cc
    plan_validator.cc
    planner_options.cc
    planner_options_io.cc
    validity.cc
    planner_status.cc
  PUBLIC_DEPS dexplan::grasp
  PRIVATE_DEPS fcl dexplan_ompl nlohmann_json::nlohmann_json)
