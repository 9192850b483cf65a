// SPDX-License-Identifier: BSD-3-Clause
#include "planning/dmp_planner.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/se3.h"
#include "planning/plan_validator.h"
#include "planning/validity.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::SeedProblem;

using test::ScaledLimit;

// The plan's steps chain: each starts where the previous one ended, the first at the
// problem's start and the last at its goal (object pose and contacts).
void ExpectChained(const Problem& problem, const Plan& plan) {
  ASSERT_FALSE(plan.steps.empty());
  EXPECT_TRUE(plan.steps.front().waypoints.front().X_WO.isApprox(problem.X_WO_start, 1e-9));
  EXPECT_TRUE(plan.steps.back().waypoints.back().X_WO.isApprox(problem.X_WO_goal, 1e-9));
  for (std::size_t i = 0; i + 1 < plan.steps.size(); ++i) {
    const PlanWaypoint& end = plan.steps[i].waypoints.back();
    const PlanWaypoint& next = plan.steps[i + 1].waypoints.front();
    EXPECT_TRUE(end.X_WO.isApprox(next.X_WO, 1e-9)) << "step " << i;
    for (std::size_t f = 0; f < end.q.size(); ++f) {
      EXPECT_LT((end.q[f] - next.q[f]).norm(), 1e-6) << "step " << i << " finger " << f;
    }
  }
  for (const PlanStep& step : plan.steps) {
    if (step.type == PlanStep::Type::kTransfer) {
      // Contacts fixed in the object frame: every grasping fingertip on its contact (a
      // round tip one radius from it).
      for (const PlanWaypoint& w : step.waypoints) {
        for (int f = 0; f < problem.hand.num_fingers(); ++f) {
          if (!step.contacts[f]) continue;
          const double gap =
              (FingertipPosition(problem.hand, f, w.q[f]) - w.X_WO * step.contacts[f]->p_OS).norm();
          EXPECT_NEAR(gap, problem.hand.finger(f).tip_radius, 1e-6);
        }
      }
    } else {
      // Only the regrasping finger moves, the object is still.
      for (const PlanWaypoint& w : step.waypoints) {
        EXPECT_TRUE(w.X_WO.isApprox(step.waypoints.front().X_WO, 0.0));
        for (int f = 0; f < problem.hand.num_fingers(); ++f) {
          if (f != step.finger) {
            EXPECT_EQ(w.q[f], step.waypoints.front().q[f]);
          }
        }
      }
    }
  }
}

TEST(DmpPlannerTest, SolvesTheSphereTask) {
  const Problem problem = SeedProblem("sphere_reorientation");
  DmpPlanner planner(problem, {}, 1);
  const PlanResult result = planner.Solve(ScaledLimit(60.0));
  ASSERT_EQ(result.status, PlannerStatus::kSolved) << result.message;
  ExpectChained(problem, *result.plan);
  // Start and goal share a component, so there are fewer components than nodes, and an
  // edge at least; the plan's statistics are the result's.
  EXPECT_LT(result.stats.components, result.stats.nodes);
  EXPECT_GE(result.stats.edges, 1);
  EXPECT_EQ(result.plan->stats.nodes, result.stats.nodes);
  EXPECT_EQ(result.stats.regrasps, result.plan->num_regrasps());
  EXPECT_LE(result.stats.regrasps, result.stats.regrasps_before_minimisation);
  EXPECT_GT(result.stats.counters.ik_solves, 0);
  // The plan's shape: the goal is the start turned by pi; no plan turns the object less;
  // every finger's goal contact differs from its start contact (counted here from the
  // problem's grasps), so each needs a regrasp.
  const PlanStatistics& s = result.stats;
  EXPECT_NEAR(s.start_goal_angle, M_PI, 1e-9);
  EXPECT_GE(s.rotation_travelled, s.start_goal_angle - 1e-9);
  EXPECT_EQ(s.rotation_travelled, ObjectRotationTravelled(result.plan->steps));
  EXPECT_EQ(s.short_transfers, CountShortTransfers(result.plan->steps));
  int differing = 0;
  for (const Contact& c : problem.start_grasp.contacts) {
    const Contact* g = problem.goal_grasp.Find(c.finger);
    differing += g != nullptr && (g->point.p_OS - c.point.p_OS).norm() > 1e-12 ? 1 : 0;
  }
  EXPECT_EQ(s.regrasps_lower_bound, differing);
  EXPECT_GE(s.regrasps, s.regrasps_lower_bound);
  EXPECT_EQ(result.plan->stats.rotation_travelled, s.rotation_travelled);
  // The margins: every grasp held with the model's mu 0.8 and with 10 % less (the planner's
  // force_closure_margin), so the least mu that holds them all is at most 0.72; the final
  // check found every grasp's eps_L1 above its 1e-6 threshold.
  EXPECT_GT(s.min_friction, 0.0);
  EXPECT_LE(s.min_friction, 0.72 + 1e-4);
  EXPECT_EQ(s.min_friction, PlanCriticalFriction(result.plan->steps, problem.object, {}));
  EXPECT_GT(s.min_eps_l1, 1e-6);
  EXPECT_LT(s.min_eps_l1, 1.0);
  // Every grasping fingertip meets the surface within the approach check's 90 degrees.
  EXPECT_GT(s.max_approach_angle, 0.0);
  EXPECT_LE(s.max_approach_angle, M_PI / 2.0 + 1e-9);
  EXPECT_EQ(s.max_approach_angle, PlanMaxApproachAngle(result.plan->steps, problem.hand));
  EXPECT_EQ(s.max_tip_slide, 0.0);  // sharp tips
  // Every plan the planner returns passes the independent validator.
  const PlanValidationReport report = ValidatePlan(problem, *result.plan);
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
}

