// SPDX-License-Identifier: BSD-3-Clause
#include "planning/planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "planning/dmp_planner.h"
#include "planning/plan_validator.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(MakePlannerTest, MakesEveryNamedPlannerAndRejectsOthers) {
  const Problem problem = test::SeedProblem("sphere_reorientation");
  for (const std::string& name : PlannerNames()) {
    EXPECT_EQ(MakePlanner(name, problem, {}, 1)->name(), name);
  }
  EXPECT_EQ(PlannerNames(), (std::vector<std::string>{"dmp", "classic"}));
  EXPECT_EQ(test::InputErrorMessage([&] { MakePlanner("rrt", problem, {}, 1); }),
            "unknown planner 'rrt' (planners: dmp, classic)");
  DmpPlannerOptions bad;
  bad.max_nodes = 1;
  EXPECT_THROW(MakePlanner("dmp", problem, bad, 1), InputError);
}

// A clock that advances 1 ms each time it is read: the query's time runs out after a fixed
// number of reads, the same in every run and on every machine.
std::function<double()> TickingClock() {
  auto ticks = std::make_shared<int>(0);
  return [ticks] { return 1e-3 * (*ticks)++; };
}

TEST(TerminationTest, AnInjectedClockForcesTheSameTimeoutEveryRun) {
  const Problem problem = test::SeedProblem("pencil_inverting");
  PlanStatistics first;
  for (int run = 0; run < 2; ++run) {
    Termination termination;
    termination.time_limit = 0.2;
    termination.clock = TickingClock();
    const PlanResult r = MakePlanner("dmp", problem, {}, 1)->Solve(termination);
    ASSERT_EQ(r.status, PlannerStatus::kTimeout) << r.message;
    EXPECT_EQ(r.message, "the time limit ran out");
    EXPECT_FALSE(r.plan.has_value());
    EXPECT_GE(r.stats.time_total, 0.2 - 0.05);
    EXPECT_GT(r.stats.samples, 0);
    if (run == 0) {
      first = r.stats;
    } else {
      EXPECT_EQ(r.stats.nodes, first.nodes);
      EXPECT_EQ(r.stats.samples, first.samples);
      EXPECT_EQ(r.stats.counters.ik_solves, first.counters.ik_solves);
      EXPECT_EQ(r.stats.time_total, first.time_total);
    }
  }
}

TEST(TerminationTest, StopWhenInterruptsTheQuery) {
  const Problem problem = test::SeedProblem("pencil_inverting");
  int polls = 0;
  Termination termination;
  termination.stop_when = [&polls] { return ++polls > 200; };
  const PlanResult r = MakePlanner("dmp", problem, {}, 1)->Solve(termination);
  EXPECT_EQ(r.status, PlannerStatus::kInterrupted);
  EXPECT_EQ(r.message, "stopped");
  EXPECT_FALSE(r.plan.has_value());
  EXPECT_GT(polls, 200);
}

TEST(PlannerTest, SolveTwiceRepeatsTheQuery) {
  const Problem problem = test::SeedProblem("sphere_reorientation");
  const std::unique_ptr<Planner> planner = MakePlanner("dmp", problem, {}, 3);
  Termination termination;
  termination.time_limit = test::Scaled(60.0);
  const PlanResult a = planner->Solve(termination);
  const PlanResult b = planner->Solve(termination);
  ASSERT_TRUE(a.solved()) << a.message;
  ASSERT_TRUE(b.solved()) << b.message;
  PlanJsonOptions no_timings;
  no_timings.timings = false;
  EXPECT_EQ(PlanToJson(*a.plan, problem.hand, no_timings),
            PlanToJson(*b.plan, problem.hand, no_timings));
  EXPECT_EQ(a.plan->planner, "dmp");
  EXPECT_EQ(a.plan->stats.nodes, a.stats.nodes);
  EXPECT_EQ(a.stats.regrasps, a.plan->num_regrasps());
}

// Options that check motions far more coarsely than the validator re-checks them, with
// the local planner's own check between steps switched off (max_tip_deviation 1 m; at its
// default it rejects such paths and the plan found is valid): the box plan of seed 1 then
// has a fingertip 0.6 mm off its contact between checked poses. The final re-check catches
// it; without it the same plan is returned as solved.
DmpPlannerOptions CoarseChecks() {
  DmpPlannerOptions options;
  options.local.max_tip_deviation = 1.0;
  options.local.resolution.translation_step = 0.03;
  options.local.resolution.rotation_step = 0.5;
  options.local.resolution.contact_step = 0.03;
  options.local.resolution.fingertip_step = 0.03;
  return options;
}

