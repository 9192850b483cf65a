// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "core/hand_model.h"
#include "core/object_model.h"
#include "core/problem.h"

namespace dexplan {

/// A configuration of the hand-object system in GS_k^I (the seed paper's augmented
/// configuration): the object pose, the contact of every grasping finger (the set I), and
/// the joints of every finger. The joints of grasping fingers follow from IK of their
/// contacts; those of free fingers are free DOFs.
struct ManipulationConfiguration {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  /// contacts[f]: finger f's contact (object frame), or nullopt if f is free.
  std::vector<std::optional<SurfacePoint>> contacts;
  /// q[f]: finger f's joints (rad).
  std::vector<FingerJointVector> q;

  int num_fingers() const { return static_cast<int>(contacts.size()); }
  /// Indices of the grasping fingers, ascending.
  std::vector<int> GraspingFingers() const;
  int num_grasping() const;
  /// True if finger f grasps.
  bool grasping(int f) const { return contacts[f].has_value(); }
};

/// The configuration of a problem's start or goal: its pose and grasp, with every joint
/// vector at mid-range (IK fills in the grasping fingers).
ManipulationConfiguration MakeConfiguration(const HandModel& hand, const Eigen::Isometry3d& X_WO,
                                            const Grasp& grasp);

/// The configuration of a problem's start: MakeConfiguration() of its pose and grasp, with
/// the joints of every finger the start gave joint angles for (`Problem::start_q`) set to
/// them, so that IK, which starts from `q`, keeps them.
ManipulationConfiguration MakeStartConfiguration(const Problem& problem);

/// The configuration of a problem's goal: MakeConfiguration() of its pose and grasp; every
/// finger is free when the goal gives no grasp.
ManipulationConfiguration MakeGoalConfiguration(const Problem& problem);

/// Work counters shared by the validity checks and local planners, for statistics and
/// benchmarks.
struct PlanningCounters {
  std::int64_t ik_solves = 0;
  /// Force-closure checks of grasps: one per check, however many LPs it solves (with
  /// ValidityOptions::force_closure_margin, up to three: the nominal cone, then the reduced
  /// friction at two cone phases).
  std::int64_t fc_tests = 0;
  std::int64_t collision_checks = 0;

  PlanningCounters& operator+=(const PlanningCounters& other);
  PlanningCounters& operator-=(const PlanningCounters& other);
};

PlanningCounters operator-(PlanningCounters a, const PlanningCounters& b);

}  // namespace dexplan