// The hardest seed task end to end: the two pinches of the thin pencil leave no finger free
// in most GS_4 configurations (seed 4: about 2.5 s in Release on one core).
TEST(DmpPlannerTest, SolvesThePencilTaskWithAValidPlan) {
  const Problem problem = SeedProblem("pencil_inverting");
  DmpPlanner planner(problem, {}, 4);
  const PlanResult result = planner.Solve(ScaledLimit(60.0));
  ASSERT_EQ(result.status, PlannerStatus::kSolved) << result.message;
  ExpectChained(problem, *result.plan);
  EXPECT_GT(result.stats.regrasps, 0);
  EXPECT_LE(result.stats.regrasps, result.stats.regrasps_before_minimisation);
  const PlanValidationReport report = ValidatePlan(problem, *result.plan);
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
}

TEST(ClassicPlannerTest, SolvesTheSphereTaskWithAValidPlan) {
  const Problem problem = SeedProblem("sphere_reorientation");
  DmpPlanner planner(problem, {}, 1, ConnectionStrategy::kTransferRegrasp);
  const PlanResult result = planner.Solve(ScaledLimit(60.0));
  ASSERT_EQ(result.status, PlannerStatus::kSolved) << result.message;
  EXPECT_EQ(result.plan->planner, "classic");
  ExpectChained(problem, *result.plan);
  EXPECT_LE(result.stats.regrasps, result.stats.regrasps_before_minimisation);
  const PlanValidationReport report = ValidatePlan(problem, *result.plan);
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
}

// A regression: with this seed (run 11 of the seed tables' classic sphere experiment), the
// removal of a redundant regrasp re-solved a landing whose joints ended 2.1e-6 rad from those
// the next step starts with, a jump the validator rejects (tolerance 1e-6).
TEST(ClassicPlannerTest, RemovedRegraspsLeaveNoJumpAtStepBoundaries) {
  const Problem problem = SeedProblem("sphere_reorientation");
  DmpPlanner planner(problem, {}, 11168034603498703870u, ConnectionStrategy::kTransferRegrasp);
  const PlanResult result = planner.Solve(ScaledLimit(60.0));
  ASSERT_EQ(result.status, PlannerStatus::kSolved) << result.message;
  EXPECT_LT(result.stats.regrasps, result.stats.regrasps_before_minimisation);
  ExpectChained(problem, *result.plan);
  const PlanValidationReport report = ValidatePlan(problem, *result.plan);
  EXPECT_TRUE(report.passed) << report.DescribeFailures();
}

TEST(DmpPlannerTest, PlansOfSeveralSeedsPassTheValidator) {
  const Problem problem = SeedProblem("sphere_reorientation");
  for (std::uint64_t seed : {2, 4, 5}) {
    DmpPlanner planner(problem, {}, seed);
    const PlanResult result = planner.Solve(ScaledLimit(60.0));
    ASSERT_EQ(result.status, PlannerStatus::kSolved) << "seed " << seed << ": " << result.message;
    const PlanValidationReport report = ValidatePlan(problem, *result.plan);
    EXPECT_TRUE(report.passed) << "seed " << seed << ":\n" << report.DescribeFailures();
  }
}

