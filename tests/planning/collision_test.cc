// SPDX-License-Identifier: BSD-3-Clause
#include "planning/collision.h"

#include <gtest/gtest.h>

#include "core/problem.h"
#include "core/random.h"
#include "core/se3.h"
#include "solvers/finger_ik.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::kDeg;

class CollisionTest : public ::testing::Test {
 protected:
  CollisionTest()
      : problem_(test::SeedProblem("sphere_reorientation")),
        world_(problem_.hand, problem_.object),
        data_(problem_.hand) {}

  const HandModel& hand() const { return problem_.hand; }
  int Finger(const char* name) const { return hand().FindFinger(name); }

  // Sets finger `f` to joint angles in degrees.
  void SetFinger(int f, double abduction_deg, double proximal_deg, double distal_deg,
                 bool grasping = false) {
    UpdateFingerKinematics(hand(), f,
                           Eigen::Vector3d(abduction_deg, proximal_deg, distal_deg) * kDeg,
                           &data_.fingers[f]);
    world_.SetFinger(f, data_.fingers[f], grasping);
  }
  void AllStraight(double z_object = 0.085) {
    world_.SetObjectPose(MakePose({0, 0, z_object}, {0, 0, 0}));
    for (int f = 0; f < hand().num_fingers(); ++f) SetFinger(f, 0, 0, 0);
  }
  // The start grasp of the sphere task: joint angles found by IK (see the problem file).
  void SphereStartGrasp(bool grasping) {
    world_.SetObjectPose(problem_.X_WO_start);
    for (int f = 0; f < hand().num_fingers(); ++f) SetFinger(f, 0, -24.55, 96.2, grasping);
  }

  Problem problem_;
  CollisionWorld world_;
  HandData data_;
};

TEST_F(CollisionTest, StraightFingersAroundTheSphereAreFree) {
  AllStraight();
  EXPECT_FALSE(world_.CheckCollision().in_collision);
  // The finger axes are 5 cm from the sphere's centre; the distal links span the sphere's
  // equator height: 5 - 3.5 (radius) - 0.8 (distal radius) = 0.7 cm, plus up to the mesh's
  // chord error (the mesh lies inside the true sphere), minus the links' safety margin.
  constexpr double kMargin = CollisionWorld::kDefaultLinkMargin;
  const DistanceReport to_object = world_.FingerObjectDistance(Finger("east"));
  EXPECT_NEAR(to_object.distance, 0.007 - kMargin, 2e-4);
  EXPECT_EQ(to_object.b.type, BodyId::Type::kObject);
  // The proximal links' round ends are 1.5 - 0.9 = 0.6 cm above the palm: a tie with the
  // object, so the overall minimum is 0.6 cm too.
  EXPECT_NEAR(world_.MinimumDistance().distance, 0.006 - 2.0 * kMargin, 2e-4);  // both inflated
  EXPECT_GT(world_.stats().queries, 0);
}

TEST_F(CollisionTest, ObjectSunkIntoThePalmCollidesWithThePalm) {
  AllStraight(0.03);  // sphere bottom 5 mm below the palm top
  const CollisionReport r = world_.CheckCollision();
  ASSERT_TRUE(r.in_collision);
  EXPECT_EQ(DescribeBody(hand(), r.a) + "|" + DescribeBody(hand(), r.b), "object|palm");
}

TEST_F(CollisionTest, FingersCurledTowardsEachOtherCollide) {
  AllStraight(0.2);  // object out of the way
  // East alone at proximal 90 deg lies horizontally at 1.5 cm height; its capsule ends at
  // x = -0.04, 1 mm short of the straight west finger (radius 0.9 cm at x = -0.05): free.
  SetFinger(Finger("east"), 0, 90, 0);
  EXPECT_FALSE(world_.CheckCollision().in_collision);
  // West curled the same way lies on the same line: the two overlap.
  SetFinger(Finger("west"), 0, 90, 0);
  const CollisionReport r = world_.CheckCollision();
  ASSERT_TRUE(r.in_collision);
  EXPECT_EQ(DescribeBody(hand(), r.a).substr(0, 4), "east");
  EXPECT_EQ(DescribeBody(hand(), r.b).substr(0, 4), "west");
  // The same check restricted to the west finger's pairs finds it too, the north finger's
  // does not.
  EXPECT_TRUE(world_.CheckFinger(Finger("west")).in_collision);
  EXPECT_FALSE(world_.CheckFinger(Finger("north")).in_collision);
}

