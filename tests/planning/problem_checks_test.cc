// SPDX-License-Identifier: BSD-3-Clause
#include "planning/problem_checks.h"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "grasp/force_closure.h"
#include "grasp/quality.h"
#include "planning/planner.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using ::testing::HasSubstr;

const std::string kProblems = DEXPLAN_SOURCE_DIR "/tests/data/problems/";

std::vector<PointContact> InwardContacts(const Grasp& grasp, int without = -1) {
  std::vector<PointContact> contacts;
  for (const Contact& c : grasp.contacts) {
    if (c.finger != without) contacts.push_back({c.point.p_OS, -c.point.n_O});
  }
  return contacts;
}

TEST(ProblemChecksTest, BoxGraspFromBelowIsForceClosureButNoThreeContactsAre) {
  const Problem problem = LoadProblem(kProblems + "box_no_finger_can_let_go.yaml");
  const ValidityOptions options;
  const WrenchScale scale = WrenchScale::FromObject(problem.object);
  QualityOptions quality;
  quality.compute_eps_linf = false;
  // The grasp tools (LP + rank, and the qhull eps_L1) agree: the four are force closure,
  // every three are not.
  const QualityResult four =
      EvaluateGraspQuality(InwardContacts(problem.start_grasp), options.contact, scale, quality);
  EXPECT_TRUE(four.force_closure);
  EXPECT_GT(four.eps_l1, 0.0);
  for (const Contact& left_out : problem.start_grasp.contacts) {
    SCOPED_TRACE(problem.hand.finger(left_out.finger).name);
    const QualityResult three = EvaluateGraspQuality(
        InwardContacts(problem.start_grasp, left_out.finger), options.contact, scale, quality);
    EXPECT_FALSE(three.force_closure);
    EXPECT_EQ(three.eps_l1, 0.0);
  }
  // And the start is otherwise valid: only the release check rejects it.
  ValidityChecker checker(problem.hand, problem.object);
  ManipulationConfiguration start =
      MakeConfiguration(problem.hand, problem.X_WO_start, problem.start_grasp);
  const ValidityReport report = checker.Check(&start);
  EXPECT_TRUE(report.valid()) << report.Describe(problem.hand);
  const ReleaseReport release = CheckReleasable(problem.object, start, options);
  EXPECT_FALSE(release.any());
  EXPECT_EQ(release.num_contacts, 4);
  for (double d : release.d_star) EXPECT_FALSE(d > options.force_closure.margin_tolerance);
  EXPECT_EQ(release.Describe(problem.hand),
            "no finger can let go: no 3 of the 4 contacts are force closure");
  // It uses its own workspace: the checker's counters do not move.
  EXPECT_EQ(checker.counters().fc_tests, 1);
}

TEST(ProblemChecksTest, EveryFingerOfTheSeedTasksCanLetGo) {
  for (const char* name : {"sphere_reorientation", "box_reorientation", "pencil_inverting"}) {
    SCOPED_TRACE(name);
    const Problem problem = test::SeedProblem(name);
    for (bool goal : {false, true}) {
      const ManipulationConfiguration config =
          MakeConfiguration(problem.hand, goal ? problem.X_WO_goal : problem.X_WO_start,
                            goal ? problem.goal_grasp : problem.start_grasp);
      const ReleaseReport release = CheckReleasable(problem.object, config, ValidityOptions{});
      EXPECT_EQ(release.fingers, (std::vector<int>{0, 1, 2, 3}));
      for (int f : release.fingers) EXPECT_GT(release.d_star[f], 0.0);
      EXPECT_THAT(release.Describe(problem.hand),
                  HasSubstr("east, north, west, south can let go (d* without each: "));
    }
  }
}