// Both decompositions give valid plans of the box task (flat faces, sharp edges).
TEST(DmpPlannerTest, BothDecompositionsSolveTheBoxTask) {
  const Problem problem = SeedProblem("box_reorientation");
  for (DecompositionMethod method : {DecompositionMethod::kLazy, DecompositionMethod::kDichotomic}) {
    SCOPED_TRACE(method == DecompositionMethod::kLazy ? "lazy" : "dichotomic");
    DmpPlannerOptions options;
    options.decomposition = method;
    DmpPlanner planner(problem, options, 4);
    const PlanResult result = planner.Solve(ScaledLimit(60.0));
    ASSERT_EQ(result.status, PlannerStatus::kSolved) << result.message;
    ExpectChained(problem, *result.plan);
    EXPECT_GT(result.stats.regrasps, 0);  // the contacts change, and only regrasps do that
    const PlanValidationReport report = ValidatePlan(problem, *result.plan);
    EXPECT_TRUE(report.passed) << report.DescribeFailures();
  }
}

// Shortcutting keeps the plan valid and never lengthens the object path; on most of these
// seeds it shortens it (whether a seed's plan has a window to shortcut depends on the
// decomposition). The reported lengths match a recount from the plan's own waypoints.
TEST(DmpPlannerTest, SmoothingShortensTheObjectPath) {
  const Problem problem = SeedProblem("sphere_reorientation");
  auto length_of = [](const Plan& plan) {
    double length = 0.0;
    for (const PlanStep& step : plan.steps) {
      if (step.type != PlanStep::Type::kTransfer) continue;
      for (std::size_t k = 1; k < step.waypoints.size(); ++k) {
        length += PoseDistance(step.waypoints[k - 1].X_WO, step.waypoints[k].X_WO,
                               NodeMetric{}.length_scale);
      }
    }
    return length;
  };
  constexpr int kSeeds = 6;
  int shortened = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    DmpPlannerOptions rough;
    rough.smoothing_attempts = 0;
    DmpPlanner unsmoothed(problem, rough, seed);
    const PlanResult a = unsmoothed.Solve(ScaledLimit(60.0));
    ASSERT_EQ(a.status, PlannerStatus::kSolved) << a.message;
    EXPECT_EQ(a.stats.path_length, a.stats.path_length_before_smoothing);

    DmpPlanner smoothed(problem, {}, seed);
    const PlanResult b = smoothed.Solve(ScaledLimit(60.0));
    ASSERT_EQ(b.status, PlannerStatus::kSolved) << b.message;
    EXPECT_NEAR(b.stats.path_length, length_of(*b.plan), 1e-9);
    EXPECT_NEAR(b.stats.path_length_before_smoothing, length_of(*a.plan), 1e-9);
    EXPECT_LE(b.stats.path_length, b.stats.path_length_before_smoothing);
    if (b.stats.path_length < b.stats.path_length_before_smoothing - 1e-4) ++shortened;
    EXPECT_EQ(b.stats.regrasps, a.stats.regrasps);  // the same relocations
    ExpectChained(problem, *b.plan);
    const PlanValidationReport report = ValidatePlan(problem, *b.plan);
    EXPECT_TRUE(report.passed) << report.DescribeFailures();
  }
  EXPECT_GE(2 * shortened, kSeeds);
}

TEST(DmpPlannerTest, SameSeedSamePlan) {
  const Problem problem = SeedProblem("sphere_reorientation");
  DmpPlanner a(problem, {}, 2), b(problem, {}, 2);
  const PlanResult ra = a.Solve(ScaledLimit(60.0));
  const PlanResult rb = b.Solve(ScaledLimit(60.0));
  ASSERT_EQ(ra.status, PlannerStatus::kSolved) << ra.message;
  ASSERT_EQ(rb.status, PlannerStatus::kSolved) << rb.message;
  ASSERT_EQ(ra.plan->steps.size(), rb.plan->steps.size());
  for (std::size_t i = 0; i < ra.plan->steps.size(); ++i) {
    ASSERT_EQ(ra.plan->steps[i].waypoints.size(), rb.plan->steps[i].waypoints.size());
    for (std::size_t k = 0; k < ra.plan->steps[i].waypoints.size(); ++k) {
      EXPECT_TRUE(ra.plan->steps[i].waypoints[k].X_WO.isApprox(rb.plan->steps[i].waypoints[k].X_WO, 0.0));
      EXPECT_EQ(ra.plan->steps[i].waypoints[k].q, rb.plan->steps[i].waypoints[k].q);
    }
  }
  EXPECT_EQ(ra.stats.nodes, rb.stats.nodes);
}

