// SPDX-License-Identifier: BSD-3-Clause
// A one-finger hand whose finger is shaped like the Allegro Hand V4 index finger: the 4-joint
// (redundant) finger of the IK benchmarks (ik_benchmark.cc) and of the IK tests that assert
// their targets (tests/solvers/finger_ik_test.cc).
#pragma once

#include <Eigen/Geometry>

#include "core/hand_model.h"

namespace dexplan {

/// The Allegro-Hand-V4-like index finger, from the hand's published dimensions, standing on
/// a palm whose top face is z = 0 (H = W, the finger base B at the origin, z_B up): joint 0
/// abduction about x_B at the base, a 16.4 mm knuckle to joint 1, then flexion joints 1-3
/// about y: proximal link 54.0 mm, middle 38.4 mm, distal 38.7 mm including the 12 mm
/// fingertip sphere. The tip point is the centre of that sphere, 38.7 − 12 = 26.7 mm along
/// the distal link; for IK it is just the tip point. Ranges (rad): [−0.57, 0.57],
/// [−0.296, 1.71], [−0.274, 1.809], [−0.327, 1.718]. No collision capsules.
inline HandModel AllegroIndexHand() {
  const auto joint = [](const char* name, double z, const Eigen::Vector3d& axis, double lower,
                        double upper) {
    JointModel j;
    j.name = name;
    j.X_PJ = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, z));
    j.axis_J = axis;
    j.lower = lower;
    j.upper = upper;
    return j;
  };
  FingerModel finger;
  finger.name = "index";
  finger.joints = {joint("abduction", 0.0, Eigen::Vector3d::UnitX(), -0.57, 0.57),
                   joint("proximal", 0.0164, Eigen::Vector3d::UnitY(), -0.296, 1.71),
                   joint("middle", 0.054, Eigen::Vector3d::UnitY(), -0.274, 1.809),
                   joint("distal", 0.0384, Eigen::Vector3d::UnitY(), -0.327, 1.718)};
  finger.p_LT = Eigen::Vector3d(0.0, 0.0, 0.0267);  // the fingertip sphere's centre
  finger.tip_length = 0.012;
  PalmModel palm;
  palm.X_HBox = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, -0.01));
  palm.size = Eigen::Vector3d(0.03, 0.03, 0.02);
  return HandModel("allegro_index", Eigen::Isometry3d::Identity(), palm, {finger},
                   "AllegroIndexHand()");
}

}  // namespace dexplan
