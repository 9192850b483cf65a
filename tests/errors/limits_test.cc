// SPDX-License-Identifier: BSD-3-Clause
// Limits the planner promises (docs/errors.md, "Limits and signals"): a query stops with
// `timeout` within its time limit + 5 % + 50 ms, and the node cap stops it with
// `graph_limit`. These assert upper bounds, not speed: the bound holds on any machine.
#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "core/problem.h"
#include "planning/dmp_planner.h"
#include "planning/planner_status.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

class TimeLimitTest : public ::testing::TestWithParam<double> {};

TEST_P(TimeLimitTest, UnsolvableTaskStopsWithTimeoutWithinTheLimitPlusFivePercentPlus50Ms) {
  const double limit = GetParam();
  // The task has no plan under the method's model (the thumb's contact would have to move on
  // a cube it can never let go of; the file says why), so every limit ends in timeout,
  // however fast the planner gets; the query samples and connects all the while.
  const Problem problem =
      LoadProblem(DEXPLAN_SOURCE_DIR "/tests/data/problems/allegro_cube_thumb_moves.yaml");
  DmpPlanner planner(problem, DmpPlannerOptions{}, 22);
  Termination termination;
  termination.time_limit = limit;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanResult result = planner.Solve(termination);
  const double elapsed = Seconds(t0);
  EXPECT_EQ(result.status, PlannerStatus::kTimeout) << result.message;
  // The bound; under the sanitizers (test::TimeScale() > 1) its slack is scaled.
  EXPECT_LE(elapsed, limit + test::Scaled(limit * 0.05 + 0.05))
      << "status " << ToString(result.status);
  EXPECT_LE(result.stats.time_total, elapsed);
}

INSTANTIATE_TEST_SUITE_P(Limits, TimeLimitTest, ::testing::Values(0.2, 1.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return info.param < 0.5 ? std::string("Limit200ms")
                                                   : std::string("Limit1s");
                         });

TEST(GraphLimitTest, TheNodeCapStopsTheQueryWithGraphLimit) {
  const Problem problem = test::SeedProblem("pencil_inverting");
  DmpPlannerOptions options;
  options.max_nodes = 6;  // start, goal and four more
  DmpPlanner planner(problem, options, 1);
  Termination termination;
  termination.time_limit = test::Scaled(120.0);
  const PlanResult result = planner.Solve(termination);
  ASSERT_EQ(result.status, PlannerStatus::kGraphLimit) << result.message;
  EXPECT_EQ(result.stats.nodes, options.max_nodes);
  EXPECT_FALSE(result.plan.has_value());
}

TEST(StopFlagTest, ASetStopFlagEndsTheQueryAsInterrupted) {
  const Problem problem = test::SeedProblem("pencil_inverting");
  DmpPlanner planner(problem, DmpPlannerOptions{}, 1);
  const std::atomic<bool> stop{true};
  Termination termination;
  termination.time_limit = 60.0;
  termination.stop = &stop;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanResult result = planner.Solve(termination);
  EXPECT_EQ(result.status, PlannerStatus::kInterrupted) << result.message;
  EXPECT_LE(Seconds(t0), test::Scaled(1.0));
}

}  // namespace
}  // namespace dexplan