// A first plan that fails the final check is not the end of the query: on this box seed
// the first plan's transfer sweeps a link 0.01 mm into the object between two checked
// configurations (the south finger's joints jump 7 degrees there), the final check rejects
// it, and a new roadmap gives a plan that passes (before kFirstPlanAttempts the query ended
// as invalid_plan). Tied to this seed's random streams and to the GCC 12 Release build's
// roundings: it checks the retry only where the seed's first plan is the rejected one, and
// skips otherwise.
TEST(DmpPlannerTest, AFirstPlanThatFailsTheFinalCheckIsReplaced) {
  const Problem problem = SeedProblem("box_reorientation");
  const std::uint64_t seed = 14863465652308409173ull;
  DmpPlannerOptions unchecked;
  unchecked.validate_plan = false;
  const PlanResult first = DmpPlanner(problem, unchecked, seed).Solve(ScaledLimit(60.0));
  ASSERT_EQ(first.status, PlannerStatus::kSolved) << first.message;
  if (ValidatePlan(problem, *first.plan).passed) {
    // Another compiler rounds differently and plans otherwise: the clang 14 sanitizer build's
    // first plan of this seed is valid, and there is no retry to check.
    GTEST_SKIP() << "this build's first plan of the seed passes the final check";
  }
  const PlanResult checked = DmpPlanner(problem, {}, seed).Solve(ScaledLimit(60.0));
  ASSERT_EQ(checked.status, PlannerStatus::kSolved) << checked.message;
  EXPECT_TRUE(ValidatePlan(problem, *checked.plan).passed);
  EXPECT_GT(checked.stats.nodes, first.stats.nodes);  // the dropped roadmap counts
}

// The anytime improvement, bounded by a count of rounds: the first plan is the plan found
// without it, the cost only falls, the plan returned is the cheapest found and passes the
// validator, and the result does not depend on the clock.
TEST(DmpPlannerTest, AnytimeImprovementLowersTheCostReproducibly) {
  const Problem problem = SeedProblem("sphere_reorientation");
  const DmpPlannerOptions options;
  DmpPlanner plain(problem, options, 1);
  const PlanResult first = plain.Solve(ScaledLimit(60.0));
  ASSERT_EQ(first.status, PlannerStatus::kSolved) << first.message;
  const PlanStatistics& f = first.stats;
  EXPECT_EQ(f.optimise_rounds, 0);
  ASSERT_EQ(f.cost_history.size(), 1u);
  EXPECT_EQ(f.first_cost, f.final_cost);
  EXPECT_EQ(f.first_cost_time, f.final_cost_time);
  EXPECT_DOUBLE_EQ(f.final_cost, PlanCost(first.plan->steps, options.regrasp_weight,
                                          options.metric.length_scale));
  EXPECT_DOUBLE_EQ(f.final_cost, f.regrasps * options.regrasp_weight + f.path_length);

  Termination termination = ScaledLimit(120.0);
  termination.optimise_time = 1000.0;  // never reached: the rounds end the improvement
  termination.max_optimise_rounds = 40;
  DmpPlanner a(problem, options, 1), b(problem, options, 1);
  const PlanResult ra = a.Solve(termination);
  const PlanResult rb = b.Solve(termination);
  ASSERT_EQ(ra.status, PlannerStatus::kSolved) << ra.message;
  ASSERT_EQ(rb.status, PlannerStatus::kSolved) << rb.message;
  const PlanStatistics& s = ra.stats;
  EXPECT_EQ(s.optimise_rounds, 40);
  EXPECT_EQ(s.first_cost, f.first_cost);
  // Seed 1 finds a cheaper plan within 40 rounds (a fact of this seed, kept as a check that
  // the rounds plan at all).
  EXPECT_LT(s.final_cost, s.first_cost);
  ASSERT_GE(s.cost_history.size(), 2u);
  for (std::size_t i = 1; i < s.cost_history.size(); ++i) {
    EXPECT_LT(s.cost_history[i].cost, s.cost_history[i - 1].cost);
    EXPECT_GE(s.cost_history[i].time, s.cost_history[i - 1].time);
  }
  EXPECT_EQ(s.cost_history.back().cost, s.final_cost);
  EXPECT_EQ(s.cost_history.back().time, s.final_cost_time);
  EXPECT_LE(s.final_cost_time, s.time_total);
  EXPECT_DOUBLE_EQ(s.final_cost, PlanCost(ra.plan->steps, options.regrasp_weight,
                                          options.metric.length_scale));
  EXPECT_EQ(s.regrasps, ra.plan->num_regrasps());
  EXPECT_EQ(s.rotation_travelled, ObjectRotationTravelled(ra.plan->steps));
  ExpectChained(problem, *ra.plan);
  EXPECT_TRUE(ValidatePlan(problem, *ra.plan).passed);
  // Reproducible: the same rounds give the same plan.
  EXPECT_EQ(rb.stats.final_cost, s.final_cost);
  EXPECT_EQ(rb.stats.nodes, s.nodes);
  ASSERT_EQ(rb.plan->steps.size(), ra.plan->steps.size());
  for (std::size_t i = 0; i < ra.plan->steps.size(); ++i) {
    ASSERT_EQ(rb.plan->steps[i].waypoints.size(), ra.plan->steps[i].waypoints.size());
    EXPECT_EQ(rb.plan->steps[i].waypoints.back().q, ra.plan->steps[i].waypoints.back().q);
  }
}

