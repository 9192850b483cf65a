// SPDX-License-Identifier: BSD-3-Clause
#include "planning/validity.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

// Three contacts 120 degrees apart on the unit sphere's equator, their inward normals
// tilted by `tilt` about the vertical (all the same way): the tilt the friction must
// cancel grows with it, so the grasp is force closure up to some tilt that grows with mu.
std::vector<PointContact> TiltedTriangle(double tilt) {
  std::vector<PointContact> contacts;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 3.0;
    const Eigen::Vector3d p(std::cos(a), std::sin(a), 0.0);
    contacts.push_back({p, Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitZ()) * -p});
  }
  return contacts;
}

// The tilt where force closure under `options` is lost (bisection; closure at 0 tilt).
double LargestTilt(const ValidityOptions& options, bool with_margin) {
  ForceClosureWorkspace workspace;
  double lo = 0.0, hi = 1.5;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    const std::vector<PointContact> c = TiltedTriangle(mid);
    const bool fc = with_margin
                        ? TestForceClosureWithMargin(c, options, WrenchScale{}, &workspace).force_closure
                        : TestForceClosure(c, options.contact, WrenchScale{}, &workspace).force_closure;
    (fc ? lo : hi) = mid;
  }
  return lo;
}

TEST(ForceClosureMarginTest, AGraspThatHoldsOnlyAtTheFullFrictionFailsTheMargin) {
  ValidityOptions options;  // mu 0.8, 8 edges, margin 0.1
  ForceClosureWorkspace workspace;
  ASSERT_TRUE(
      TestForceClosure(TiltedTriangle(0.0), options.contact, WrenchScale{}, &workspace)
          .force_closure);
  const double nominal = LargestTilt(options, false);
  const double margin = LargestTilt(options, true);
  // The margin is the stricter test, and it is mu * 0.9 under either cone phase: the tilt
  // it allows is what the plain test allows with mu 0.72, at phase 0 and turned by pi / 8.
  EXPECT_LT(margin, nominal - 0.01);
  ValidityOptions reduced = options;
  reduced.force_closure_margin = 0.0;
  reduced.contact.mu = 0.72;
  const double at_phase_0 = LargestTilt(reduced, false);
  reduced.contact.cone_phase = std::numbers::pi / 8.0;
  const double turned = LargestTilt(reduced, false);
  EXPECT_NEAR(margin, std::min({nominal, at_phase_0, turned}), 1e-12);
  const std::vector<PointContact> between = TiltedTriangle(0.5 * (margin + nominal));
  EXPECT_TRUE(TestForceClosure(between, options.contact, WrenchScale{}, &workspace).force_closure);
  const ForceClosureResult r =
      TestForceClosureWithMargin(between, options, WrenchScale{}, &workspace);
  EXPECT_FALSE(r.force_closure);
  EXPECT_GT(r.d_star, 0.0);  // the model's own LP margin, as reported
  // Margin 0 is the plain test.
  options.force_closure_margin = 0.0;
  EXPECT_TRUE(TestForceClosureWithMargin(between, options, WrenchScale{}, &workspace).force_closure);
  // The checker names the failure.
  ValidityReport report;
  report.failure = ValidityFailure::kForceClosure;
  report.d_star = r.d_star;
  EXPECT_NE(report.Describe(test::FourFingerHand()).find("force_closure_margin"),
            std::string::npos);
}

