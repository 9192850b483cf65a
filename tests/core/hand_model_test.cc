// SPDX-License-Identifier: BSD-3-Clause
#include "core/hand_model.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bench/micro/allegro_index_hand.h"
#include "core/errors.h"
#include "core/random.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::FourFingerHand;
using test::RandomInLimits;
using test::InputErrorMessage;
using test::kDeg;

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kPi = std::numbers::pi;

Eigen::Vector3d Tip(const HandModel& hand, int finger, double abduction, double proximal,
                    double distal) {
  return FingertipPosition(hand, finger, Eigen::Vector3d(abduction, proximal, distal));
}

// Every finger's fingertip Jacobian at 100 random in-limit configurations against central
// differences of the forward kinematics.
void ExpectJacobianMatchesCentralDifferences(const HandModel& hand, std::uint64_t seed) {
  RandomGenerator rng(seed);
  const double h = 1e-6;
  FingerData data;
  FingerJacobian J;
  for (int i = 0; i < hand.num_fingers(); ++i) {
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = RandomInLimits(hand, i, &rng);
      UpdateFingerKinematics(hand, i, q, &data);
      FingertipJacobian(data, &J);
      ASSERT_EQ(J.cols(), hand.num_joints(i));
      for (int k = 0; k < q.size(); ++k) {
        Eigen::VectorXd q_plus = q, q_minus = q;
        q_plus[k] += h;
        q_minus[k] -= h;
        const Eigen::Vector3d fd =
            (FingertipPosition(hand, i, q_plus) - FingertipPosition(hand, i, q_minus)) / (2.0 * h);
        EXPECT_LT((J.col(k) - fd).norm(), 1e-7)
            << hand.name() << " finger " << i << " joint " << k << " q = " << q.transpose();
      }
    }
  }
}

TEST(FingerKinematicsTest, JacobianMatchesCentralDifferences) {
  ExpectJacobianMatchesCentralDifferences(FourFingerHand(), 20240611);
}

// A 4-joint chain (redundant for a tip position): the Allegro-like index finger of the IK
// benchmarks, abduction about x and three flexions about y.
TEST(FingerKinematicsTest, JacobianOfAFourJointChainMatchesCentralDifferences) {
  const HandModel hand = AllegroIndexHand();
  ASSERT_EQ(hand.num_joints(0), 4);
  ExpectJacobianMatchesCentralDifferences(hand, 20240612);
}

TEST(FingerKinematicsTest, FingertipPositionEqualsUpdatedKinematics) {
  const HandModel hand = FourFingerHand();
  RandomGenerator rng(7);
  FingerData data;
  for (int i = 0; i < hand.num_fingers(); ++i) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = RandomInLimits(hand, i, &rng);
      UpdateFingerKinematics(hand, i, q, &data);
      EXPECT_EQ(data.num_joints, 3);
      EXPECT_LT((data.p_WT - FingertipPosition(hand, i, q)).norm(), 1e-14);
    }
  }
}

TEST(FingerKinematicsTest, StraightFingersStandAboveTheirBases) {
  const HandModel hand = FourFingerHand();
  const double length = 0.015 + 0.05 + 0.04;
  for (int i = 0; i < hand.num_fingers(); ++i) {
    const Eigen::Vector3d p_WB = (hand.X_WH() * hand.finger(i).X_HB).translation();
    const Eigen::Vector3d expected = p_WB + Eigen::Vector3d(0, 0, length);
    EXPECT_LT((Tip(hand, i, 0, 0, 0) - expected).norm(), 1e-12) << hand.finger(i).name;
  }
  EXPECT_LT((Tip(hand, 0, 0, 0, 0) - Eigen::Vector3d(0.05, 0, length)).norm(), 1e-12);
}