// Anytime restarts (every round a new roadmap, the default) against growing one roadmap
// (optimise_restart_rounds 0), 8 rounds each: both keep the first plan's cost as the first
// cost, only lower it, return a plan that passes the validator and repeat themselves. A
// restart drops the roadmap, so every round starts again from the start and the goal: the
// nodes counted over the query grow by at least 2 a round.
TEST(DmpPlannerTest, AnytimeRestartsPlanAfreshEachRoundReproducibly) {
  const Problem problem = SeedProblem("sphere_reorientation");
  DmpPlannerOptions restarts;
  ASSERT_EQ(restarts.optimise_restart_rounds, 1);
  DmpPlannerOptions growing;
  growing.optimise_restart_rounds = 0;
  const PlanResult first = DmpPlanner(problem, restarts, 2).Solve(ScaledLimit(60.0));
  ASSERT_EQ(first.status, PlannerStatus::kSolved) << first.message;

  Termination termination = ScaledLimit(120.0);
  termination.optimise_time = 1000.0;
  termination.max_optimise_rounds = 8;
  const PlanResult ra = DmpPlanner(problem, restarts, 2).Solve(termination);
  const PlanResult rb = DmpPlanner(problem, restarts, 2).Solve(termination);
  const PlanResult rg = DmpPlanner(problem, growing, 2).Solve(termination);
  for (const PlanResult* r : {&ra, &rb, &rg}) {
    ASSERT_EQ(r->status, PlannerStatus::kSolved) << r->message;
    EXPECT_EQ(r->stats.optimise_rounds, 8);
    EXPECT_EQ(r->stats.first_cost, first.stats.first_cost);
    EXPECT_LE(r->stats.final_cost, r->stats.first_cost);
    EXPECT_TRUE(ValidatePlan(problem, *r->plan).passed);
  }
  EXPECT_GE(ra.stats.nodes, first.stats.nodes + 2 * 8);
  EXPECT_EQ(rb.stats.final_cost, ra.stats.final_cost);
  EXPECT_EQ(rb.stats.nodes, ra.stats.nodes);
  ASSERT_EQ(rb.plan->steps.size(), ra.plan->steps.size());
  for (std::size_t i = 0; i < ra.plan->steps.size(); ++i) {
    EXPECT_EQ(rb.plan->steps[i].waypoints.back().q, ra.plan->steps[i].waypoints.back().q);
  }
}

// The time limit ends the improvement, not the query's success: the best plan found by
// then is returned.
TEST(DmpPlannerTest, TimeLimitEndsTheImprovementWithThePlanFound) {
  const Problem problem = SeedProblem("sphere_reorientation");
  Termination termination = ScaledLimit(3.0);
  termination.optimise_time = 1000.0;
  DmpPlanner planner(problem, {}, 1);
  const PlanResult r = planner.Solve(termination);
  ASSERT_EQ(r.status, PlannerStatus::kSolved) << r.message;
  EXPECT_GT(r.stats.optimise_rounds, 0);
  EXPECT_LE(r.stats.final_cost, r.stats.first_cost);
  EXPECT_LE(r.stats.time_total, termination.time_limit * 1.05 + 0.05);
  EXPECT_TRUE(ValidatePlan(problem, *r.plan).passed);
}