TEST_F(CollisionTest, FingerDrivenIntoThePalmHitsThePalm) {
  AllStraight(0.2);
  // Proximal 90 and distal 110 deg: the distal link points down into the palm.
  SetFinger(Finger("north"), 0, 90, 110);
  const CollisionReport r = world_.CheckCollision();
  ASSERT_TRUE(r.in_collision);
  EXPECT_EQ(DescribeBody(hand(), r.a), "north link 2");
  EXPECT_EQ(DescribeBody(hand(), r.b), "palm");
}

TEST_F(CollisionTest, GraspingTipIsExcludedOnlyWhileGrasping) {
  SphereStartGrasp(/*grasping=*/true);
  EXPECT_FALSE(world_.CheckCollision().in_collision);
  // The same fingers, not grasping: their tips touch the sphere.
  SphereStartGrasp(/*grasping=*/false);
  const CollisionReport r = world_.CheckCollision();
  ASSERT_TRUE(r.in_collision);
  EXPECT_EQ(r.b.type, BodyId::Type::kObject);
  EXPECT_EQ(hand().finger(r.a.finger).capsules[r.a.capsule].link, 2);
}

TEST_F(CollisionTest, ExclusionDoesNotHideTheRestOfTheFinger) {
  // A grasping finger whose middle passes through the object still collides: put the
  // object where the east finger's proximal link is.
  world_.SetObjectPose(MakePose({0.05, 0, 0.06}, {0, 0, 0}));
  for (int f = 0; f < hand().num_fingers(); ++f) SetFinger(f, 0, 0, 0, /*grasping=*/true);
  const CollisionReport r = world_.CheckCollision();
  ASSERT_TRUE(r.in_collision);
  EXPECT_EQ(DescribeBody(hand(), r.a).substr(0, 4), "east");
  EXPECT_EQ(r.b.type, BodyId::Type::kObject);
}

// Segment-segment distance by dense sampling: an implementation independent of FCL.
double SampledSegmentDistance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                              const Eigen::Vector3d& b0, const Eigen::Vector3d& b1) {
  double best = 1e9;
  constexpr int kN = 400;
  for (int i = 0; i <= kN; ++i) {
    const Eigen::Vector3d p = a0 + (a1 - a0) * (static_cast<double>(i) / kN);
    // Closest point on segment b to p, exactly.
    const Eigen::Vector3d ab = b1 - b0;
    const double t = std::clamp((p - b0).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (b0 + t * ab)).norm());
  }
  return best;
}

TEST_F(CollisionTest, LinkLinkDistanceMatchesAnIndependentComputation) {
  RandomGenerator rng(17);
  const int east = Finger("east");
  const int north = Finger("north");
  world_.SetObjectPose(MakePose({0, 0, 0.5}, {0, 0, 0}));  // far away
  int compared = 0;
  for (int trial = 0; trial < 2000 && compared < 40; ++trial) {
    for (int f = 0; f < hand().num_fingers(); ++f) {
      const bool moving = f == east || f == north;
      SetFinger(f, moving ? rng.Uniform(-30, 30) : 0, moving ? rng.Uniform(-30, 90) : -30,
                moving ? rng.Uniform(0, 110) : 0);
    }
    const DistanceReport d = world_.MinimumDistance();
    if (d.a.type != BodyId::Type::kLink || d.b.type != BodyId::Type::kLink) continue;
    if (d.distance < 1e-3) continue;  // signed distance of penetrating pairs is an estimate
    const Capsule& ca = hand().finger(d.a.finger).capsules[d.a.capsule];
    const Capsule& cb = hand().finger(d.b.finger).capsules[d.b.capsule];
    const Eigen::Isometry3d& X_WA = data_.fingers[d.a.finger].X_WL[ca.link];
    const Eigen::Isometry3d& X_WB = data_.fingers[d.b.finger].X_WL[cb.link];
    const Eigen::Vector3d a0 = X_WA * ca.p_La, a1 = X_WA * ca.p_Lb;
    const Eigen::Vector3d b0 = X_WB * cb.p_La, b1 = X_WB * cb.p_Lb;
    // Both capsules carry the world's safety margin.
    const double expected = SampledSegmentDistance(a0, a1, b0, b1) - ca.radius - cb.radius -
                            2.0 * CollisionWorld::kDefaultLinkMargin;
    EXPECT_NEAR(d.distance, expected, 2e-4) << DescribeBody(hand(), d.a) << " / "
                                            << DescribeBody(hand(), d.b);
    ++compared;
  }
  EXPECT_GE(compared, 20);
}

