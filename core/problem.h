// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <optional>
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

/// Where the goal's object pose may end (problem files' `goal.region`). With every field at
/// its default the goal pose is exact.
struct GoalRegion {
  /// m, >= 0: the object frame's origin within this distance of the goal pose's.
  double position_tolerance = 0.0;
  /// rad, >= 0: the rotation from the goal orientation at most this angle, once any
  /// rotation about `free_axis` is taken out.
  double orientation_tolerance = 0.0;
  /// A unit axis in the object frame about which any rotation of the goal orientation is
  /// also a goal (a can stood upright, whatever its turn about its own axis); none if zero.
  Eigen::Vector3d free_axis = Eigen::Vector3d::Zero();

  bool has_free_axis() const { return !free_axis.isZero(); }
  /// True when the region is the goal pose alone.
  bool exact() const {
    return position_tolerance == 0.0 && orientation_tolerance == 0.0 && !has_free_axis();
  }
};

/// A manipulation query: hand, object, and start and goal (object pose, grasp; the goal's
/// grasp may be left out and its pose widened to a GoalRegion).
struct Problem {
  std::string name;
  std::filesystem::path source;  ///< the YAML file it came from
  HandModel hand;
  ObjectModel object;
  Eigen::Isometry3d X_WO_start = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WO_goal = Eigen::Isometry3d::Identity();
  Grasp start_grasp;
  /// The goal's contacts; empty when the problem gives none (`goal.grasp` left out): then
  /// any valid grasp at a goal pose is a goal.
  Grasp goal_grasp;
  /// The goal poses: X_WO_goal and the region around it.
  GoalRegion goal_region;
  /// Joint angles the start gave (`start.q`), per finger, for the fingers it listed; empty
  /// when the start gave contacts (`start.grasp`). The start's contacts then follow from
  /// these fingertips.
  std::vector<std::optional<FingerJointVector>> start_q;
  /// Largest accepted distance (m) from a given contact point to the surface.
  double contact_tolerance = 5e-4;
};

/// Angle (rad, in [0, pi]) between the goal orientation R_goal and the orientation R (both
/// object frame in world), once any rotation about `region.free_axis` is taken out: with a
/// free axis a (object frame) the angle between a and (R_goal^T R) a, which is the smallest
/// rotation angle of (R_goal Rot(a, theta))^T R over all twists theta; without one the
/// rotation angle of R_goal^T R. The region's tolerances play no part.
double GoalOrientationError(const GoalRegion& region, const Eigen::Matrix3d& R_goal,
                            const Eigen::Matrix3d& R);

/// True if the object pose X_WO lies in the problem's goal region: its origin within
/// `goal_region.position_tolerance` (+ 1e-9 m) of X_WO_goal's and GoalOrientationError()
/// within `goal_region.orientation_tolerance` (+ 1e-9 rad). With an exact region, X_WO is
/// X_WO_goal to 1e-9 m and 1e-9 rad.
bool InGoalRegion(const Problem& problem, const Eigen::Isometry3d& X_WO);

/// Default `contact_tolerance` (m).
inline constexpr double kDefaultContactTolerance = 5e-4;

/// Loads a problem YAML file (format: docs/problem-format.md). Throws InputError whose
/// message names the file, the line and the key for unknown or missing keys, wrong types,
/// non-finite numbers, unknown finger names or contact frames, contacts (or, for a start
/// given by joint angles, fingertips) farther than `contact_tolerance` from the surface,
/// joint angles of the wrong count or outside the joint limits, a start with both or neither
/// of `grasp` and `q`, goal-region tolerances <= 0 or a free axis that is not unit, a goal
/// that is the start, and bad hands or meshes.
Problem LoadProblem(const std::filesystem::path& file);

}  // namespace dexplan
