// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/hand_model.h"
#include "core/object_model.h"

namespace dexplan {

/// One contact of a grasp: finger `finger` touches the object at `point` (object frame).
struct Contact {
  int finger = -1;
  SurfacePoint point;  ///< on the surface (the closest surface point to what was given)
  /// Distance (m) from the point the user gave to the surface; 0 for radial contacts.
  double distance_to_surface = 0.0;
};

/// A grasp: the contacts of the grasping fingers, sorted by finger index, one per finger.
struct Grasp {
  std::vector<Contact> contacts;

  /// The contact of `finger`, or nullptr if that finger is free.
  const Contact* Find(int finger) const;
  /// Indices of the grasping fingers, ascending.
  std::vector<int> Fingers() const;
};

/// A manipulation query: hand, object, and start and goal (object pose, grasp).
struct Problem {
  std::string name;
  std::filesystem::path source;  ///< the YAML file it came from
  HandModel hand;
  ObjectModel object;
  Eigen::Isometry3d X_WO_start = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WO_goal = Eigen::Isometry3d::Identity();
  Grasp start_grasp;
  Grasp goal_grasp;
  /// Largest accepted distance (m) from a given contact point to the surface.
  double contact_tolerance = 5e-4;
};

/// Default `contact_tolerance` (m).
inline constexpr double kDefaultContactTolerance = 5e-4;

/// Loads a problem YAML file (format: docs/problem-format.md). Throws InputError whose
/// message names the file, the line and the key for unknown or missing keys, wrong types,
/// non-finite numbers, unknown finger names, contacts farther than `contact_tolerance` from
/// the surface, and bad hands or meshes.
Problem LoadProblem(const std::filesystem::path& file);

}  // namespace dexplan