TEST(PlannerTest, APlanThatFailsTheFinalCheckIsNeverReturned) {
  const Problem problem = test::SeedProblem("box_reorientation");
  Termination termination;
  termination.time_limit = test::Scaled(60.0);
  const PlanResult r = MakePlanner("dmp", problem, CoarseChecks(), 1)->Solve(termination);
  EXPECT_EQ(r.status, PlannerStatus::kInvalidPlan);
  EXPECT_THAT(r.message, HasSubstr("the plan failed validation ("));
  EXPECT_THAT(r.message, HasSubstr("contact: "));
  EXPECT_FALSE(r.plan.has_value());
  EXPECT_GT(r.stats.time_validate, 0.0);
  EXPECT_THAT(r.BriefReport(), HasSubstr("status      invalid_plan (the plan failed"));

  DmpPlannerOptions unchecked = CoarseChecks();
  unchecked.validate_plan = false;
  const PlanResult u = MakePlanner("dmp", problem, unchecked, 1)->Solve(termination);
  ASSERT_TRUE(u.solved()) << u.message;
  EXPECT_EQ(u.stats.time_validate, 0.0);
  EXPECT_FALSE(ValidatePlan(problem, *u.plan).passed);
}

// The same coarse checks with the local planner's check between steps at its default: the
// paths whose fingertips leave their contacts between steps are rejected during planning,
// and the plan found passes the validator.
TEST(PlannerTest, TheCheckBetweenStepsKeepsCoarsePathsOnTheirContacts) {
  const Problem problem = test::SeedProblem("box_reorientation");
  Termination termination;
  termination.time_limit = test::Scaled(60.0);
  DmpPlannerOptions options = CoarseChecks();
  options.local.max_tip_deviation = LocalPlannerOptions{}.max_tip_deviation;
  const PlanResult r = MakePlanner("dmp", problem, options, 1)->Solve(termination);
  ASSERT_TRUE(r.solved()) << r.message;
  const PlanValidationReport report = ValidatePlan(problem, *r.plan);
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
}

// A clock that reads 0 until it has been read `reads` times, then jumps far past any
// limit (`reads` < 0: it never jumps). It counts its reads in *count.
std::function<double()> JumpingClock(std::int64_t reads, std::shared_ptr<std::int64_t> count) {
  return [reads, count] {
    const std::int64_t read = (*count)++;
    return reads >= 0 && read >= reads ? 1e9 : 0.0;
  };
}

// The limit bounds the final check too. With a clock that never advances, the sphere query
// solves and reads the clock T times; its last three reads are the final check's last poll,
// the check's end and the total time. The same query with the clock jumping at that last
// poll must stop the check there and return no plan.
TEST(PlannerTest, TheTimeLimitBoundsTheFinalCheck) {
  const Problem problem = test::SeedProblem("sphere_reorientation");
  Termination termination;
  termination.time_limit = 60.0;
  auto count = std::make_shared<std::int64_t>(0);
  termination.clock = JumpingClock(-1, count);
  const PlanResult solved = MakePlanner("dmp", problem, {}, 3)->Solve(termination);
  ASSERT_TRUE(solved.solved()) << solved.message;
  const std::int64_t reads = *count;
  ASSERT_GT(reads, 3);

  auto jump_count = std::make_shared<std::int64_t>(0);
  termination.clock = JumpingClock(reads - 3, jump_count);
  const PlanResult cut = MakePlanner("dmp", problem, {}, 3)->Solve(termination);
  EXPECT_EQ(cut.status, PlannerStatus::kTimeout);
  EXPECT_EQ(cut.message,
            "the time limit ran out during the final check of a plan (validate_plan); a "
            "longer limit would let it finish");
  EXPECT_FALSE(cut.plan.has_value());
  EXPECT_GT(cut.stats.time_validate, 0.0);

  // One read later the check has finished: the plan is returned.
  auto late_count = std::make_shared<std::int64_t>(0);
  termination.clock = JumpingClock(reads - 2, late_count);
  const PlanResult late = MakePlanner("dmp", problem, {}, 3)->Solve(termination);
  EXPECT_TRUE(late.solved()) << late.message;
}

TEST(PlanResultTest, BriefReportSaysWhatHappened) {
  PlanResult r;
  r.status = PlannerStatus::kTimeout;
  r.message = "the time limit ran out";
  r.stats.nodes = 12;
  r.stats.counters.ik_solves = 345;
  const std::string timeout = r.BriefReport();
  EXPECT_THAT(timeout, HasSubstr("status      timeout (the time limit ran out)\n"));
  EXPECT_THAT(timeout, HasSubstr("graph       12 nodes"));
  EXPECT_THAT(timeout, HasSubstr("work        345 IK solves"));
  EXPECT_THAT(timeout, Not(HasSubstr("plan ")));

  r.status = PlannerStatus::kSolved;
  r.message.clear();
  r.stats.regrasps = 3;
  r.stats.regrasps_before_minimisation = 5;
  r.plan.emplace();
  r.plan->steps.resize(7);
  const std::string solved = r.BriefReport();
  EXPECT_THAT(solved, HasSubstr("status      solved\n"));
  EXPECT_THAT(solved, HasSubstr("plan        7 steps, 3 regrasps (5 before minimisation)"));
}

}  // namespace
}  // namespace dexplan