TEST(FingerKinematicsTest, HandComputedConfigurationsOfTheEastFinger) {
  const HandModel hand = FourFingerHand();
  const int east = hand.FindFinger("east");
  ASSERT_EQ(east, 0);
  // Base at (0.05, 0, 0) with x_B = -x_W (towards the palm centre), y_B = -y_W.
  // Proximal 90 deg: the 9 cm above the proximal joint lie flat along x_B.
  EXPECT_LT((Tip(hand, east, 0, 90 * kDeg, 0) - Eigen::Vector3d(-0.04, 0, 0.015)).norm(), 1e-12);
  // Distal 90 deg: the 4 cm distal link lies flat along x_B, 6.5 cm up.
  EXPECT_LT((Tip(hand, east, 0, 0, 90 * kDeg) - Eigen::Vector3d(0.01, 0, 0.065)).norm(), 1e-12);
  // Abduction 90 deg about x_B: the finger lies flat along -y_B = +y_W.
  EXPECT_LT((Tip(hand, east, 90 * kDeg, 0, 0) - Eigen::Vector3d(0.05, 0.105, 0)).norm(), 1e-12);
  // Proximal 90, distal 90: the distal link points down from (0.0, 0, 0.015).
  EXPECT_LT((Tip(hand, east, 0, 90 * kDeg, 90 * kDeg) - Eigen::Vector3d(0.0, 0, -0.025)).norm(),
            1e-12);
}

TEST(FingerKinematicsTest, PositiveFlexionMovesTheTipTowardsThePalmCentre) {
  const HandModel hand = FourFingerHand();
  for (int i = 0; i < hand.num_fingers(); ++i) {
    const Eigen::Vector3d straight = Tip(hand, i, 0, 0, 0);
    for (const double angle : {0.2, 0.6, 1.0}) {
      for (const Eigen::Vector3d& bent : {Tip(hand, i, 0, angle, 0), Tip(hand, i, 0, 0, angle)}) {
        EXPECT_LT(bent.head<2>().norm(), straight.head<2>().norm()) << hand.finger(i).name;
        // The tip moves horizontally straight towards the palm centre (which may be passed).
        const Eigen::Vector2d towards_centre = -straight.head<2>().normalized();
        EXPECT_NEAR((bent - straight).head<2>().normalized().dot(towards_centre), 1.0, 1e-12);
        EXPECT_LT(bent.z(), straight.z());
      }
    }
  }
}

TEST(FingerKinematicsTest, CapsulesFollowTheLinkFrames) {
  const HandModel hand = FourFingerHand();
  RandomGenerator rng(99);
  FingerData data;
  for (int i = 0; i < hand.num_fingers(); ++i) {
    const FingerModel& finger = hand.finger(i);
    ASSERT_EQ(finger.capsules.size(), 3u);
    for (int trial = 0; trial < 20; ++trial) {
      UpdateFingerKinematics(hand, i, RandomInLimits(hand, i, &rng), &data);
      // Knuckle from joint 0 to joint 1, proximal link from joint 1 to joint 2.
      for (int c = 0; c < 2; ++c) {
        const Capsule& capsule = finger.capsules[c];
        const Eigen::Vector3d p_Wa = data.X_WL[capsule.link] * capsule.p_La;
        const Eigen::Vector3d p_Wb = data.X_WL[capsule.link] * capsule.p_Lb;
        EXPECT_LT((p_Wa - data.p_WJ[c]).norm(), 1e-12);
        EXPECT_LT((p_Wb - data.p_WJ[c + 1]).norm(), 1e-12);
      }
      // Distal capsule: from joint 2 to 32 mm along the 40 mm link towards the tip.
      const Capsule& distal = finger.capsules[2];
      const Eigen::Vector3d p_Wa = data.X_WL[distal.link] * distal.p_La;
      const Eigen::Vector3d p_Wb = data.X_WL[distal.link] * distal.p_Lb;
      EXPECT_LT((p_Wa - data.p_WJ[2]).norm(), 1e-12);
      const Eigen::Vector3d expected_b = data.p_WJ[2] + (0.032 / 0.04) * (data.p_WT - data.p_WJ[2]);
      EXPECT_LT((p_Wb - expected_b).norm(), 1e-12);
    }
  }
}

