// SPDX-License-Identifier: BSD-3-Clause
#include "planning/validity.h"

#include <numbers>

#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/problem.h"
#include "core/se3.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::SeedProblem;

TEST(ValidityTest, SeedTaskStartsAndGoalsAreValid) {
  for (const char* name : {"sphere_reorientation", "box_reorientation", "pencil_inverting"}) {
    SCOPED_TRACE(name);
    const Problem problem = SeedProblem(name);
    ValidityChecker checker(problem.hand, problem.object);
    for (bool goal : {false, true}) {
      ManipulationConfiguration config =
          MakeConfiguration(problem.hand, goal ? problem.X_WO_goal : problem.X_WO_start,
                            goal ? problem.goal_grasp : problem.start_grasp);
      const ValidityReport report = checker.Check(&config);
      EXPECT_TRUE(report.valid()) << (goal ? "goal: " : "start: ")
                                  << report.Describe(problem.hand);
      EXPECT_GT(report.d_star, 0.0);
      // IK put every fingertip on its contact.
      for (int f : config.GraspingFingers()) {
        const Eigen::Vector3d p_WT = FingertipPosition(problem.hand, f, config.q[f]);
        EXPECT_LT((p_WT - config.X_WO * config.contacts[f]->p_OS).norm(), 1e-6);
      }
    }
    EXPECT_GT(checker.counters().ik_solves, 0);
    EXPECT_EQ(checker.counters().fc_tests, 2);
    EXPECT_EQ(checker.counters().collision_checks, 2);
  }
}

class SphereValidityTest : public ::testing::Test {
 protected:
  SphereValidityTest()
      : problem_(SeedProblem("sphere_reorientation")),
        checker_(problem_.hand, problem_.object),
        start_(MakeConfiguration(problem_.hand, problem_.X_WO_start, problem_.start_grasp)) {}
  Problem problem_;
  ValidityChecker checker_;
  ManipulationConfiguration start_;
};

TEST_F(SphereValidityTest, ObjectOutOfReachFailsIk) {
  ManipulationConfiguration config = start_;
  config.X_WO.translation().z() += 0.05;  // 5 cm higher: beyond the fingers' reach
  const ValidityReport report = checker_.Check(&config);
  EXPECT_EQ(report.failure, ValidityFailure::kIk);
  EXPECT_GT(report.residual, 0.005);
  EXPECT_EQ(report.Describe(problem_.hand).substr(0, 4), "ik: ");
}

TEST_F(SphereValidityTest, TwoFingerGraspIsNotForceClosure) {
  ManipulationConfiguration config = start_;
  config.contacts[problem_.hand.FindFinger("north")].reset();
  config.contacts[problem_.hand.FindFinger("south")].reset();
  for (int f : {problem_.hand.FindFinger("north"), problem_.hand.FindFinger("south")}) {
    config.q[f] = Eigen::Vector3d(0, -0.5, 0);  // leaning away
  }
  EXPECT_EQ(checker_.Check(&config).failure, ValidityFailure::kForceClosure);
  // Three fingers spread around the sphere below its centre are force closure.
  ManipulationConfiguration three = start_;
  three.contacts[problem_.hand.FindFinger("north")].reset();
  three.q[problem_.hand.FindFinger("north")] = Eigen::Vector3d(0, -0.5, 0);
  const ValidityReport report = checker_.Check(&three);
  EXPECT_TRUE(report.valid()) << report.Describe(problem_.hand);
}

TEST_F(SphereValidityTest, FreeFingerTouchingTheObjectCollides) {
  ManipulationConfiguration config = start_;
  ASSERT_TRUE(checker_.Check(&config).valid());
  // Make east free but leave it where it was: its tip is on the sphere.
  const int east = problem_.hand.FindFinger("east");
  config.contacts[east].reset();
  const ValidityReport report = checker_.Check(&config);
  EXPECT_EQ(report.failure, ValidityFailure::kCollision);
  EXPECT_TRUE((report.a.type == BodyId::Type::kLink && report.a.finger == east) ||
              (report.b.type == BodyId::Type::kLink && report.b.finger == east));
}

TEST_F(SphereValidityTest, FreeFingerOutsideItsLimitsIsReported) {
  ManipulationConfiguration config = start_;
  const int west = problem_.hand.FindFinger("west");
  config.contacts[west].reset();
  config.q[west] = Eigen::Vector3d(0, 2.0, 0);  // 115 deg > 90 deg
  const ValidityReport report = checker_.Check(&config);
  EXPECT_EQ(report.failure, ValidityFailure::kJointLimits);
  EXPECT_EQ(report.finger, west);
}

TEST(ValidityApproachTest, ContactOnTheFarSideOfThePencilFailsTheApproachCheck) {
  // The north finger presses the pencil's north-west flat. Give it the east finger's spot on
  // the opposite (south-east) flat instead, 12 mm away: reachable, but only through the
  // pencil, which the collision check (blind to the fingertip stretch) would not see.
  const Problem problem = SeedProblem("pencil_inverting");
  ValidityChecker checker(problem.hand, problem.object);
  ManipulationConfiguration config =
      MakeConfiguration(problem.hand, problem.X_WO_start, problem.start_grasp);
  const int north = problem.hand.FindFinger("north");
  const int east = problem.hand.FindFinger("east");
  config.contacts[north] = config.contacts[east];
  config.contacts[east].reset();
  config.q[east] = Eigen::Vector3d(0, -0.5, 0);
  const ValidityReport report = checker.Check(&config);
  EXPECT_EQ(report.failure, ValidityFailure::kApproach) << report.Describe(problem.hand);
  EXPECT_EQ(report.finger, north);
  // With the check disabled the same configuration passes IK and reaches a later check.
  ValidityOptions options;
  options.max_approach_angle = std::numbers::pi;
  ValidityChecker lenient(problem.hand, problem.object, options);
  EXPECT_NE(lenient.Check(&config).failure, ValidityFailure::kApproach);
}

TEST(ValidityOptionsTest, RejectsNonsense) {
  ValidityOptions options;
  EXPECT_NO_THROW(options.Validate("v"));
  options.ik_tolerance = 0;
  EXPECT_THROW(options.Validate("v"), InputError);
  options = {};
  options.max_approach_angle = 4.0;
  EXPECT_THROW(options.Validate("v"), InputError);
}

}  // namespace
}  // namespace dexplan