TEST_F(CollisionTest, FingerObjectDistanceExcludesTheTipWhenGrasping) {
  SphereStartGrasp(/*grasping=*/true);
  const int east = Finger("east");
  const DistanceReport grasping = world_.FingerObjectDistance(east);
  // From the IK check of the problem file: 7 mm outside the fingertip stretch.
  EXPECT_GT(grasping.distance, 0.004);
  SphereStartGrasp(/*grasping=*/false);
  EXPECT_LT(world_.FingerObjectDistance(east).distance, 1e-3);
}

// The round-tipped seed hand on the sphere: each fingertip sphere resting on its start
// contact (IK to the sphere's centre, one radius out along the contact normal).
class RoundTipCollisionTest : public ::testing::Test {
 protected:
  RoundTipCollisionTest()
      : problem_(LoadProblem(DEXPLAN_SOURCE_DIR
                             "/tests/data/problems/sphere_reorientation_round_tips.yaml")),
        world_(problem_.hand, problem_.object),
        data_(problem_.hand) {}

  // Places the object at X_WO and every finger on its start contact (at the start pose).
  void Place(const Eigen::Isometry3d& X_WO, bool grasping) {
    world_.SetObjectPose(X_WO);
    for (const Contact& c : problem_.start_grasp.contacts) {
      FastFingerIk ik(problem_.hand, c.finger);
      const Eigen::Vector3d target =
          problem_.X_WO_start * problem_.hand.finger(c.finger).TipCentreAt(c.point.p_OS, c.point.n_O);
      const FingerIkResult r = ik.Solve(target, problem_.hand.MidConfiguration(c.finger));
      ASSERT_EQ(r.status, SolverStatus::kSuccess);
      UpdateFingerKinematics(problem_.hand, c.finger, r.q, &data_.fingers[c.finger]);
      world_.SetFinger(c.finger, data_.fingers[c.finger], grasping);
    }
  }

  Problem problem_;
  CollisionWorld world_;
  HandData data_;
};

TEST_F(RoundTipCollisionTest, TipSphereTouchesItsContactButMayNotPenetrate) {
  ASSERT_GT(problem_.hand.finger(0).tip_radius, 0.0);
  Place(problem_.X_WO_start, /*grasping=*/true);
  EXPECT_FALSE(world_.CheckCollision().in_collision);
  // Not grasping, the same tips touch the ball.
  Place(problem_.X_WO_start, /*grasping=*/false);
  EXPECT_TRUE(world_.CheckCollision().in_collision);
  // The ball moved 1 mm towards the east fingertip: the tip sphere reaches 1 mm into it.
  const int east = problem_.hand.FindFinger("east");
  const Contact& contact = problem_.start_grasp.contacts[east];
  Eigen::Isometry3d X_WO = problem_.X_WO_start;
  X_WO.translation() += 1e-3 * (problem_.X_WO_start.linear() * contact.point.n_O);
  Place(X_WO, /*grasping=*/true);
  world_.SetObjectPose(X_WO);
  const CollisionReport report = world_.CheckFinger(east);
  ASSERT_TRUE(report.in_collision);
  EXPECT_EQ(DescribeBody(problem_.hand, report.a), "east tip");
  EXPECT_EQ(report.b.type, BodyId::Type::kObject);
  // 0.05 mm is within the contact allowance.
  X_WO = problem_.X_WO_start;
  X_WO.translation() += 5e-5 * (problem_.X_WO_start.linear() * contact.point.n_O);
  world_.SetObjectPose(X_WO);
  EXPECT_FALSE(world_.CheckFinger(east).in_collision);
}

}  // namespace
}  // namespace dexplan