TEST(FingerKinematicsTest, JointAxesAreUnitAndFixedByTheirOwnRotation) {
  const HandModel hand = FourFingerHand();
  RandomGenerator rng(5);
  FingerData data;
  for (int i = 0; i < hand.num_fingers(); ++i) {
    UpdateFingerKinematics(hand, i, RandomInLimits(hand, i, &rng), &data);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(data.axis_W[k].norm(), 1.0, 1e-12);
      // The axis in W is the same seen from the joint frame and from the child link frame.
      const Eigen::Vector3d from_link = data.X_WL[k].linear() * hand.finger(i).joints[k].axis_J;
      EXPECT_LT((from_link - data.axis_W[k]).norm(), 1e-12);
      EXPECT_LT((data.X_WL[k].translation() - data.p_WJ[k]).norm(), 1e-12);
    }
    // Both flexion axes are parallel; the abduction axis is horizontal.
    EXPECT_NEAR(std::abs(data.axis_W[1].dot(data.axis_W[2])), 1.0, 1e-12);
  }
}

TEST(FingerKinematicsDeathTest, WrongJointCountIsAnInternalError) {
  const HandModel hand = FourFingerHand();
  FingerData data;
  EXPECT_DEATH(UpdateFingerKinematics(hand, 0, Eigen::Vector2d(0, 0), &data), "q.size\\(\\)");
  EXPECT_DEATH(FingertipPosition(hand, 1, Eigen::Vector4d::Zero()), "q.size\\(\\)");
  EXPECT_DEATH(FingertipPosition(hand, 4, Eigen::Vector3d::Zero()), "finger");
}

// --- HandModel construction and accessors -------------------------------------------------

FingerModel SimpleFinger(const std::string& name) {
  FingerModel finger;
  finger.name = name;
  JointModel joint;
  joint.name = "j";
  joint.axis_J = Eigen::Vector3d::UnitY();
  joint.lower = -1.0;
  joint.upper = 1.0;
  finger.joints = {joint, joint};
  finger.joints[1].X_PJ.translation() = Eigen::Vector3d(0, 0, 0.05);
  finger.capsules = {Capsule{1, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.04), 0.01}};
  finger.p_LT = Eigen::Vector3d(0, 0, 0.04);
  return finger;
}

HandModel MakeHand(std::vector<FingerModel> fingers, PalmModel palm = {}) {
  return HandModel("test", Eigen::Isometry3d::Identity(), std::move(palm), std::move(fingers),
                   "my_source.yaml");
}

TEST(HandModelTest, AccessorsOfTheFourFingerHand) {
  const HandModel hand = FourFingerHand();
  EXPECT_EQ(hand.num_fingers(), 4);
  EXPECT_EQ(hand.total_joints(), 12);
  EXPECT_EQ(hand.FindFinger("west"), 2);
  EXPECT_EQ(hand.FindFinger("thumb"), -1);
  const FingerJointVector mid = hand.MidConfiguration(1);
  ASSERT_EQ(mid.size(), 3);
  EXPECT_NEAR(mid[0], 0.0, 1e-15);
  EXPECT_NEAR(mid[1], 22.5 * kDeg, 1e-15);  // limits [-45, 90]
  EXPECT_NEAR(mid[2], 67.5 * kDeg, 1e-15);  // limits [0, 135]
  EXPECT_TRUE(hand.WithinLimits(1, mid));
  const Eigen::Vector3d over(0.0, 90 * kDeg + 1e-3, 0.0);
  EXPECT_FALSE(hand.WithinLimits(1, over));
  EXPECT_TRUE(hand.WithinLimits(1, over, 2e-3));
  EXPECT_FALSE(hand.WithinLimits(1, Eigen::Vector3d(0.0, std::nan(""), 0.0), 1.0));
}