TEST(DmpPlannerTest, InvalidStartAndGoalAreStatuses) {
  Problem problem = SeedProblem("sphere_reorientation");
  problem.X_WO_start.translation().z() += 0.05;  // out of the fingers' reach
  DmpPlanner planner(problem, {}, 1);
  const PlanResult r = planner.Solve(ScaledLimit(5.0));
  EXPECT_EQ(r.status, PlannerStatus::kInvalidStart);
  EXPECT_EQ(r.message.substr(0, 18), "invalid start: ik:");

  Problem goal_problem = SeedProblem("sphere_reorientation");
  goal_problem.X_WO_goal.translation().z() = 0.03;  // into the palm
  DmpPlanner goal_planner(goal_problem, {}, 1);
  const PlanResult g = goal_planner.Solve(ScaledLimit(5.0));
  EXPECT_EQ(g.status, PlannerStatus::kInvalidGoal);
  EXPECT_EQ(g.message.substr(0, 14), "invalid goal: ");
  EXPECT_FALSE(g.plan.has_value());
}

// The real clock: a query the planner cannot solve (no GS_n edge is ever short enough and
// connect_components() is practically never chosen) ends in timeout, within the limit plus
// the longest single local plan (a regrasp's RRT-Connect, capped by its iteration count) and
// some slack: the loop checks the clock between local plans. The deterministic version of
// the timeout is TerminationTest in planner_test.cc.
TEST(DmpPlannerTest, TimeoutIsAStatusWithinTheLimit) {
  const Problem problem = SeedProblem("pencil_inverting");
  DmpPlannerOptions unsolvable;
  unsolvable.max_connection_distance = 1e-12;
  unsolvable.alpha_start = unsolvable.alpha_end = 1.0 - 1e-12;
  DmpPlanner planner(problem, unsolvable, 1);
  Termination termination;
  termination.time_limit = 0.5;  // not scaled: the query must end in timeout
  const PlanResult r = planner.Solve(termination);
  EXPECT_EQ(r.status, PlannerStatus::kTimeout);
  EXPECT_FALSE(r.plan.has_value());
  EXPECT_GT(r.stats.samples, 0);
  EXPECT_LT(r.stats.time_total, 0.5 + test::Scaled(0.25 + 0.5));
}

TEST(DmpPlannerOptionsTest, RejectsNonsense) {
  DmpPlannerOptions options;
  EXPECT_NO_THROW(options.Validate());
  options.alpha_start = 1.5;
  EXPECT_THROW(options.Validate(), InputError);
  options = {};
  options.max_nodes = 1;
  EXPECT_THROW(options.Validate(), InputError);
}

