// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config_node.h"
#include "core/errors.h"
#include "core/hand_loader.h"
#include "core/hand_model.h"
#include "core/random.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::InputErrorMessage;
using test::kDeg;

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kPi = std::numbers::pi;
const std::string kHandsDir = DEXPLAN_SOURCE_DIR "/tests/data/hands/";

HandModel LoadText(const std::string& text, const std::string& source = "hand.yaml") {
  return LoadHand(ConfigNode::LoadString(text, source));
}

// `text` with its only occurrence of `from` replaced by `to`.
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// --- Native format -------------------------------------------------------------------------

TEST(HandLoaderTest, LoadsTheFourFingerHand) {
  const HandModel hand = LoadHandFile(DEXPLAN_SOURCE_DIR "/configs/hands/four_finger_hand.yaml");
  EXPECT_EQ(hand.name(), "dexplan_four_finger");
  ASSERT_EQ(hand.num_fingers(), 4);
  const std::vector<std::string> names = {"east", "north", "west", "south"};
  const std::vector<Eigen::Vector3d> bases = {
      {0.05, 0, 0}, {0, 0.05, 0}, {-0.05, 0, 0}, {0, -0.05, 0}};
  for (int i = 0; i < 4; ++i) {
    const FingerModel& finger = hand.finger(i);
    EXPECT_EQ(finger.name, names[i]);
    ASSERT_EQ(finger.num_joints(), 3);
    EXPECT_EQ(finger.joints[0].name, "abduction");
    EXPECT_EQ(finger.joints[1].name, "proximal");
    EXPECT_EQ(finger.joints[2].name, "distal");
    EXPECT_NEAR(finger.joints[0].lower, -30 * kDeg, 1e-15);
    EXPECT_NEAR(finger.joints[0].upper, 30 * kDeg, 1e-15);
    EXPECT_NEAR(finger.joints[1].lower, -45 * kDeg, 1e-15);
    EXPECT_NEAR(finger.joints[1].upper, 90 * kDeg, 1e-15);
    EXPECT_NEAR(finger.joints[2].lower, 0.0, 1e-15);
    EXPECT_NEAR(finger.joints[2].upper, 135 * kDeg, 1e-15);
    EXPECT_EQ(finger.joints[1].axis_J, Eigen::Vector3d::UnitY());
    EXPECT_EQ(finger.joints[2].X_PJ.translation(), Eigen::Vector3d(0, 0, 0.05));
    EXPECT_LT((finger.X_HB.translation() - bases[i]).norm(), 1e-15);
    // x_B points horizontally to the palm centre, z_B up.
    EXPECT_LT((finger.X_HB.linear().col(0) + bases[i] / 0.05).norm(), 1e-12);
    EXPECT_LT((finger.X_HB.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
    EXPECT_EQ(finger.p_LT, Eigen::Vector3d(0, 0, 0.04));
    EXPECT_DOUBLE_EQ(finger.tip_length, 0.015);
    ASSERT_EQ(finger.capsules.size(), 3u);
    EXPECT_EQ(finger.capsules[2].link, 2);
    EXPECT_EQ(finger.capsules[2].p_Lb, Eigen::Vector3d(0, 0, 0.032));
    EXPECT_DOUBLE_EQ(finger.capsules[2].radius, 0.008);
  }
  EXPECT_TRUE(hand.X_WH().isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(hand.palm().size, Eigen::Vector3d(0.14, 0.14, 0.02));
  EXPECT_EQ(hand.palm().X_HBox.translation(), Eigen::Vector3d(0, 0, -0.01));
}

constexpr char kOneFinger[] = R"(name: one
palm:
  box: {center: [0, 0, -0.01], size: [0.1, 0.1, 0.02]}
fingers:
  - name: f
    base: {xyz: [0, 0, 0]}
    joints:
      - name: j1
        axis: [0, 1, 0]
        limits: [-1, 1]
        capsule: {from: [0, 0, 0], to: [0, 0, 0.05], radius: 0.01}
      - name: j2
        origin: {xyz: [0, 0, 0.05]}
        axis: [0, 1, 0]
        limits_deg: [0, 90]
    tip: {point: [0, 0, 0.04], length: 0.01}
)";

TEST(HandLoaderTest, NativeDefaults) {
  const HandModel hand = LoadText(kOneFinger);
  EXPECT_EQ(hand.name(), "one");
  ASSERT_EQ(hand.num_fingers(), 1);
  EXPECT_TRUE(hand.X_WH().isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(hand.finger(0).joints[0].X_PJ.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_NEAR(hand.finger(0).joints[1].upper, kPi / 2, 1e-15);

  // Without `name` the hand is named after the file; without `palm` there is no palm box;
  // without `tip.length` nothing of the distal link may touch.
  std::string text = Replaced(kOneFinger, "name: one\n", "");
  text = Replaced(text, "palm:\n  box: {center: [0, 0, -0.01], size: [0.1, 0.1, 0.02]}\n", "");
  text = Replaced(text, ", length: 0.01", "");
  const HandModel bare = LoadText(text, "some/dir/bare_hand.yaml");
  EXPECT_EQ(bare.name(), "bare_hand");
  EXPECT_EQ(bare.palm().size, Eigen::Vector3d::Zero());
  EXPECT_EQ(bare.finger(0).tip_length, 0.0);
}

TEST(HandLoaderTest, RoundFingertips) {
  // `tip.radius` makes the fingertip a sphere centred at the tip point; HandModel adds it to
  // the finger's collision geometry as its last capsule. Without it the tip is sharp.
  EXPECT_EQ(LoadText(kOneFinger).finger(0).tip_radius, 0.0);
  const HandModel hand = LoadText(Replaced(kOneFinger, ", length: 0.01", ", length: 0.01, radius: 0.006"));
  const FingerModel& finger = hand.finger(0);
  EXPECT_EQ(finger.tip_radius, 0.006);
  ASSERT_FALSE(finger.capsules.empty());
  const Capsule& tip = finger.capsules.back();
  EXPECT_TRUE(tip.is_tip);
  EXPECT_EQ(tip.link, finger.num_joints() - 1);
  EXPECT_EQ(tip.p_La, finger.p_LT);
  EXPECT_EQ(tip.p_Lb, finger.p_LT);
  EXPECT_EQ(tip.radius, 0.006);
  // A hand built again from its own fingers keeps one tip sphere per finger.
  const HandModel copy("copy", hand.X_WH(), hand.palm(), hand.fingers());
  EXPECT_EQ(copy.finger(0).capsules.size(), finger.capsules.size());
  // The contact's tip point: the centre, one radius out along the outward normal.
  EXPECT_LT((finger.TipCentreAt({0.1, 0, 0}, {0, 0, 1}) - Eigen::Vector3d(0.1, 0, 0.006)).norm(),
            1e-15);
  EXPECT_THAT(InputErrorMessage([&] {
                LoadText(Replaced(kOneFinger, ", length: 0.01", ", length: 0.01, radius: -0.001"));
              }),
              HasSubstr("tip.radius: expected a finite number >= 0"));
}

TEST(HandLoaderTest, NativeErrorsNameFileKeyAndLine) {
  struct Case {
    std::string what, from, to;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"unknown key",
       "    tip: {",
       "    colour: red\n    tip: {",
       {"hand.yaml:16: fingers[0].colour: unknown key 'colour'"}},
      {"unknown joint key",
       "        limits: [-1, 1]",
       "        limits: [-1, 1]\n        lmits: 2",
       {"hand.yaml:", "fingers[0].joints[0].lmits", "unknown key"}},
      {"missing key",
       "        axis: [0, 1, 0]\n        limits: [-1, 1]",
       "        limits: [-1, 1]",
       {"hand.yaml:", "fingers[0].joints[0].axis", "missing required key 'axis'"}},
      {"missing tip point",
       "tip: {point: [0, 0, 0.04], length: 0.01}",
       "tip: {length: 0.01}",
       {"hand.yaml:", "fingers[0].tip.point", "missing"}},
      {"missing fingers", "fingers:", "fingerz:", {"hand.yaml:", "unknown key 'fingerz'"}},
      {"string for a number",
       "radius: 0.01",
       "radius: thick",
       {"hand.yaml:11: fingers[0].joints[0].capsule.radius", "finite number", "'thick'"}},
      {"NaN",
       "limits: [-1, 1]",
       "limits: [.nan, 1]",
       {"hand.yaml:", "fingers[0].joints[0].limits[0]", "finite number"}},
      {"reversed limits",
       "limits_deg: [0, 90]",
       "limits_deg: [90, 0]",
       {"hand.yaml:", "fingers[0].joints[1].limits_deg", "lower <= upper"}},
      {"both limit keys",
       "limits: [-1, 1]",
       "limits: [-1, 1]\n        limits_deg: [-1, 1]",
       {"hand.yaml:", "limits", "exclude each other"}},
      {"no limits",
       "        limits: [-1, 1]\n",
       "",
       {"hand.yaml:", "fingers[0].joints[0]", "limits, limits_deg"}},
      {"zero axis",
       "axis: [0, 1, 0]\n        limits: [-1",
       "axis: [0, 0, 0]\n        limits: [-1",
       {"hand.yaml:9: fingers[0].joints[0].axis", "nonzero"}},
      {"negative radius",
       "radius: 0.01",
       "radius: -0.01",
       {"hand.yaml:", "capsule.radius", ">= 0"}},
      {"negative tip length",
       "length: 0.01",
       "length: -0.01",
       {"hand.yaml:", "fingers[0].tip.length", ">= 0"}},
      {"negative palm size",
       "size: [0.1, 0.1, 0.02]",
       "size: [0.1, -0.1, 0.02]",
       {"hand.yaml:", "palm.box.size"}},
      {"bad pose key",
       "base: {xyz: [0, 0, 0]}",
       "base: {xyz: [0, 0, 0], rot: [1, 2, 3]}",
       {"hand.yaml:", "fingers[0].base.rot", "unknown key"}},
  };
  ASSERT_NO_THROW(LoadText(kOneFinger));
  for (const Case& c : cases) {
    const std::string text = Replaced(kOneFinger, c.from, c.to);
    const std::string message = InputErrorMessage([&] { LoadText(text); });
    EXPECT_THAT(message, StartsWith("hand.yaml:")) << c.what;
    for (const std::string& part : c.expected) {
      EXPECT_THAT(message, HasSubstr(part)) << c.what;
    }
  }
}

TEST(HandLoaderTest, RejectsDuplicateFingerNamesAndEmptyFingerList) {
  const std::string two = std::string(kOneFinger) + R"(  - name: f
    base: {xyz: [0.1, 0, 0]}
    joints: [{name: j, axis: [0, 1, 0], limits: [0, 1]}]
    tip: {point: [0, 0, 0.04]}
)";
  EXPECT_THAT(InputErrorMessage([&] { LoadText(two); }),
              HasSubstr("hand.yaml:17: fingers[1].name: expected a finger name not used by "
                        "another finger, got 'f'"));
  EXPECT_NO_THROW(LoadText(
      Replaced(two, "  - name: f\n    base: {xyz: [0.1", "  - name: g\n    base: {xyz: [0.1")));
  EXPECT_THAT(InputErrorMessage([] { LoadText("name: x\nfingers: []\n"); }),
              HasSubstr("hand.yaml:2: fingers: expected a non-empty list of fingers"));
  EXPECT_THAT(InputErrorMessage([] { LoadText("- 1\n- 2\n"); }),
              HasSubstr("hand.yaml:1: (top level): expected a hand description"));
}

TEST(HandLoaderTest, RejectsTooManyJoints) {
  std::string joints;
  for (int k = 0; k <= kMaxFingerJoints; ++k) {
    joints += "      - {name: j, axis: [0, 1, 0], limits: [0, 1]}\n";
  }
  const std::string text = "fingers:\n  - name: f\n    base: {}\n    joints:\n" + joints +
                           "    tip: {point: [0, 0, 0.04]}\n";
  EXPECT_THAT(InputErrorMessage([&] { LoadText(text); }),
              HasSubstr("fingers[0].joints: expected a list of 1 to 8 joints"));
  EXPECT_THAT(InputErrorMessage([] {
                LoadText("fingers:\n  - {name: f, base: {}, joints: 3, tip: {point: [0, 0, 0]}}\n");
              }),
              HasSubstr("hand.yaml:2: fingers[0].joints: expected a list, got '3'"));
}

TEST(HandLoaderTest, MissingFile) {
  EXPECT_THAT(InputErrorMessage([] { LoadHandFile("no/such/hand.yaml"); }),
              HasSubstr("no/such/hand.yaml: cannot open file"));
}

// --- URDF --------------------------------------------------------------------------------

TEST(UrdfHandTest, LoadsTheTestHandThroughItsYaml) {
  const HandModel hand = LoadHandFile(kHandsDir + "two_finger_hand.yaml");
  EXPECT_EQ(hand.name(), "two_finger_test");
  ASSERT_EQ(hand.num_fingers(), 2);
  const FingerModel& a = hand.finger(0);
  const FingerModel& b = hand.finger(1);
  EXPECT_EQ(a.name, "a");
  EXPECT_EQ(b.name, "b");
  // Fixed joints (mount, spacer, tip) are not finger joints.
  ASSERT_EQ(a.num_joints(), 3);
  ASSERT_EQ(b.num_joints(), 2);
  EXPECT_EQ(a.joints[0].name, "a_abduction");
  EXPECT_EQ(a.joints[1].name, "a_proximal");
  EXPECT_EQ(a.joints[2].name, "a_distal");
  EXPECT_EQ(a.joints[0].lower, -0.5);
  EXPECT_EQ(a.joints[0].upper, 0.5);
  EXPECT_EQ(a.joints[1].lower, -0.5);
  EXPECT_EQ(a.joints[1].upper, 1.5);
  EXPECT_EQ(a.joints[2].lower, -kPi);  // continuous
  EXPECT_EQ(a.joints[2].upper, kPi);
  EXPECT_EQ(b.joints[1].lower, 0.0);
  EXPECT_EQ(b.joints[1].upper, 1.8);
  EXPECT_DOUBLE_EQ(b.tip_length, 0.01);
  EXPECT_EQ(a.tip_length, 0.0);
  // The root link's box is the palm; palm_pose lifts the palm frame by 10 cm.
  EXPECT_EQ(hand.palm().size, Eigen::Vector3d(0.1, 0.08, 0.02));
  EXPECT_EQ(hand.palm().X_HBox.translation(), Eigen::Vector3d(0, 0, -0.01));
  EXPECT_EQ(hand.X_WH().translation(), Eigen::Vector3d(0, 0, 0.1));
  // The fixed mount became the base of finger a: 3 cm along x, turned 180 deg about z.
  EXPECT_LT((a.X_HB.translation() - Eigen::Vector3d(0.03, 0, 0)).norm(), 1e-15);
  EXPECT_LT((a.X_HB.linear().col(0) - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  // The spacer folds into the distal joint origin.
  EXPECT_LT((a.joints[2].X_PJ.translation() - Eigen::Vector3d(0, 0, 0.042)).norm(), 1e-15);
  // The tip link's fixed joint folds into the tip point.
  EXPECT_LT((a.p_LT - Eigen::Vector3d(0, 0, 0.03)).norm(), 1e-15);
  EXPECT_LT((b.p_LT - Eigen::Vector3d(0, 0, 0.02)).norm(), 1e-12);
}

TEST(UrdfHandTest, CylindersAndSpheresBecomeCapsules) {
  const HandModel hand = LoadHandFile(kHandsDir + "two_finger_hand.yaml");
  const std::vector<Capsule>& a = hand.finger(0).capsules;
  ASSERT_EQ(a.size(), 5u);
  // Knuckle cylinder: 1 cm long, centred 5 mm up its link.
  EXPECT_EQ(a[0].link, 0);
  EXPECT_LT((a[0].p_La - Eigen::Vector3d(0, 0, 0)).norm(), 1e-15);
  EXPECT_LT((a[0].p_Lb - Eigen::Vector3d(0, 0, 0.01)).norm(), 1e-15);
  EXPECT_EQ(a[0].radius, 0.008);
  EXPECT_EQ(a[1].link, 1);
  EXPECT_LT((a[1].p_Lb - Eigen::Vector3d(0, 0, 0.04)).norm(), 1e-15);
  // The spacer's sphere, on the proximal link through the fixed spacer joint.
  EXPECT_EQ(a[2].link, 1);
  EXPECT_EQ(a[2].p_La, a[2].p_Lb);
  EXPECT_LT((a[2].p_La - Eigen::Vector3d(0, 0, 0.04)).norm(), 1e-15);
  EXPECT_EQ(a[2].radius, 0.007);
  // The distal cylinder and the tip link's sphere, at the fingertip.
  EXPECT_EQ(a[3].link, 2);
  EXPECT_LT((a[3].p_Lb - Eigen::Vector3d(0, 0, 0.03)).norm(), 1e-15);
  EXPECT_EQ(a[4].link, 2);
  EXPECT_LT((a[4].p_La - hand.finger(0).p_LT).norm(), 1e-15);
  EXPECT_EQ(a[4].radius, 0.006);
  ASSERT_EQ(hand.finger(1).capsules.size(), 2u);
  EXPECT_EQ(hand.finger(1).capsules[1].radius, 0.006);
}

TEST(UrdfHandTest, FingertipsAtHandComputedConfigurations) {
  const HandModel hand = LoadHandFile(kHandsDir + "two_finger_hand.yaml");
  const auto tip = [&](int finger, const Eigen::VectorXd& q) {
    return FingertipPosition(hand, finger, q);
  };
  // Finger a: base (0.03, 0, 0.1) facing -x; 1 + 4 + 0.2 + 3 cm tall.
  EXPECT_LT((tip(0, Eigen::Vector3d(0, 0, 0)) - Eigen::Vector3d(0.03, 0, 0.182)).norm(), 1e-12);
  // Proximal 90 deg: the 7.2 cm above the proximal joint lie along -x.
  EXPECT_LT((tip(0, Eigen::Vector3d(0, kPi / 2, 0)) - Eigen::Vector3d(-0.042, 0, 0.11)).norm(),
            1e-12);
  // Distal 90 deg about the spacer's x, which is the proximal link's y: 3 cm along -x.
  EXPECT_LT((tip(0, Eigen::Vector3d(0, 0, kPi / 2)) - Eigen::Vector3d(0.0, 0, 0.152)).norm(),
            1e-12);
  // Finger b: tip point 2 cm up the 3 cm link (the tip offset points down it).
  EXPECT_LT((tip(1, Eigen::Vector2d(0, 0)) - Eigen::Vector3d(-0.03, 0, 0.17)).norm(), 1e-12);
  EXPECT_LT((tip(1, Eigen::Vector2d(kPi / 2, 0)) - Eigen::Vector3d(0.04, 0, 0.1)).norm(), 1e-12);
  EXPECT_LT((tip(1, Eigen::Vector2d(0, kPi / 2)) - Eigen::Vector3d(-0.01, 0, 0.15)).norm(), 1e-12);
}

// Expects `a` and `b` to be the same hand: the same palm, fingers (names, joint limits,
// fingertip radius and length, capsules) and forward kinematics (fingertips and capsule
// ends within 1e-12 m) at `trials` random joint vectors per finger within the limits.
void ExpectSameHand(const HandModel& a, const HandModel& b, std::uint64_t seed, int trials) {
  ASSERT_EQ(a.num_fingers(), b.num_fingers());
  EXPECT_TRUE(a.X_WH().isApprox(b.X_WH(), 1e-15));
  EXPECT_TRUE(a.palm().X_HBox.isApprox(b.palm().X_HBox, 1e-15));
  EXPECT_EQ(a.palm().size, b.palm().size);
  RandomGenerator rng(seed);
  FingerData data_a, data_b;
  for (int i = 0; i < a.num_fingers(); ++i) {
    SCOPED_TRACE(a.finger(i).name);
    EXPECT_EQ(a.finger(i).name, b.finger(i).name);
    ASSERT_EQ(a.num_joints(i), b.num_joints(i));
    EXPECT_EQ(a.LowerLimits(i), b.LowerLimits(i));
    EXPECT_EQ(a.UpperLimits(i), b.UpperLimits(i));
    EXPECT_EQ(a.finger(i).tip_radius, b.finger(i).tip_radius);
    EXPECT_EQ(a.finger(i).tip_length, b.finger(i).tip_length);
    const std::vector<Capsule>& capsules = a.finger(i).capsules;
    ASSERT_EQ(capsules.size(), b.finger(i).capsules.size());
    const FingerJointVector lower = a.LowerLimits(i);
    const FingerJointVector upper = a.UpperLimits(i);
    for (int trial = 0; trial < trials; ++trial) {
      Eigen::VectorXd q(a.num_joints(i));
      for (int k = 0; k < q.size(); ++k) q[k] = rng.Uniform(lower[k], upper[k]);
      UpdateFingerKinematics(a, i, q, &data_a);
      UpdateFingerKinematics(b, i, q, &data_b);
      EXPECT_LT((data_a.p_WT - data_b.p_WT).norm(), 1e-12);
      for (std::size_t c = 0; c < capsules.size(); ++c) {
        const Capsule& other = b.finger(i).capsules[c];
        EXPECT_EQ(capsules[c].link, other.link);
        EXPECT_EQ(capsules[c].radius, other.radius);
        EXPECT_EQ(capsules[c].is_tip, other.is_tip);
        const Eigen::Isometry3d& X_WL_a = data_a.X_WL[capsules[c].link];
        const Eigen::Isometry3d& X_WL_b = data_b.X_WL[other.link];
        EXPECT_LT((X_WL_a * capsules[c].p_La - X_WL_b * other.p_La).norm(), 1e-12);
        EXPECT_LT((X_WL_a * capsules[c].p_Lb - X_WL_b * other.p_Lb).norm(), 1e-12);
      }
    }
  }
}

TEST(UrdfHandTest, SameHandInNativeYamlGivesTheSameKinematics) {
  ExpectSameHand(LoadHandFile(kHandsDir + "two_finger_hand.yaml"),
                 LoadHandFile(kHandsDir + "two_finger_hand_native.yaml"), 31415, 50);
}

// configs/hands/allegro_like.yaml (native) and allegro_like_urdf.yaml (URDF-reference) are
// the same Allegro-Hand-V4-like hand: the same fingers, limits, tips, palm and capsules, and
// the same forward kinematics at random joint vectors.
TEST(UrdfHandTest, AllegroLikeHandIsTheSameInBothFormats) {
  const std::string dir = DEXPLAN_SOURCE_DIR "/configs/hands/";
  const HandModel native = LoadHandFile(dir + "allegro_like.yaml");
  const HandModel urdf = LoadHandFile(dir + "allegro_like_urdf.yaml");
  EXPECT_EQ(native.name(), urdf.name());
  ASSERT_EQ(native.num_fingers(), 4);
  for (int i = 0; i < native.num_fingers(); ++i) {
    EXPECT_EQ(native.num_joints(i), 4);
    EXPECT_EQ(native.finger(i).tip_radius, 0.012);  // the published 12 mm fingertip
    ASSERT_FALSE(native.finger(i).capsules.empty());
    EXPECT_TRUE(native.finger(i).capsules.back().is_tip);
  }
  ExpectSameHand(native, urdf, 2718, 100);
  // The published lengths, by hand. Straight, the middle finger lies along world +x from the
  // top of the palm (its base 12 mm below the palm face z = 0): its sphere's centre is
  // 16.4 + 54.0 + 38.4 + (38.7 - 12) mm out. A straight thumb lies along its rotation axis, so
  // joint 0 does not move its tip: 10 + 17.7 + 51.4 + (54.3 - 12) = 121.4 mm from its base
  // (-18.2, 19.3, -46.0) mm in the palm frame, along (-cos 30 deg, 0, -sin 30 deg) there.
  for (const HandModel* hand : {&native, &urdf}) {
    EXPECT_LT((FingertipPosition(*hand, 1, Eigen::Vector4d::Zero()) -
               Eigen::Vector3d(0.1355, 0, -0.012)).norm(), 1e-12);
    const Eigen::Vector3d p_HT = Eigen::Vector3d(-0.0182, 0.0193, -0.046) +
                                 0.1214 * Eigen::Vector3d(-std::sqrt(3.0) / 2, 0, -0.5);
    const Eigen::Vector3d p_WT = hand->X_WH() * p_HT;
    for (double q0 : {0.363, 1.0, 1.496}) {
      EXPECT_LT((FingertipPosition(*hand, 3, Eigen::Vector4d(q0, 0, 0, 0)) - p_WT).norm(), 1e-12);
    }
  }
}

TEST(UrdfHandTest, LoadHandFromUrdfDirectly) {
  const HandModel hand = LoadHandFromUrdf(kHandsDir + "two_finger_hand.urdf", "",
                                          {{"b", "b_link2", Eigen::Vector3d(0, 0, 0.01), 0.0}});
  EXPECT_EQ(hand.name(), "two_finger_test_hand");  // the URDF robot's name
  ASSERT_EQ(hand.num_fingers(), 1);
  EXPECT_EQ(hand.num_joints(0), 2);
  EXPECT_EQ(hand.palm().size, Eigen::Vector3d(0.1, 0.08, 0.02));
  EXPECT_TRUE(hand.X_WH().isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_LT(
      (FingertipPosition(hand, 0, Eigen::Vector2d(0, 0)) - Eigen::Vector3d(-0.03, 0, 0.06)).norm(),
      1e-12);
}

TEST(UrdfHandTest, YamlPalmOverridesTheUrdfPalm) {
  const std::string text = R"(urdf: two_finger_hand.urdf
palm: {box: {center: [0, 0, -0.02], size: [0.2, 0.2, 0.04]}}
fingers:
  - {name: a, tip_link: a_tip}
)";
  const HandModel hand = LoadText(text, kHandsDir + "inline.yaml");
  EXPECT_EQ(hand.palm().size, Eigen::Vector3d(0.2, 0.2, 0.04));
  EXPECT_EQ(hand.palm().X_HBox.translation(), Eigen::Vector3d(0, 0, -0.02));
  EXPECT_EQ(hand.name(), "two_finger_test_hand");
}

TEST(UrdfHandTest, ErrorsNameTheFiles) {
  const std::string yaml = kHandsDir + "inline.yaml";
  const std::string urdf = kHandsDir + "two_finger_hand.urdf";
  const auto load = [&](const std::string& fingers, const std::string& extra = "") {
    return InputErrorMessage(
        [&] { LoadText("urdf: two_finger_hand.urdf\n" + extra + "fingers:\n" + fingers, yaml); });
  };
  EXPECT_THAT(
      load("  - {name: a, tip_link: nope}\n"),
      HasSubstr(yaml + ":3: fingers[0].tip_link: in " + urdf + ": tip link 'nope' does not exist"));
  EXPECT_THAT(load("  - {name: b, tip_link: b_tip}\n", "root_link: a_knuckle\n"),
              HasSubstr("root link 'a_knuckle' is not an ancestor of tip link 'b_tip'"));
  EXPECT_THAT(load("  - {name: b, tip_link: b_tip}\n", "root_link: nope\n"),
              HasSubstr(yaml + ":1: urdf: " + urdf + ": root link 'nope' does not exist"));
  EXPECT_THAT(load("  - {name: a, tip_link: a_tip}\n  - {name: a2, tip_link: a_distal_link}\n"),
              HasSubstr("fingers[1].tip_link: in " + urdf +
                        ": joint 'a_abduction' is also in the chain of another finger"));
  EXPECT_THAT(load("  - {name: p, tip_link: palm}\n"),
              HasSubstr("no revolute or continuous joint"));
  EXPECT_THAT(load("  - {name: a, tip_link: a_tip, tip_ofset: [0, 0, 1]}\n"),
              HasSubstr(yaml + ":3: fingers[0].tip_ofset: unknown key 'tip_ofset'"));
  EXPECT_THAT(load("  - {name: a, tip_link: a_tip}\n  - {name: a, tip_link: b_tip}\n"),
              HasSubstr("fingers[1].name: expected a finger name not used by another finger"));
  EXPECT_THAT(load("  - {name: a, tip_link: a_tip, tip_length: -1}\n"),
              HasSubstr("fingers[0].tip_length: expected a finite number >= 0"));
  EXPECT_THAT(load("  - {name: a}\n"), HasSubstr("fingers[0].tip_link: missing required key"));
  EXPECT_THAT(load("  - {name: a, tip_link: a_tip}\n", "palm: {pose: {}}\n"),
              HasSubstr("palm.pose: unknown key 'pose'"));
}

TEST(UrdfHandTest, RoundFingertips) {
  const std::string yaml = kHandsDir + "inline.yaml";
  const auto load = [&](const std::string& finger_a) {
    return LoadText("urdf: two_finger_hand.urdf\nfingers:\n" + finger_a +
                        "  - {name: b, tip_link: b_tip}\n",
                    yaml);
  };
  // A radius for the tip offset's point.
  const HandModel given = load("  - {name: a, tip_link: a_tip, tip_offset: [0, 0, -0.002], tip_radius: 0.004}\n");
  EXPECT_EQ(given.finger(0).tip_radius, 0.004);
  EXPECT_LT((given.finger(0).p_LT - Eigen::Vector3d(0, 0, 0.028)).norm(), 1e-15);
  EXPECT_EQ(given.finger(1).tip_radius, 0.0);
  // `sphere`: the tip link's sphere (6 mm, at the tip link's origin, 3 cm up the distal link)
  // is the fingertip, and replaces the capsule it would otherwise have become.
  const HandModel sharp = load("  - {name: a, tip_link: a_tip}\n");
  const HandModel round = load("  - {name: a, tip_link: a_tip, tip_radius: sphere}\n");
  const FingerModel& a = round.finger(0);
  EXPECT_EQ(a.tip_radius, 0.006);
  EXPECT_LT((a.p_LT - Eigen::Vector3d(0, 0, 0.03)).norm(), 1e-15);
  ASSERT_EQ(a.capsules.size(), sharp.finger(0).capsules.size());
  EXPECT_TRUE(a.capsules.back().is_tip);
  EXPECT_EQ(std::count_if(a.capsules.begin(), a.capsules.end(),
                          [](const Capsule& c) { return c.p_La == c.p_Lb && c.radius == 0.006; }),
            1);
  const auto error = [&](const std::string& finger_a) {
    return InputErrorMessage([&] { load(finger_a); });
  };
  EXPECT_THAT(error("  - {name: a, tip_link: a_distal_link, tip_radius: sphere}\n"),
              HasSubstr("tip link 'a_distal_link' has no sphere collision element"));
  EXPECT_THAT(error("  - {name: a, tip_link: a_tip, tip_offset: [0, 0, 0], tip_radius: sphere}\n"),
              HasSubstr("fingers[0].tip_radius: expected a number"));
  EXPECT_THAT(error("  - {name: a, tip_link: a_tip, tip_radius: -1}\n"),
              HasSubstr("fingers[0].tip_radius: expected a finite number >= 0"));
}

TEST(UrdfHandTest, UnsupportedJointType) {
  const std::string urdf = kHandsDir + "prismatic_hand.urdf";
  const std::string message =
      InputErrorMessage([&] { LoadHandFile(kHandsDir + "prismatic_hand.yaml"); });
  EXPECT_THAT(message, StartsWith(kHandsDir + "prismatic_hand.yaml:4: fingers[0].tip_link"));
  EXPECT_THAT(message, HasSubstr(urdf));
  EXPECT_THAT(message, HasSubstr("joint 'f_slide' has type prismatic: unsupported joint type"));
  EXPECT_THAT(InputErrorMessage([&] {
                LoadHandFromUrdf(urdf, "", {{"f", "f_tip", Eigen::Vector3d::Zero(), 0.0}});
              }),
              HasSubstr(urdf + ": finger 'f': joint 'f_slide' has type prismatic"));
}

TEST(UrdfHandTest, UnsupportedGeometry) {
  const std::string urdf = kHandsDir + "box_link_hand.urdf";
  EXPECT_THAT(
      InputErrorMessage([&] {
        LoadHandFromUrdf(urdf, "", {{"f", "f_link1", Eigen::Vector3d::Zero(), 0.0}});
      }),
      HasSubstr(urdf + ": finger 'f': link 'f_link1': box collision geometry is not supported"));
  // A cylinder on the root link cannot be the palm.
  EXPECT_THAT(InputErrorMessage([&] {
                LoadHandFromUrdf(kHandsDir + "two_finger_hand.urdf", "a_knuckle",
                                 {{"a", "a_tip", Eigen::Vector3d::Zero(), 0.0}});
              }),
              HasSubstr("root link 'a_knuckle': expected a box collision (the palm), got a "
                        "cylinder"));
}

TEST(UrdfHandTest, MissingOrInvalidUrdfFile) {
  const std::string message =
      InputErrorMessage([&] { LoadHandFile(kHandsDir + "missing_urdf.yaml"); });
  EXPECT_THAT(message, StartsWith(kHandsDir + "missing_urdf.yaml:2: urdf: "));
  EXPECT_THAT(message, HasSubstr(kHandsDir + "no_such_hand.urdf: cannot open file"));
  // A file that exists but is not URDF (this YAML file).
  EXPECT_THAT(InputErrorMessage([&] {
                LoadHandFromUrdf(kHandsDir + "missing_urdf.yaml", "",
                                 {{"f", "f", Eigen::Vector3d::Zero(), 0.0}});
              }),
              HasSubstr(kHandsDir + "missing_urdf.yaml: invalid URDF"));
}

TEST(HandLoaderTest, ShadowLikeHandHasThePublishedDimensions) {
  // configs/hands/shadow_like.yaml against the Shadow Dexterous Hand's published figures:
  // five fingers; J1 coupled to J2; 20 mm fingertip spheres; links 45, 25 and 26 mm, the
  // last ending in the sphere, so the sphere's centre is 45 + 25 + (26 - 10) mm from J3.
  const HandModel hand = LoadHandFile(DEXPLAN_SOURCE_DIR "/configs/hands/shadow_like.yaml");
  ASSERT_EQ(hand.num_fingers(), 5);
  for (const char* name : {"first", "middle", "ring", "little"}) {
    SCOPED_TRACE(name);
    const int i = hand.FindFinger(name);
    ASSERT_GE(i, 0);
    const FingerModel& finger = hand.finger(i);
    ASSERT_EQ(finger.num_links(), 4);  // J4, J3, J2, J1
    EXPECT_EQ(finger.num_links() - finger.num_joints(), 1);
    EXPECT_EQ(finger.joints[3].mimic, 2);  // J1 follows J2 ...
    EXPECT_EQ(finger.joints[3].mimic_multiplier, 1.0);  // ... 1:1
    EXPECT_EQ(finger.tip_radius, 0.010);
    FingerData data;
    UpdateFingerKinematics(hand, i, Eigen::VectorXd::Zero(finger.num_joints()), &data);
    const Eigen::Vector3d p_J3T = data.p_WT - data.p_WJ[1];
    EXPECT_NEAR(p_J3T.norm(), 0.045 + 0.025 + 0.016, 1e-12);
    // Straight: along the proximal link.
    EXPECT_NEAR(p_J3T.normalized().dot((data.p_WJ[2] - data.p_WJ[1]).normalized()), 1.0, 1e-12);
  }
  const int thumb = hand.FindFinger("thumb");
  ASSERT_GE(thumb, 0);
  EXPECT_EQ(hand.finger(thumb).num_links(), 5);  // TH5 ... TH1, ...
  EXPECT_EQ(hand.num_joints(thumb), 5);          // ... all independent
  EXPECT_EQ(hand.finger(thumb).tip_radius, 0.010);
}

}  // namespace
}  // namespace dexplan