// The planner fails at once: no graph, no sample, far below the time limit.
void ExpectRejectedAtOnce(const Problem& problem, PlannerStatus status, const std::string& what) {
  for (const char* planner_name : {"dmp", "classic"}) {
    SCOPED_TRACE(planner_name);
    const std::unique_ptr<Planner> planner =
        MakePlanner(planner_name, problem, DmpPlannerOptions{}, /*seed=*/1);
    Termination termination;
    termination.time_limit = 60.0;
    const PlanResult result = planner->Solve(termination);
    EXPECT_EQ(result.status, status);
    EXPECT_EQ(result.message,
              what + ": no finger can let go: no 3 of the 4 contacts are force closure");
    EXPECT_FALSE(result.plan.has_value());
    EXPECT_EQ(result.stats.nodes, 0);
    EXPECT_EQ(result.stats.samples, 0);
    EXPECT_LT(result.stats.time_total, test::Scaled(1.0));
  }
}

TEST(ProblemChecksTest, PlannerRejectsAStartNoFingerCanLeave) {
  const Problem problem = LoadProblem(kProblems + "box_no_finger_can_let_go.yaml");
  ExpectRejectedAtOnce(problem, PlannerStatus::kInvalidStart, "invalid start");
}

TEST(ProblemChecksTest, PlannerRejectsAGoalNoFingerCanReach) {
  Problem problem = LoadProblem(kProblems + "box_no_finger_can_let_go.yaml");
  std::swap(problem.X_WO_start, problem.X_WO_goal);
  std::swap(problem.start_grasp, problem.goal_grasp);
  ExpectRejectedAtOnce(problem, PlannerStatus::kInvalidGoal, "invalid goal");
}

TEST(ProblemChecksTest, CheckAllPassesTheSeedStart) {
  const Problem problem = test::SeedProblem("sphere_reorientation");
  ValidityChecker checker(problem.hand, problem.object);
  ManipulationConfiguration start =
      MakeConfiguration(problem.hand, problem.X_WO_start, problem.start_grasp);
  const ConfigurationCheckReport report = CheckAll(&checker, &start);
  EXPECT_TRUE(report.passed());
  EXPECT_TRUE(report.failures.empty());
  EXPECT_TRUE(report.force_closure);
  EXPECT_GT(report.d_star, 0.0);
  for (double reach : report.reach) EXPECT_LT(reach, 1e-6);
  EXPECT_EQ(report.release.fingers.size(), 4u);
}

TEST(ProblemChecksTest, CheckAllListsEveryFailureOfAGoalInThePalm) {
  const Problem problem = LoadProblem(kProblems + "sphere_goal_in_palm.yaml");
  ValidityChecker checker(problem.hand, problem.object);
  ManipulationConfiguration goal =
      MakeConfiguration(problem.hand, problem.X_WO_goal, problem.goal_grasp);
  ManipulationConfiguration first = goal;
  const ValidityReport first_failure = checker.Check(&first);
  EXPECT_EQ(first_failure.failure, ValidityFailure::kIk);  // all Check() says
  const ConfigurationCheckReport report = CheckAll(&checker, &goal);
  EXPECT_FALSE(report.passed());
  ASSERT_GE(report.failures.size(), 3u);
  EXPECT_EQ(report.failures.front().Describe(problem.hand),
            first_failure.Describe(problem.hand));
  bool palm = false;
  int ik = 0;
  for (const ValidityReport& failure : report.failures) {
    ik += failure.failure == ValidityFailure::kIk ? 1 : 0;
    palm = palm || failure.Describe(problem.hand) == "collision: object / palm";
  }
  EXPECT_TRUE(palm);
  EXPECT_GE(ik, 1);
  // The reach of a finger IK failed on is the distance the failure names.
  for (const ValidityReport& failure : report.failures) {
    if (failure.failure == ValidityFailure::kIk) {
      EXPECT_NEAR(report.reach[failure.finger], failure.residual, 1e-9);
    }
  }
  // The checker's own collision check finds the first of the pairs CheckAll lists.
  const ValidityReport collision = checker.CheckCollision(goal);
  ASSERT_EQ(collision.failure, ValidityFailure::kCollision);
  const auto first_pair = std::find_if(report.failures.begin(), report.failures.end(),
                                       [](const ValidityReport& r) {
                                         return r.failure == ValidityFailure::kCollision;
                                       });
  EXPECT_EQ(first_pair->a, collision.a);
  EXPECT_EQ(first_pair->b, collision.b);
}

}  // namespace
}  // namespace dexplan
