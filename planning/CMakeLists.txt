# SPDX-License-Identifier: BSD-3-Clause
# The plan type, the independent plan validator, and the planners with their validity
# checks, local paths and manipulation graph. The validator links only core, grasp and the
# plan type, never the planners: its independence is enforced by the build.
dexplan_add_library(plan
  SOURCES
    configuration.cc
    plan.cc
    planner_status.cc
  PUBLIC_DEPS dexplan::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

dexplan_add_library(plan_validator
  SOURCES
    plan_validator.cc
    validator_geometry.cc
  PUBLIC_DEPS dexplan::grasp dexplan::plan)

dexplan_add_library(planning
  SOURCES
    collision.cc
    dmp_planner.cc
    edge_decomposer.cc
    finger_motion.cc
    local_paths.cc
    manipulation_graph.cc
    motion_sequences.cc
    node_sampler.cc
    plan_postprocess.cc
    planner.cc
    sample_pool.cc
    planner_options.cc
    planner_options_io.cc
    problem_checks.cc
    roadmap.cc
    validity.cc
  PUBLIC_DEPS dexplan::grasp dexplan::plan dexplan::plan_validator
  PRIVATE_DEPS fcl dexplan_ompl nlohmann_json::nlohmann_json
    Threads::Threads)
