// SPDX-License-Identifier: BSD-3-Clause
// Coupled joints (URDF <mimic>, native `mimic:`): the joint vector holds the independent
// joints; kinematics, derivatives and limits follow the couplings.
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config_node.h"
#include "core/hand_loader.h"
#include "core/hand_model.h"
#include "core/random.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::InputErrorMessage;
using test::RandomInLimits;
using ::testing::HasSubstr;

const std::string kHandsDir = DEXPLAN_SOURCE_DIR "/tests/data/hands/";

// The same finger without the coupling: the distal joint independent, so its kinematics at
// the coupled joint angles can be compared.
HandModel Uncoupled(const HandModel& hand) {
  std::vector<FingerModel> fingers = hand.fingers();
  for (FingerModel& finger : fingers) {
    for (JointModel& joint : finger.joints) joint.mimic = -1;
  }
  return HandModel(hand.name(), hand.X_WH(), hand.palm(), fingers, "test");
}

TEST(CoupledJointsTest, JointVectorHoldsTheIndependentJoints) {
  const HandModel hand = LoadHandFile(kHandsDir + "coupled_finger_native.yaml");
  const FingerModel& f = hand.finger(0);
  EXPECT_EQ(f.num_links(), 4);
  EXPECT_EQ(f.num_joints(), 3);
  EXPECT_EQ(hand.num_joints(0), 3);
  EXPECT_EQ(f.coordinate_joints, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(f.joint_coordinates, (std::vector<int>{0, 1, 2, 2}));
  EXPECT_EQ(f.joints[3].mimic, 2);
  EXPECT_EQ(f.joints[3].mimic_multiplier, 0.8);
  EXPECT_EQ(f.joints[3].mimic_offset, 0.1);
  // The middle joint's range [0, 1.5] narrowed so that 0.8 q + 0.1 stays in [0, 1.1]:
  // q <= 1.25.
  EXPECT_EQ(hand.LowerLimits(0), Eigen::Vector3d(-0.5, -0.5, 0.0));
  EXPECT_DOUBLE_EQ(hand.UpperLimits(0)[2], 1.25);
  const FingerJointVector angles = f.JointAngles(Eigen::Vector3d(0.1, 0.2, 1.0));
  ASSERT_EQ(angles.size(), 4);
  EXPECT_DOUBLE_EQ(angles[3], 0.9);
  EXPECT_EQ(angles[2], 1.0);
}

TEST(CoupledJointsTest, KinematicsAreTheUncoupledChainsAtTheCoupledAngles) {
  const HandModel hand = LoadHandFile(kHandsDir + "coupled_finger_native.yaml");
  const HandModel free = Uncoupled(hand);
  RandomGenerator rng(71);
  FingerData data;
  for (int trial = 0; trial < 50; ++trial) {
    const FingerJointVector q = RandomInLimits(hand, 0, &rng);
    const FingerJointVector angles = hand.finger(0).JointAngles(q);
    EXPECT_LT((FingertipPosition(hand, 0, q) - FingertipPosition(free, 0, angles)).norm(), 1e-15);
    UpdateFingerKinematics(hand, 0, q, &data);
    EXPECT_LT((data.p_WT - FingertipPosition(free, 0, angles)).norm(), 1e-15);
    EXPECT_EQ(data.num_joints, 4);
    EXPECT_EQ(data.num_coordinates, 3);
  }
}

// Jacobian and contracted Hessian of the coupled chain against central differences in the
// joint vector.
TEST(CoupledJointsTest, DerivativesMatchCentralDifferences) {
  for (const char* file : {"coupled_finger_native.yaml", "four_finger_coupled.yaml"}) {
    const HandModel hand = LoadHandFile(kHandsDir + file);
    RandomGenerator rng(72);
    const double h = 1e-6;
    FingerData data, data_p, data_m;
    FingerJacobian J, J_p, J_m;
    FingerHessian H;
    for (int finger = 0; finger < hand.num_fingers(); ++finger) {
      for (int trial = 0; trial < 30; ++trial) {
        const FingerJointVector q = RandomInLimits(hand, finger, &rng);
        const Eigen::Vector3d mu = rng.UnitVector();
        UpdateFingerKinematics(hand, finger, q, &data);
        FingertipJacobian(data, &J);
        FingertipHessian(data, mu, &H);
        ASSERT_EQ(J.cols(), q.size());
        ASSERT_EQ(H.rows(), q.size());
        EXPECT_LT((H - H.transpose()).norm(), 1e-15);
        for (int k = 0; k < q.size(); ++k) {
          FingerJointVector q_p = q, q_m = q;
          q_p[k] += h;
          q_m[k] -= h;
          const Eigen::Vector3d fd =
              (FingertipPosition(hand, finger, q_p) - FingertipPosition(hand, finger, q_m)) /
              (2.0 * h);
          EXPECT_LT((J.col(k) - fd).norm(), 1e-8) << file << " coordinate " << k;
          UpdateFingerKinematics(hand, finger, q_p, &data_p);
          UpdateFingerKinematics(hand, finger, q_m, &data_m);
          FingertipJacobian(data_p, &J_p);
          FingertipJacobian(data_m, &J_m);
          const Eigen::VectorXd column = (J_p - J_m).transpose() * mu / (2.0 * h);
          EXPECT_LT((H.col(k) - column).norm(), 1e-7) << file << " coordinate " << k;
        }
      }
    }
  }
}

TEST(CoupledJointsTest, UrdfMimicIsTheNativeCoupling) {
  const HandModel urdf = LoadHandFile(kHandsDir + "coupled_finger.yaml");
  const HandModel native = LoadHandFile(kHandsDir + "coupled_finger_native.yaml");
  ASSERT_EQ(urdf.num_joints(0), 3);
  EXPECT_EQ(urdf.finger(0).joints[3].mimic, 2);
  EXPECT_EQ(urdf.LowerLimits(0), native.LowerLimits(0));
  EXPECT_EQ(urdf.UpperLimits(0), native.UpperLimits(0));
  EXPECT_EQ(urdf.finger(0).tip_radius, 0.006);
  RandomGenerator rng(73);
  for (int trial = 0; trial < 50; ++trial) {
    const FingerJointVector q = RandomInLimits(native, 0, &rng);
    EXPECT_LT((FingertipPosition(urdf, 0, q) - FingertipPosition(native, 0, q)).norm(), 1e-12);
  }
}

TEST(CoupledJointsTest, BadCouplingsAreInputErrors) {
  const auto text = [](const std::string& mimic, const std::string& limits) {
    return
        "fingers:\n"
        "  - name: f\n"
        "    base: {}\n"
        "    joints:\n"
        "      - {name: a, axis: [1, 0, 0], limits: [-0.5, 0.5]}\n"
        "      - {name: m, origin: {xyz: [0, 0, 0.04]}, axis: [0, 1, 0], limits: [0, 1.5]}\n"
        "      - {name: d, origin: {xyz: [0, 0, 0.02]}, axis: [0, 1, 0], limits: " +
        limits + ", mimic: " + mimic +
        "}\n"
        "    tip: {point: [0, 0, 0.02]}\n";
  };
  const auto load = [&](const std::string& mimic, const std::string& limits = "[0, 1.1]") {
    return InputErrorMessage(
        [&] { LoadHand(ConfigNode::LoadString(text(mimic, limits), "hand.yaml")); });
  };
  EXPECT_EQ(LoadHand(ConfigNode::LoadString(text("{joint: m, multiplier: 0.8}", "[0, 1.1]"),
                                            "hand.yaml"))
                .num_joints(0),
            2);
  EXPECT_THAT(load("{joint: x}"), HasSubstr("fingers[0].joints[2].mimic.joint: expected the name "
                                            "of another joint of this finger"));
  EXPECT_THAT(load("{joint: d}"), HasSubstr("mimic.joint: expected the name of another joint"));
  EXPECT_THAT(load("{joint: m, multiplier: 0}"), HasSubstr("mimic.multiplier: expected a nonzero"));
  EXPECT_THAT(load("{joint: m, offset: 2}", "[0, 1]"),
              HasSubstr("leave no angle for joint 'm'"));
  EXPECT_THAT(load("{joint: m, gain: 2}"), HasSubstr("mimic.gain: unknown key"));
}

}  // namespace
}  // namespace dexplan
