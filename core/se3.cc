// SPDX-License-Identifier: BSD-3-Clause
#include "core/se3.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dexplan {

double RotationAngle(const Eigen::Matrix3d& R) {
  // atan2 of |sin| and cos is accurate near 0 and pi, unlike acos of the trace.
  const double cos_angle = 0.5 * (R.trace() - 1.0);
  const Eigen::Vector3d axis_sin(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double sin_angle = 0.5 * axis_sin.norm();
  return std::atan2(sin_angle, std::clamp(cos_angle, -1.0, 1.0));
}

Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& X_A, const Eigen::Isometry3d& X_B,
                                  double s) {
  const Eigen::Quaterniond q_A(X_A.linear());
  const Eigen::Quaterniond q_B(X_B.linear());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q_A.slerp(s, q_B).normalized().toRotationMatrix();
  X.translation() = (1.0 - s) * X_A.translation() + s * X_B.translation();
  return X;
}

double PoseDistance(const Eigen::Isometry3d& X_A, const Eigen::Isometry3d& X_B,
                    double length_scale) {
  const double translation = (X_A.translation() - X_B.translation()).norm();
  const double angle = RotationAngle(X_A.linear().transpose() * X_B.linear());
  return translation + length_scale * angle;
}

Eigen::Isometry3d RandomPoseNear(const Eigen::Isometry3d& X_WA, double max_translation,
                                 double max_angle, RandomGenerator* rng) {
  const Eigen::Vector3d offset = rng->InBall(max_translation);
  const Eigen::Vector3d axis = rng->UnitVector();
  const double angle = rng->Uniform(0.0, max_angle);
  Eigen::Isometry3d X = X_WA;
  X.translation() += offset;
  X.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * X_WA.linear();
  return X;
}

Eigen::Matrix3d RandomRotation(RandomGenerator* rng) {
  const double u1 = rng->Uniform01();
  const double u2 = rng->Uniform01();
  const double u3 = rng->Uniform01();
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double a = std::sqrt(1.0 - u1);
  const double b = std::sqrt(u1);
  const Eigen::Quaterniond q(a * std::sin(kTwoPi * u2), a * std::cos(kTwoPi * u2),
                             b * std::sin(kTwoPi * u3), b * std::cos(kTwoPi * u3));
  return q.normalized().toRotationMatrix();
}

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  if (std::hypot(R(2, 1), R(2, 2)) < 1e-9) {
    // Gimbal lock (pitch = +-pi/2): only yaw -+ roll is defined; report roll = 0.
    return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
  }
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Isometry3d MakePose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = RotationFromRpy(rpy);
  X.translation() = xyz;
  return X;
}

}  // namespace dexplan