// The seed's sphere and box tasks with round fingertips (8 mm spheres), and with coupled
// joints as well (four_finger_coupled.yaml): solved, and every plan passes the validator,
// which checks the tip spheres on their contacts and outside the object, and every joint
// of the chain, coupled ones included, within its limits.
TEST(DmpPlannerTest, SolvesSeedTasksWithRoundFingertipsAndCoupledJoints) {
  for (const char* name : {"sphere_reorientation_round_tips", "box_reorientation_round_tips",
                           "sphere_reorientation_coupled", "box_reorientation_coupled"}) {
    const Problem problem = LoadProblem(std::string(DEXPLAN_SOURCE_DIR "/tests/data/problems/") +
                                        name + ".yaml");
    ASSERT_GT(problem.hand.finger(0).tip_radius, 0.0);
    DmpPlanner planner(problem, {}, 2);
    const PlanResult result = planner.Solve(ScaledLimit(60.0));
    ASSERT_EQ(result.status, PlannerStatus::kSolved) << name << ": " << result.message;
    ExpectChained(problem, *result.plan);
    const PlanValidationReport report = ValidatePlan(problem, *result.plan);
    EXPECT_TRUE(report.passed) << name << ": " << report.DescribeFailures();
    // How far contacts slide over the tips: the arcs PlanMaxTipSlide sums are at least the
    // chords between the contact's positions in the distal link frame, and at the plan's
    // waypoint spacing within 1 % of them.
    double chords = 0.0;
    FingerData data;
    for (const PlanStep& step : result.plan->steps) {
      if (step.type != PlanStep::Type::kTransfer) continue;
      for (int f = 0; f < problem.hand.num_fingers(); ++f) {
        if (!step.contacts[f]) continue;
        double sum = 0.0;
        Eigen::Vector3d previous = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < step.waypoints.size(); ++i) {
          const PlanWaypoint& w = step.waypoints[i];
          UpdateFingerKinematics(problem.hand, f, w.q[f], &data);
          const Eigen::Vector3d p_L =
              data.X_WL[data.num_joints - 1].inverse() * (w.X_WO * step.contacts[f]->p_OS);
          if (i > 0) sum += (p_L - previous).norm();
          previous = p_L;
        }
        chords = std::max(chords, sum);
      }
    }
    EXPECT_EQ(result.stats.max_tip_slide, PlanMaxTipSlide(result.plan->steps, problem.hand));
    EXPECT_GT(result.stats.max_tip_slide, 0.0) << name;
    EXPECT_GE(result.stats.max_tip_slide, chords - 1e-12) << name;
    EXPECT_LE(result.stats.max_tip_slide, 1.01 * chords) << name;
    EXPECT_EQ(PlanFromJson(PlanToJson(*result.plan, problem.hand), problem.hand, "test")
                  .stats.max_tip_slide,
              result.stats.max_tip_slide);
    const FingerModel& east = problem.hand.finger(0);
    if (east.num_links() == east.num_joints()) continue;
    // A middle joint bent past its limit bends the distal joint coupled to it past its own:
    // the validator names both.
    Plan bent = *result.plan;
    bent.steps[0].waypoints[0].q[0][2] = east.joints[2].upper + 0.1;
    const PlanValidationReport failed = ValidatePlan(problem, bent);
    std::vector<std::string> joints;
    for (const PlanValidationFailure& f : failed.failures) {
      if (f.check != "joint_limits") continue;
      for (const char* joint : {"(middle)", "(distal)"}) {
        if (f.message.find(joint) != std::string::npos) joints.push_back(joint);
      }
    }
    EXPECT_EQ(joints, (std::vector<std::string>{"(middle)", "(distal)"})) << name;
  }
}

// `tip.radius: 0` is the sharp tip: the box task plans byte-identically with and without it.
TEST(DmpPlannerTest, ZeroTipRadiusPlansAsTheSharpTip) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "dexplan_dmp_planner_test_zero_radius";
  std::filesystem::create_directories(dir / "hands");
  std::filesystem::create_directories(dir / "problems");
  std::string hand;
  {
    std::ifstream in(DEXPLAN_SOURCE_DIR "/configs/hands/four_finger_hand.yaml");
    hand.assign(std::istreambuf_iterator<char>(in), {});
  }
  // Every finger's `tip` map (one in block style, three in flow style) gets `radius: 0`.
  int replaced = 0;
  const auto add_radius = [&](const std::string& from, const std::string& to) {
    for (std::size_t at = hand.find(from); at != std::string::npos;
         at = hand.find(from, at + to.size())) {
      hand.replace(at, from.size(), to);
      ++replaced;
    }
  };
  add_radius("      length: 0.015 ", "      radius: 0\n      length: 0.015 ");
  add_radius("length: 0.015}", "length: 0.015, radius: 0}");
  ASSERT_EQ(replaced, 4);
  std::ofstream(dir / "hands" / "four_finger_hand.yaml") << hand;
  std::filesystem::copy_file(test::SeedProblemFile("box_reorientation"),
                             dir / "problems" / "box_reorientation.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  const Problem sharp = SeedProblem("box_reorientation");
  const Problem zero = LoadProblem(dir / "problems" / "box_reorientation.yaml");
  ASSERT_EQ(zero.hand.finger(0).tip_radius, 0.0);
  ASSERT_EQ(zero.hand.finger(0).capsules.size(), sharp.hand.finger(0).capsules.size());
  const auto plan = [](const Problem& problem) {
    DmpPlanner planner(problem, {}, 3);
    const PlanResult result = planner.Solve(ScaledLimit(60.0));
    EXPECT_EQ(result.status, PlannerStatus::kSolved) << result.message;
    return result.plan ? PlanToJson(*result.plan, problem.hand, {.timings = false}) : "";
  };
  const std::string a = plan(sharp);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, plan(zero));
}

}  // namespace
}  // namespace dexplan