// The approach angle against the model's own fingertip and joint positions: 0 for a normal
// along the distal link, pi / 2 across it, pi against it.
TEST(ApproachAngleTest, IsTheAngleBetweenTheDistalLinkAndTheInwardNormal) {
  const HandModel hand = test::FourFingerHand();
  FingerJointVector q = FingerJointVector::Zero(hand.num_joints(0));
  q[1] = 0.4;
  q[2] = 0.9;
  FingerData data;
  UpdateFingerKinematics(hand, 0, q, &data);
  const Eigen::Vector3d link = (data.p_WT - data.p_WJ[data.num_joints - 1]).normalized();
  const Eigen::Vector3d across = link.unitOrthogonal();
  const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  SurfacePoint c;
  c.n_O = -link;  // outward normal against the link: head on
  EXPECT_NEAR(ApproachAngle(hand, 0, q, X_WO, c), 0.0, 1e-7);
  c.n_O = across;
  EXPECT_NEAR(ApproachAngle(hand, 0, q, X_WO, c), std::numbers::pi / 2.0, 1e-12);
  c.n_O = link;
  EXPECT_NEAR(ApproachAngle(hand, 0, q, X_WO, c), std::numbers::pi, 1e-7);
  c.n_O = (-link + across).normalized();
  EXPECT_NEAR(ApproachAngle(hand, 0, q, X_WO, c), std::numbers::pi / 4.0, 1e-12);
}

// IkEffort: a single descent is the full IK's first attempt. Where it reaches the target the
// full IK does too (the same joints, unless the descent ended within the check's tolerance
// but outside the IK's, where the restarts look for a closer solution); where it does not,
// the full IK's restarts reach targets that descent missed. Targets are fingertip positions
// of random joints (reachable), each from another random posture, on a 4-joint finger of
// the Allegro-like hand.
TEST(ValidityIkEffortTest, ASingleDescentIsTheFullIksFirstAttempt) {
  const Problem problem = SeedProblem("allegro_ball_horizontal");
  const HandModel& hand = problem.hand;
  ValidityChecker checker(hand, problem.object);
  RandomGenerator rng(7);
  const int f = 0;
  const FingerJointVector lower = hand.LowerLimits(f), upper = hand.UpperLimits(f);
  auto random_joints = [&] {
    FingerJointVector q(lower.size());
    for (int k = 0; k < q.size(); ++k) q[k] = rng.Uniform(lower[k], upper[k]);
    return q;
  };
  int full_solved = 0, single_solved = 0;
  const int trials = 400;
  ManipulationConfiguration config = MakeConfiguration(hand, problem.X_WO_start, Grasp{});
  for (int i = 0; i < trials; ++i) {
    const Eigen::Vector3d p_WT = FingertipPosition(hand, f, random_joints());
    const FingerJointVector warm = random_joints();
    config.q[f] = warm;
    const bool full = checker.SolveFingertip(&config, f, p_WT, IkEffort::kFull).valid();
    const FingerJointVector q_full = config.q[f];
    const double error_full = (FingertipPosition(hand, f, q_full) - p_WT).norm();
    config.q[f] = warm;
    const bool single =
        checker.SolveFingertip(&config, f, p_WT, IkEffort::kSingleDescent).valid();
    full_solved += full;
    single_solved += single;
    if (single) {
      EXPECT_TRUE(full) << "trial " << i;
      const double error_single = (FingertipPosition(hand, f, config.q[f]) - p_WT).norm();
      if (error_single > 1e-9) {
        EXPECT_LE(error_full, error_single) << "trial " << i;
      } else {
        EXPECT_EQ(config.q[f], q_full) << "trial " << i;
      }
    }
  }
  EXPECT_GE(full_solved, trials * 99 / 100);
  EXPECT_LT(single_solved, full_solved);
  EXPECT_GT(single_solved, trials / 2);
  EXPECT_EQ(checker.counters().ik_solves, 2 * trials);
}

TEST(ValidityOptionsTest, RejectsNonsense) {
  ValidityOptions options;
  EXPECT_NO_THROW(options.Validate("v"));
  options.ik_tolerance = 0;
  EXPECT_THROW(options.Validate("v"), InputError);
  options = {};
  options.max_approach_angle = 4.0;
  EXPECT_THROW(options.Validate("v"), InputError);
  for (double margin : {-0.1, 1.0}) {
    options = {};
    options.force_closure_margin = margin;
    EXPECT_THROW(options.Validate("v"), InputError);
  }
  options = {};
  options.contact.cone_phase = std::numeric_limits<double>::infinity();
  EXPECT_THROW(options.Validate("v"), InputError);
}

}  // namespace
}  // namespace dexplan
