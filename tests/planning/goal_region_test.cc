// SPDX-License-Identifier: BSD-3-Clause
// Goals as people state them (docs/problem-format.md, "Goals"): a goal without a grasp (any
// valid grasp at the goal pose) and a goal region (tolerances, a free axis). The planner
// samples goal configurations; the validator accepts any final grasp and any final pose
// inside the region, and nothing else.
#include <cmath>

#include <gtest/gtest.h>

#include "core/se3.h"
#include "planning/dmp_planner.h"
#include "planning/node_sampler.h"
#include "planning/plan_validator.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::SeedProblem;

using test::ScaledLimit;

constexpr double kDeg = M_PI / 180.0;

TEST(GoalSamplingTest, GoalPosesLieInTheRegion) {
  Problem problem = SeedProblem("sphere_reorientation");
  problem.goal_region.position_tolerance = 0.004;
  problem.goal_region.orientation_tolerance = 10.0 * kDeg;
  problem.goal_region.free_axis = Eigen::Vector3d::UnitZ();
  RandomGenerator rng(5);
  double largest_twist = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d X = SampleGoalPose(problem, &rng);
    EXPECT_LE((X.translation() - problem.X_WO_goal.translation()).norm(), 0.004 + 1e-12);
    EXPECT_LE(GoalOrientationError(problem.goal_region, problem.X_WO_goal.linear(), X.linear()),
              10.0 * kDeg + 1e-9);
    EXPECT_TRUE(InGoalRegion(problem, X));
    largest_twist = std::max(
        largest_twist, RotationAngle(problem.X_WO_goal.linear().transpose() * X.linear()));
  }
  // The free axis lets the orientation turn far beyond the tolerance.
  EXPECT_GT(largest_twist, 90.0 * kDeg);
  // An exact region is the goal pose itself.
  problem.goal_region = {};
  EXPECT_TRUE(SampleGoalPose(problem, &rng).isApprox(problem.X_WO_goal, 0.0));
}

TEST(GoalSamplingTest, ProjectionAtAFixedPoseReachesTheSurface) {
  Problem problem = SeedProblem("sphere_reorientation");
  problem.goal_grasp.contacts.clear();
  ValidityChecker checker(problem.hand, problem.object);
  GsProjector projector(problem.hand, problem.object);
  GsNodeSampler sampler(problem, {}, &projector, &checker);
  RandomGenerator rng(3);
  int found = 0;
  for (int i = 0; i < 100; ++i) {
    std::optional<ManipulationConfiguration> goal = sampler.SampleGoal(&rng);
    if (!goal) continue;
    ++found;
    // At the goal pose exactly, every finger grasping, every fingertip on its contact,
    // and the whole configuration valid.
    EXPECT_TRUE(goal->X_WO.isApprox(problem.X_WO_goal, 0.0));
    ASSERT_EQ(goal->num_grasping(), problem.hand.num_fingers());
    for (int f = 0; f < problem.hand.num_fingers(); ++f) {
      EXPECT_LT((FingertipPosition(problem.hand, f, goal->q[f]) -
                 goal->X_WO * goal->contacts[f]->p_OS)
                    .norm(),
                ValidityOptions{}.ik_tolerance + 1e-12);
      EXPECT_LT(problem.object.FindClosestPoint(goal->contacts[f]->p_OS).distance, 1e-9);
    }
    ManipulationConfiguration copy = *goal;
    EXPECT_TRUE(checker.Check(&copy).valid());
  }
  EXPECT_GE(found, 10) << "goal samples found of 100";
}

