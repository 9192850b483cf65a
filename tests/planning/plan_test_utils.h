// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the tests that build plans by hand: plan steps from the configurations
// and joint paths of the local planners.
#pragma once

#include <vector>

#include "core/hand_model.h"
#include "core/object_model.h"
#include "planning/configuration.h"
#include "planning/local_paths.h"
#include "planning/motion_sequences.h"
#include "planning/plan.h"

namespace dexplan::test {

/// A transfer along `path` (e.g. LocalPathResult::configurations): one waypoint per
/// configuration, held by the contacts of its first configuration (dexplan::TransferStep).
/// @pre `path` is not empty.
inline PlanStep TransferStep(const std::vector<ManipulationConfiguration>& path) {
  LocalPathResult transfer;
  transfer.valid = true;
  transfer.configurations = path;
  return dexplan::TransferStep(transfer);
}

/// A regrasp of `finger` from its contact in `before` to `to` along `joint_path` (e.g.
/// RegraspResult::joint_path): the object and the other fingers stay as in `before`, which
/// hold it; one waypoint per joint vector of the path (dexplan::RegraspStep).
/// @pre `finger` grasps in `before`.
inline PlanStep RegraspStep(const ManipulationConfiguration& before, int finger,
                            const SurfacePoint& to,
                            const std::vector<FingerJointVector>& joint_path) {
  RegraspResult regrasp;
  regrasp.valid = true;
  regrasp.finger = finger;
  regrasp.joint_path = joint_path;
  regrasp.end = before;
  regrasp.end.contacts[finger] = to;
  return dexplan::RegraspStep(before, regrasp);
}

}  // namespace dexplan::test
