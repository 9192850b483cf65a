// SPDX-License-Identifier: BSD-3-Clause
// Issue #6: the DMP planner with hands of five and of three fingers. It relocates one finger
// at a time, so n - 1 fingers hold the object during every regrasp; the contact model
// decides whether that many are enough (force closure needs three point contacts with
// friction, or two soft fingers).
#include <numbers>
#include <set>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "planning/dmp_planner.h"
#include "planning/plan_validator.h"
#include "planning/validity.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::SeedProblem;

// The five-finger problem with three fingers: copies of finger f0 with their bases 120
// degrees apart on the same circle, each touching the sphere where f0's contact is, turned
// with the finger's base (20 degrees below the equator at the start, the same world points
// at the goal), so the grasps are those of the five-finger file with three fingers.
Problem ThreeFingerSphere() {
  Problem problem = SeedProblem("five_finger_sphere");
  const FingerModel& f0 = problem.hand.finger(0);
  const Eigen::Vector3d p_W = problem.X_WO_start * problem.start_grasp.contacts[0].point.p_OS;
  const Eigen::Vector3d c_W = problem.X_WO_start.translation();
  std::vector<FingerModel> fingers;
  Grasp start, goal;
  for (int k = 0; k < 3; ++k) {
    const Eigen::AngleAxisd turn(2.0 * std::numbers::pi * k / 3.0, Eigen::Vector3d::UnitZ());
    FingerModel finger = f0;
    finger.name = fmt::format("f{}", k);
    finger.X_HB = turn * f0.X_HB;
    fingers.push_back(finger);
    // Turned about the vertical through the sphere's centre, which is above the palm centre.
    const Eigen::Vector3d d_W = turn * (p_W - c_W);
    start.contacts.push_back(
        {k, *problem.object.RadialRayCast(problem.X_WO_start.linear().transpose() * d_W)});
    goal.contacts.push_back(
        {k, *problem.object.RadialRayCast(problem.X_WO_goal.linear().transpose() * d_W)});
  }
  problem.name = "three_finger_sphere";
  problem.hand = HandModel("three_finger", problem.hand.X_WH(), problem.hand.palm(), fingers,
                           "test");
  problem.start_grasp = start;
  problem.goal_grasp = goal;
  return problem;
}

// Facts about the regrasps of a plan for `problem`: every regrasp is held by exactly
// `holding` fingers (all but the one that moves), whose contacts are force closure under
// `model`; every finger relocates at least once (each goal contact differs from the
// finger's start contact, and contacts change only by regrasps). Returns the regrasp count.
int ExpectRegraspsHeldBy(const Problem& problem, const Plan& plan, int holding,
                         const ContactModelOptions& model) {
  ValidityOptions options;
  options.contact = model;
  ValidityChecker checker(problem.hand, problem.object, options);
  std::set<int> relocated;
  int regrasps = 0;
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const PlanStep& step = plan.steps[i];
    if (step.type != PlanStep::Type::kRegrasp) continue;
    ++regrasps;
    relocated.insert(step.finger);
    if (static_cast<int>(step.contacts.size()) != problem.hand.num_fingers()) {
      ADD_FAILURE() << "step " << i << ": " << step.contacts.size() << " contact entries";
      continue;
    }
    EXPECT_FALSE(step.contacts[step.finger].has_value()) << "step " << i;
    std::vector<SurfacePoint> held;
    for (const std::optional<SurfacePoint>& contact : step.contacts) {
      if (contact) held.push_back(*contact);
    }
    EXPECT_EQ(static_cast<int>(held.size()), holding) << "step " << i;
    const ValidityReport fc = checker.CheckForceClosure(held);
    EXPECT_TRUE(fc.valid()) << "step " << i << ": " << fc.Describe(problem.hand);
  }
  EXPECT_EQ(static_cast<int>(relocated.size()), problem.hand.num_fingers());
  return regrasps;
}

TEST(FiveFingerTest, EveryFingerGraspsAValidStartAndGoal) {
  const Problem problem = SeedProblem("five_finger_sphere");
  ASSERT_EQ(problem.hand.num_fingers(), 5);
  EXPECT_EQ(problem.start_grasp.contacts.size(), 5u);
  EXPECT_EQ(problem.goal_grasp.contacts.size(), 5u);
  ValidityChecker checker(problem.hand, problem.object);
  ManipulationConfiguration start =
      MakeConfiguration(problem.hand, problem.X_WO_start, problem.start_grasp);
  ManipulationConfiguration goal =
      MakeConfiguration(problem.hand, problem.X_WO_goal, problem.goal_grasp);
  EXPECT_TRUE(checker.Check(&start).valid()) << checker.Check(&start).Describe(problem.hand);
  EXPECT_TRUE(checker.Check(&goal).valid()) << checker.Check(&goal).Describe(problem.hand);
  // Any finger can relocate first: every four of the five start contacts are force closure.
  for (int free = 0; free < 5; ++free) {
    std::vector<SurfacePoint> held;
    for (const Contact& c : problem.start_grasp.contacts) {
      if (c.finger != free) held.push_back(c.point);
    }
    EXPECT_TRUE(checker.CheckForceClosure(held).valid()) << "without finger " << free;
  }
}

