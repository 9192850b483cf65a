// SPDX-License-Identifier: BSD-3-Clause
#include "core/se3.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace dexplan {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Se3Test, RotationAngleIsAccurateNearZeroAndPi) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
  for (double angle : {0.0, 1e-9, 1e-4, 0.5, 2.0, kPi - 1e-6, kPi}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    EXPECT_NEAR(RotationAngle(R), angle, 1e-9) << angle;
  }
}

TEST(Se3Test, InterpolatePoseEndpointsAndMidpoint) {
  const Eigen::Isometry3d X_A = MakePose({0, 0, 0}, {0, 0, 0});
  const Eigen::Isometry3d X_B = MakePose({1, 2, 3}, {0, 0, kPi / 2});
  EXPECT_TRUE(InterpolatePose(X_A, X_B, 0.0).isApprox(X_A, 1e-12));
  EXPECT_TRUE(InterpolatePose(X_A, X_B, 1.0).isApprox(X_B, 1e-12));
  const Eigen::Isometry3d X_M = InterpolatePose(X_A, X_B, 0.5);
  EXPECT_TRUE(X_M.translation().isApprox(Eigen::Vector3d(0.5, 1, 1.5)));
  EXPECT_NEAR(RotationAngle(X_M.linear()), kPi / 4, 1e-12);
  // Slerp moves at constant angular rate.
  for (double s : {0.1, 0.3, 0.7}) {
    EXPECT_NEAR(RotationAngle(InterpolatePose(X_A, X_B, s).linear()), s * kPi / 2, 1e-12);
  }
}

TEST(Se3Test, PoseDistanceIsAMetricWithTheStatedWeights) {
  const Eigen::Isometry3d X_A = MakePose({0, 0, 0}, {0, 0, 0});
  const Eigen::Isometry3d X_B = MakePose({0.3, 0.4, 0}, {kPi / 3, 0, 0});
  EXPECT_NEAR(PoseDistance(X_A, X_B, 0.1), 0.5 + 0.1 * kPi / 3, 1e-12);
  EXPECT_NEAR(PoseDistance(X_A, X_B, 0.1), PoseDistance(X_B, X_A, 0.1), 1e-12);
  EXPECT_EQ(PoseDistance(X_A, X_A, 0.1), 0.0);
  RandomGenerator rng(7);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Isometry3d X_C = RandomPoseNear(X_A, 1.0, kPi, &rng);
    EXPECT_LE(PoseDistance(X_A, X_B, 0.2),
              PoseDistance(X_A, X_C, 0.2) + PoseDistance(X_C, X_B, 0.2) + 1e-12);
  }
}

TEST(Se3Test, RandomPoseNearStaysWithinBoundsAndIsSeeded) {
  const Eigen::Isometry3d X = MakePose({0.1, 0.2, 0.3}, {0.3, -0.2, 1.0});
  RandomGenerator a(42), b(42);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d Y = RandomPoseNear(X, 0.01, 0.2, &a);
    EXPECT_LE((Y.translation() - X.translation()).norm(), 0.01 + 1e-15);
    EXPECT_LE(RotationAngle(X.linear().transpose() * Y.linear()), 0.2 + 1e-12);
    EXPECT_TRUE(Y.isApprox(RandomPoseNear(X, 0.01, 0.2, &b), 0.0));
  }
}

TEST(Se3Test, RpyRoundTripAndUrdfConvention) {
  RandomGenerator rng(3);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d rpy(rng.Uniform(-kPi, kPi), rng.Uniform(-1.5, 1.5),
                              rng.Uniform(-kPi, kPi));
    EXPECT_TRUE(RpyFromRotation(RotationFromRpy(rpy)).isApprox(rpy, 1e-10));
  }
  // Gimbal lock: roll is reported as 0 and the rotation is reproduced.
  for (double pitch : {kPi / 2, -kPi / 2}) {
    const Eigen::Matrix3d R_lock = RotationFromRpy({0.3, pitch, 0.8});
    const Eigen::Vector3d rpy = RpyFromRotation(R_lock);
    EXPECT_EQ(rpy.x(), 0.0);
    EXPECT_NEAR(rpy.y(), pitch, 1e-9);
    EXPECT_TRUE(RotationFromRpy(rpy).isApprox(R_lock, 1e-9));
  }
  // Roll about x first, then pitch about y, then yaw about z (fixed axes).
  const Eigen::Matrix3d R = RotationFromRpy({kPi / 2, 0, kPi / 2});
  EXPECT_TRUE((R * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE((R * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(Se3Test, RandomRotationIsOrthonormal) {
  RandomGenerator rng(11);
  Eigen::Vector3d mean_z = Eigen::Vector3d::Zero();
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d R = RandomRotation(&rng);
    EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    mean_z += R.col(2) / n;
  }
  // A uniform rotation sends z to a uniform direction: the mean is near zero (sd ~ 0.009).
  EXPECT_LT(mean_z.norm(), 0.05);
}

}  // namespace
}  // namespace dexplan
