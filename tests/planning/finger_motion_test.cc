// SPDX-License-Identifier: BSD-3-Clause
#include "planning/finger_motion.h"

#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/hand_loader.h"
#include "core/object_model.h"
#include "core/se3.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::kDeg;

FingerJointVector Deg(double a, double b, double c) {
  FingerJointVector q(3);
  q << a * kDeg, b * kDeg, c * kDeg;
  return q;
}

class FingerMotionTest : public ::testing::Test {
 protected:
  FingerMotionTest()
      : hand_(test::FourFingerHand()),
        // A 4 cm cube right in front of the east finger, low over the palm.
        object_("box", MakeBox(Eigen::Vector3d(0.04, 0.04, 0.04))),
        world_(hand_, object_),
        data_(hand_) {
    world_.SetObjectPose(MakePose({0.0, 0, 0.045}, {0, 0, 0}));
    for (int f = 0; f < hand_.num_fingers(); ++f) {
      UpdateFingerKinematics(hand_, f, Deg(0, -30, 0), &data_.fingers[f]);
      world_.SetFinger(f, data_.fingers[f], false);
    }
    east_ = hand_.FindFinger("east");
  }

  // Every configuration along the path, checked at a quarter of the planner's resolution.
  void ExpectPathFree(const FingerMotionResult& r, double resolution) {
    for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
      EXPECT_TRUE(FingerSegmentIsFree(hand_, east_, r.path[i], r.path[i + 1], resolution / 4,
                                      &world_))
          << "segment " << i;
      EXPECT_TRUE(hand_.WithinLimits(east_, r.path[i], 1e-12));
    }
  }

  HandModel hand_;
  ObjectModel object_;
  CollisionWorld world_;
  HandData data_;
  int east_ = -1;
};

TEST_F(FingerMotionTest, StraightSegmentNeedsNoPlanning) {
  const FingerMotionOptions options;
  const FingerMotionResult r =
      PlanFingerMotion(hand_, east_, Deg(0, -30, 0), Deg(10, -20, 10), &world_, 1, options);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_EQ(r.path.size(), 2u);
}

TEST_F(FingerMotionTest, MotionAroundTheObjectSucceedsAndStaysOutside) {
  // From leaning back, to abducted and curled beside the cube (tip at about
  // (-0.015, 0.029, 0.05), past the cube's far side): the straight joint-space segment sweeps
  // the finger through the cube.
  const FingerJointVector q_start = Deg(0, -30, 10);
  const FingerJointVector q_goal = Deg(30, 30, 60);
  const FingerMotionOptions options;
  ASSERT_FALSE(FingerSegmentIsFree(hand_, east_, q_start, q_goal, options.resolution, &world_))
      << "the test needs an obstructed straight segment";
  const FingerMotionResult r =
      PlanFingerMotion(hand_, east_, q_start, q_goal, &world_, 7, options);
  ASSERT_TRUE(r.solved) << r.message;
  EXPECT_GT(r.path.size(), 2u);
  EXPECT_TRUE(r.path.front().isApprox(q_start, 0));
  EXPECT_TRUE(r.path.back().isApprox(q_goal, 0));
  EXPECT_GT(r.collision_checks, 0);
  ExpectPathFree(r, options.resolution);
}

TEST_F(FingerMotionTest, ViasAreTriedInOrderBeforeRrtConnect) {
  const FingerJointVector q_start = Deg(0, -30, 10);
  const FingerJointVector q_goal = Deg(30, 30, 60);
  const FingerMotionOptions options;
  // A detour: abduct while leaning back, then curl beside the cube.
  const FingerJointVector free_via = Deg(30, -30, 10);
  ASSERT_TRUE(FingerSegmentIsFree(hand_, east_, q_start, free_via, options.resolution, &world_) &&
              FingerSegmentIsFree(hand_, east_, free_via, q_goal, options.resolution, &world_))
      << "the test needs a free detour";
  const FingerJointVector outside_limits = Deg(0, -30, 400);
  const FingerJointVector in_palm = Deg(0, 90, 110);
  const FingerMotionResult r = PlanFingerMotion(hand_, east_, q_start, q_goal, &world_, 7, options,
                                                {}, {outside_limits, in_palm, free_via});
  ASSERT_TRUE(r.solved) << r.message;
  ASSERT_EQ(r.path.size(), 3u);
  EXPECT_EQ(r.path[0], q_start);
  EXPECT_EQ(r.path[1], free_via);
  EXPECT_EQ(r.path[2], q_goal);
  ExpectPathFree(r, options.resolution);

  // Without a free via, RRT-Connect plans, and more configurations are checked.
  const FingerMotionResult rrt =
      PlanFingerMotion(hand_, east_, q_start, q_goal, &world_, 7, options, {}, {in_palm});
  ASSERT_TRUE(rrt.solved) << rrt.message;
  EXPECT_NE(rrt.path[1], free_via);
  EXPECT_GT(rrt.collision_checks, r.collision_checks);
}

TEST_F(FingerMotionTest, SameSeedSamePath) {
  const FingerMotionOptions options;
  const FingerMotionResult a =
      PlanFingerMotion(hand_, east_, Deg(0, -30, 10), Deg(30, 30, 60), &world_, 3, options);
  const FingerMotionResult b =
      PlanFingerMotion(hand_, east_, Deg(0, -30, 10), Deg(30, 30, 60), &world_, 3, options);
  ASSERT_TRUE(a.solved && b.solved);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
}

TEST_F(FingerMotionTest, GoalInCollisionFailsWithAReason) {
  // Curled down into the palm.
  const FingerMotionResult r = PlanFingerMotion(hand_, east_, Deg(0, -30, 10),
                                                Deg(0, 90, 110), &world_, 1, {});
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.message, "the goal configuration of the finger motion is in collision");
}

TEST_F(FingerMotionTest, OptionsAreValidated) {
  FingerMotionOptions options;
  options.max_iterations = 0;
  EXPECT_THROW(options.Validate("x"), InputError);
  options = {};
  options.resolution = -1;
  EXPECT_THROW(options.Validate("x"), InputError);
  EXPECT_NO_THROW(FingerMotionOptions{}.Validate("x"));
}

}  // namespace
}  // namespace dexplan
