// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the tests that build plans by hand: plan steps from the configurations
// and joint paths of the local planners.
#pragma once

#include <vector>

#include "core/hand_model.h"
#include "core/object_model.h"
#include "planning/configuration.h"
#include "planning/plan.h"

namespace dexplan::test {

/// The waypoint of configuration `c`: its object pose and joints.
inline PlanWaypoint WaypointOf(const ManipulationConfiguration& c) { return {c.X_WO, c.q}; }

/// A transfer along `path` (e.g. LocalPathResult::configurations): one waypoint per
/// configuration, held by the contacts of its first configuration.
/// @pre `path` is not empty.
inline PlanStep TransferStep(const std::vector<ManipulationConfiguration>& path) {
  PlanStep step;
  step.type = PlanStep::Type::kTransfer;
  step.contacts = path.front().contacts;
  for (const ManipulationConfiguration& c : path) step.waypoints.push_back(WaypointOf(c));
  return step;
}

/// A regrasp of `finger` from its contact in `before` to `to` along `joint_path` (e.g.
/// RegraspResult::joint_path): the object and the other fingers stay as in `before`, which
/// hold it; one waypoint per joint vector of the path.
/// @pre `finger` grasps in `before`.
inline PlanStep RegraspStep(const ManipulationConfiguration& before, int finger,
                            const SurfacePoint& to,
                            const std::vector<FingerJointVector>& joint_path) {
  PlanStep step;
  step.type = PlanStep::Type::kRegrasp;
  step.finger = finger;
  step.from = *before.contacts[finger];
  step.to = to;
  step.contacts = before.contacts;
  step.contacts[finger].reset();
  for (const FingerJointVector& q : joint_path) {
    PlanWaypoint w = WaypointOf(before);
    w.q[finger] = q;
    step.waypoints.push_back(w);
  }
  return step;
}

}  // namespace dexplan::test