// The seed sphere task without its goal grasp: solved, valid, ending at the goal pose in a
// grasp of its own.
TEST(GoalRegionPlanningTest, SolvesTheSphereWithoutAGoalGrasp) {
  Problem problem = SeedProblem("sphere_reorientation");
  problem.goal_grasp.contacts.clear();
  DmpPlanner planner(problem, {}, 1);
  const PlanResult r = planner.Solve(ScaledLimit(60.0));
  ASSERT_EQ(r.status, PlannerStatus::kSolved) << r.message;
  EXPECT_EQ(r.stats.regrasps_lower_bound, 0);
  const Plan& plan = *r.plan;
  EXPECT_TRUE(plan.steps.back().waypoints.back().X_WO.isApprox(problem.X_WO_goal, 1e-9));
  const PlanValidationReport report = ValidatePlan(problem, plan);
  EXPECT_TRUE(report.passed) << report.failures.front().Describe();
  // The same plan against the problem with its goal grasp fails there unless it happens to
  // end in that grasp: the validator checks the grasp exactly when one is given.
  const Problem with_grasp = SeedProblem("sphere_reorientation");
  const std::vector<std::optional<SurfacePoint>> end = GraspAfter(plan.steps.back());
  bool same = true;
  for (const Contact& c : with_grasp.goal_grasp.contacts) {
    same = same && end[c.finger] && (end[c.finger]->p_OS - c.point.p_OS).norm() < 1e-9;
  }
  EXPECT_EQ(ValidatePlan(with_grasp, plan).passed, same);
}

// The sphere turned by pi about x with 10 degrees of orientation tolerance (and its goal
// grasp): the plan ends inside the region, and the validator rejects it against a region
// too tight for its final pose.
TEST(GoalRegionPlanningTest, SolvesTheSphereIntoAnOrientationRegion) {
  Problem problem = SeedProblem("sphere_reorientation");
  problem.goal_grasp.contacts.clear();
  problem.goal_region.orientation_tolerance = 10.0 * kDeg;
  DmpPlanner planner(problem, {}, 2);
  const PlanResult r = planner.Solve(ScaledLimit(60.0));
  ASSERT_EQ(r.status, PlannerStatus::kSolved) << r.message;
  const Eigen::Isometry3d& X_end = r.plan->steps.back().waypoints.back().X_WO;
  EXPECT_TRUE(InGoalRegion(problem, X_end));
  // The least turn into the region: pi less the tolerance.
  EXPECT_NEAR(r.stats.start_goal_angle, M_PI - 10.0 * kDeg, 1e-9);
  EXPECT_GE(r.stats.rotation_travelled, r.stats.start_goal_angle - 1e-9);
  const PlanValidationReport report = ValidatePlan(problem, *r.plan);
  EXPECT_TRUE(report.passed) << report.failures.front().Describe();
  const double error =
      GoalOrientationError(problem.goal_region, problem.X_WO_goal.linear(), X_end.linear());
  if (error > 1e-3) {
    Problem tight = problem;
    tight.goal_region.orientation_tolerance = 0.5 * error;
    const PlanValidationReport rejected = ValidatePlan(tight, *r.plan);
    ASSERT_FALSE(rejected.passed);
    EXPECT_EQ(rejected.failures.front().check, "goal");
  }
}

// The can of configs/problems/can_upright.yaml stood upright from lying on its side, any
// turn about its own axis, any grasp: the plan ends with the can's axis along world z, its
// centre at the goal position, and passes the validator.
TEST(GoalRegionPlanningTest, StandsTheCanUprightAboutAFreeAxis) {
  const Problem problem = SeedProblem("can_upright");
  ASSERT_TRUE(problem.goal_region.has_free_axis());
  ASSERT_TRUE(problem.goal_grasp.contacts.empty());
  for (std::uint64_t seed : {1, 2}) {
    DmpPlanner planner(problem, {}, seed);
    const PlanResult r = planner.Solve(ScaledLimit(60.0));
    ASSERT_EQ(r.status, PlannerStatus::kSolved) << r.message;
    const Eigen::Isometry3d& X_end = r.plan->steps.back().waypoints.back().X_WO;
    EXPECT_NEAR((X_end.linear() * Eigen::Vector3d::UnitZ()).z(), 1.0, 1e-9);
    // Lying along x to upright: a quarter turn at least, whatever the turn about the axis.
    EXPECT_NEAR(r.stats.start_goal_angle, M_PI / 2, 1e-9);
    EXPECT_LT((X_end.translation() - problem.X_WO_goal.translation()).norm(), 1e-9);
    const PlanValidationReport report = ValidatePlan(problem, *r.plan);
    EXPECT_TRUE(report.passed) << report.failures.front().Describe();
  }
}

}  // namespace
}  // namespace dexplan