TEST(HandModelTest, NormalisesAxes) {
  std::vector<FingerModel> fingers = {SimpleFinger("f")};
  fingers[0].joints[0].axis_J = Eigen::Vector3d(0, 2, 0);
  fingers[0].joints[1].axis_J = Eigen::Vector3d(3, 0, 4);
  const HandModel hand = MakeHand(fingers);
  EXPECT_LT((hand.finger(0).joints[0].axis_J - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((hand.finger(0).joints[1].axis_J - Eigen::Vector3d(0.6, 0, 0.8)).norm(), 1e-15);
}

TEST(HandModelTest, RejectsInvalidHands) {
  struct Case {
    std::string what;
    std::function<void(std::vector<FingerModel>*, PalmModel*)> mutate;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"no fingers", [](auto* f, auto*) { f->clear(); }, "at least one finger"},
      {"no joints", [](auto* f, auto*) { (*f)[0].joints.clear(); }, "1 to 8 joints, got 0"},
      {"too many joints",
       [](auto* f, auto*) { (*f)[0].joints.resize(kMaxFingerJoints + 1, (*f)[0].joints[0]); },
       "1 to 8 joints, got 9"},
      {"empty name", [](auto* f, auto*) { (*f)[0].name.clear(); }, "non-empty name"},
      {"duplicate names", [](auto* f, auto*) { (*f)[1].name = "f0"; }, "'f0' is used twice"},
      {"zero axis", [](auto* f, auto*) { (*f)[0].joints[1].axis_J.setZero(); }, "axis"},
      {"reversed limits",
       [](auto* f, auto*) { std::swap((*f)[1].joints[0].lower, (*f)[1].joints[0].upper); },
       "lower <= upper"},
      {"NaN limit", [](auto* f, auto*) { (*f)[0].joints[0].upper = std::nan(""); }, "limits"},
      {"infinite limit",
       [](auto* f, auto*) { (*f)[0].joints[0].lower = -std::numeric_limits<double>::infinity(); },
       "limits"},
      {"capsule link", [](auto* f, auto*) { (*f)[0].capsules[0].link = 2; }, "link index 2"},
      {"capsule radius", [](auto* f, auto*) { (*f)[0].capsules[0].radius = -0.1; }, "radius"},
      {"tip length", [](auto* f, auto*) { (*f)[0].tip_length = -0.01; }, "tip length"},
      {"palm size", [](auto*, auto* palm) { palm->size = Eigen::Vector3d(0.1, -0.1, 0.1); },
       "palm box"},
  };
  for (const Case& c : cases) {
    std::vector<FingerModel> fingers = {SimpleFinger("f0"), SimpleFinger("f1")};
    PalmModel palm;
    c.mutate(&fingers, &palm);
    const std::string message = InputErrorMessage([&] { MakeHand(fingers, palm); });
    EXPECT_THAT(message, StartsWith("my_source.yaml")) << c.what;
    EXPECT_THAT(message, HasSubstr(c.expected)) << c.what;
  }
  // The unmutated hand is valid, so each failure above is due to its mutation.
  EXPECT_NO_THROW(MakeHand({SimpleFinger("f0"), SimpleFinger("f1")}));
}

TEST(HandModelTest, HandWithoutPalmBoxAndSimpleFingerKinematics) {
  const HandModel hand = MakeHand({SimpleFinger("f")});
  EXPECT_EQ(hand.palm().size, Eigen::Vector3d::Zero());
  // Two flexions about y: q = (pi/2, -pi/2) lays the first link along +x and turns the
  // second link back up.
  const Eigen::Vector3d p = FingertipPosition(hand, 0, Eigen::Vector2d(kPi / 2, -kPi / 2));
  EXPECT_LT((p - Eigen::Vector3d(0.05, 0, 0.04)).norm(), 1e-12);
}

}  // namespace
}  // namespace dexplan
