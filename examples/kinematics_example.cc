// SPDX-License-Identifier: BSD-3-Clause
// Loads a problem and evaluates the hand and object models: the C++ API of the README.
// Usage: kinematics_example [PROBLEM.yaml]
#include <iostream>
#include <optional>

#include "core/errors.h"
#include "core/problem.h"

int main(int argc, char** argv) {
  const char* file = argc > 1 ? argv[1] : "configs/problems/sphere_reorientation.yaml";
  try {
    dexplan::Problem problem = dexplan::LoadProblem(file);

    // Forward kinematics of one finger, allocation-free with a preallocated workspace.
    const dexplan::HandModel& hand = problem.hand;
    dexplan::HandData data(hand);
    const int f = hand.FindFinger("east") >= 0 ? hand.FindFinger("east") : 0;
    const dexplan::FingerJointVector q = hand.MidConfiguration(f);
    dexplan::UpdateFingerKinematics(hand, f, q, &data.fingers[f]);
    dexplan::FingerJacobian J(3, hand.num_joints(f));
    dexplan::FingertipJacobian(data.fingers[f], &J);  // d p_WT / d q
    const Eigen::Vector3d p_WT = data.fingers[f].p_WT;
    std::cout << "fingertip of " << hand.finger(f).name << " at mid-range: "
              << p_WT.transpose() << " m\nJacobian:\n" << J << "\n";

    // Object queries in the object frame.
    const dexplan::ObjectModel& object = problem.object;
    const dexplan::ClosestPoint c = object.FindClosestPoint(Eigen::Vector3d(0.04, 0, 0));
    std::cout << "closest surface point to (0.04, 0, 0): " << c.point.p_OS.transpose()
              << " at " << c.distance << " m\n";
    const std::optional<dexplan::SurfacePoint> s =
        object.RadialRayCast(Eigen::Vector3d::UnitX());
    if (s) std::cout << "radial point along +x: " << s->p_OS.transpose() << "\n";
  } catch (const dexplan::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