TEST(FiveFingerTest, PlansWithFourFingersHoldingDuringEveryRegrasp) {
  const Problem problem = SeedProblem("five_finger_sphere");
  // Seeds 1-5 solve in 0.3-1.2 s on this machine (seed 1: 1.1 s, 16 regrasps).
  DmpPlanner planner(problem, {}, 1);
  Termination termination;
  termination.time_limit = test::Scaled(15.0);  // s
  const PlanResult result = planner.Solve(termination);
  ASSERT_EQ(result.status, PlannerStatus::kSolved) << result.message;
  const PlanValidationReport report = ValidatePlan(problem, *result.plan);
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
  for (const PlanStep& step : result.plan->steps) {
    for (const PlanWaypoint& w : step.waypoints) ASSERT_EQ(w.q.size(), 5u);
  }
  // Point contacts with friction: at least 3 must hold; the planner keeps 4 of 5.
  const int regrasps = ExpectRegraspsHeldBy(problem, *result.plan, 4, ContactModelOptions{});
  EXPECT_GE(regrasps, 1);
  EXPECT_EQ(regrasps, result.plan->num_regrasps());
}

// Soft fingers, mu = 1.2 (rubber), gamma = 5 mm (about 2/3 mu a for a contact patch of radius
// a = 6 mm). Two soft contacts are force closure only if the segment between them lies inside
// both friction cones. With mu = 0.8 (8-edge cone: 36.5 deg inscribed half-angle) the
// three-finger grasps are borderline (contacts 120 degrees apart 20 degrees below the
// equator: 35.5 deg, and one pair fails on the mesh normals): seeds 1-8 solve in 1.2-18.5 s
// or time out (two of eight at 20 s). With mu = 1.2 all eight solve in under 1 s.
ContactModelOptions SoftFingers() {
  ContactModelOptions model;
  model.type = ContactType::kSoftFinger;
  model.mu = 1.2;
  model.torsional_friction = 0.005;
  return model;
}

TEST(ThreeFingerTest, SoftFingersRegraspWithTwoFingersHolding) {
  const Problem problem = ThreeFingerSphere();
  ASSERT_EQ(problem.hand.num_fingers(), 3);
  DmpPlannerOptions options;
  options.validity.contact = SoftFingers();
  DmpPlanner planner(problem, options, 2);
  Termination termination;
  termination.time_limit = test::Scaled(15.0);  // s
  const PlanResult result = planner.Solve(termination);
  ASSERT_EQ(result.status, PlannerStatus::kSolved) << result.message;
  PlanValidationOptions validation;
  validation.contact = SoftFingers();
  const PlanValidationReport report = ValidatePlan(problem, *result.plan, validation);
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
  EXPECT_GE(ExpectRegraspsHeldBy(problem, *result.plan, 2, SoftFingers()), 1);
  // The same plan is invalid with point contacts: two of them cannot resist every wrench.
  PlanValidationOptions point_contacts;
  point_contacts.contact.mu = 1.2;
  EXPECT_TRUE(ValidatePlan(problem, *result.plan, point_contacts).Has("force_closure"));
}

TEST(ThreeFingerTest, PointContactsCannotRegraspWithThreeFingers) {
  // Every finger must relocate (the goal contacts differ from the start's), and a regrasp
  // leaves two point contacts holding, never force closure (rank 5): no plan exists, and the
  // planner says so at once instead of spending its time limit.
  ContactModelOptions point_contacts;
  point_contacts.mu = 1.2;
  const Problem problem = ThreeFingerSphere();
  DmpPlannerOptions options;
  options.validity.contact = point_contacts;
  DmpPlanner planner(problem, options, 2);
  Termination termination;
  termination.time_limit = 2.0;  // s
  const PlanResult result = planner.Solve(termination);
  EXPECT_EQ(result.status, PlannerStatus::kInvalidStart) << result.message;
  EXPECT_EQ(result.message,
            "invalid start: no finger can let go: no 2 of the 3 contacts are force closure");
  EXPECT_EQ(result.stats.samples, 0);
}

}  // namespace
}  // namespace dexplan
