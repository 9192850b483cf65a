// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Geometry>

#include "core/random.h"

namespace dexplan {

/// Rotation angle of R in [0, pi] (radians). Precondition: R is a rotation matrix.
double RotationAngle(const Eigen::Matrix3d& R);

/// Interpolates between two poses: translation by linear interpolation, rotation by slerp
/// along the shorter arc. `s` in [0, 1]; s = 0 gives X_A, s = 1 gives X_B.
Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& X_A, const Eigen::Isometry3d& X_B,
                                  double s);

/// Weighted distance between poses: |p_A - p_B| + length_scale * angle(R_A^T R_B).
/// Units: metres; `length_scale` in metres per radian (how much one radian of rotation
/// counts as translation). It is a metric on SE(3) for length_scale > 0.
double PoseDistance(const Eigen::Isometry3d& X_A, const Eigen::Isometry3d& X_B,
                    double length_scale);

/// A random pose near X_WA: translation offset uniform in a ball of radius
/// `max_translation` (m), rotation by an angle uniform in [0, max_angle] (rad) about a
/// uniformly random axis, applied in the world frame about the pose's origin.
Eigen::Isometry3d RandomPoseNear(const Eigen::Isometry3d& X_WA, double max_translation,
                                 double max_angle, RandomGenerator* rng);

/// Uniformly random rotation (Shoemake's method on unit quaternions).
Eigen::Matrix3d RandomRotation(RandomGenerator* rng);

/// Rotation from roll-pitch-yaw angles (radians), R = Rz(yaw) Ry(pitch) Rx(roll), the URDF
/// convention.
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy);

/// Roll-pitch-yaw angles (radians) of R, the inverse of RotationFromRpy (pitch in
/// [-pi/2, pi/2]). At pitch = +-pi/2 only yaw -+ roll is defined: roll is reported as 0.
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);

/// Pose from a translation (m) and roll-pitch-yaw angles (rad).
Eigen::Isometry3d MakePose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

}  // namespace dexplan
