# SPDX-License-Identifier: BSD-3-Clause
dexplan_add_library(core
  SOURCES
    checks.cc
    config_node.cc
    errors.cc
    hand_loader.cc
    hand_model.cc
    mesh_generators.cc
    mesh_io.cc
    object_model.cc
    option_table.cc
    problem.cc
    random.cc
    se3.cc
    triangle_bvh.cc
  PUBLIC_DEPS Eigen3::Eigen yaml-cpp
  PRIVATE_DEPS fmt::fmt assimp::assimp dexplan_urdfdom)
