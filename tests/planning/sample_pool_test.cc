// SPDX-License-Identifier: BSD-3-Clause
#include "planning/sample_pool.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/errors.h"
#include "planning/dmp_planner.h"
#include "planning/plan_validator.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

using test::ScaledLimit;
using test::SeedProblem;

void ExpectSameConfiguration(const ManipulationConfiguration& a,
                             const ManipulationConfiguration& b, const std::string& what) {
  EXPECT_TRUE(a.X_WO.isApprox(b.X_WO, 0.0)) << what;
  ASSERT_EQ(a.q.size(), b.q.size()) << what;
  for (std::size_t f = 0; f < a.q.size(); ++f) {
    EXPECT_EQ(a.q[f], b.q[f]) << what << " finger " << f;
    ASSERT_EQ(a.contacts[f].has_value(), b.contacts[f].has_value()) << what << " finger " << f;
    if (a.contacts[f]) {
      EXPECT_EQ(a.contacts[f]->p_OS, b.contacts[f]->p_OS) << what << " finger " << f;
      EXPECT_EQ(a.contacts[f]->face, b.contacts[f]->face) << what << " finger " << f;
    }
  }
}

// What the pool relies on: a sampler's draw depends on its random stream alone, not on what
// the sampler (its projector, its checker's IK solvers) drew before. Streams drawn in one
// order by one sampler and in the reverse order by another give the same configurations.
TEST(SamplePoolTest, ADrawDependsOnItsStreamAlone) {
  for (const char* name : {"pencil_inverting", "box_reorientation"}) {
    const Problem problem = SeedProblem(name);
    const DmpPlannerOptions options;
    auto draw_all = [&](const std::vector<std::uint64_t>& streams) {
      ValidityChecker checker(problem.hand, problem.object, options.validity);
      GsProjector projector(problem.hand, problem.object, options.projection);
      GsNodeSampler sampler(problem, options.sampler_options(), &projector, &checker);
      std::vector<std::optional<ManipulationConfiguration>> out(streams.size());
      for (std::size_t i = 0; i < streams.size(); ++i) {
        RandomGenerator rng(streams[i]);
        out[i] = sampler.Sample(&rng);
      }
      return out;
    };
    std::vector<std::uint64_t> forward;
    for (std::uint64_t k = 0; k < 24; ++k) forward.push_back(DeriveSeed(17, k));
    const std::vector<std::uint64_t> backward(forward.rbegin(), forward.rend());
    const auto a = draw_all(forward);
    const auto b = draw_all(backward);
    int valid = 0;
    for (std::size_t i = 0; i < forward.size(); ++i) {
      const auto& x = a[i];
      const auto& y = b[forward.size() - 1 - i];
      ASSERT_EQ(x.has_value(), y.has_value()) << name << " stream " << i;
      if (!x) continue;
      ++valid;
      ExpectSameConfiguration(*x, *y, std::string(name) + " stream " + std::to_string(i));
    }
    EXPECT_GT(valid, 0) << name;  // the comparison covered some configurations
  }
}

// The pool's sequence is the same with one thread (each draw in the caller) and with three
// (two workers drawing ahead, the caller drawing when it waits): configurations, goal flags
// and the checks each draw took.
TEST(SamplePoolTest, TheSequenceDoesNotDependOnTheThreads) {
  const Problem problem = SeedProblem("box_reorientation");
  const DmpPlannerOptions options;
  auto sequence = [&](int threads) {
    ValidityChecker checker(problem.hand, problem.object, options.validity);
    GsProjector projector(problem.hand, problem.object, options.projection);
    GsNodeSampler sampler(problem, options.sampler_options(), &projector, &checker);
    SamplePool pool(problem, options, 99, &sampler, &checker, threads, 4 * threads);
    pool.set_goal_fraction(0.3);
    std::vector<SampleDraw> draws;
    for (int k = 0; k < 40; ++k) draws.push_back(pool.Next([] { return false; }));
    // What the caller's checker counted is what the caller drew; all of it with one thread.
    if (threads == 1) {
      EXPECT_EQ(checker.counters().ik_solves, pool.caller_counters().ik_solves);
      EXPECT_EQ(pool.caller_counters().ik_solves, pool.consumed_counters().ik_solves);
    }
    EXPECT_EQ(checker.counters().ik_solves, pool.caller_counters().ik_solves);
    return std::make_pair(draws, pool.consumed_counters());
  };
  const auto [one, one_counters] = sequence(1);
  const auto [three, three_counters] = sequence(3);
  int valid = 0, goals = 0;
  for (std::size_t k = 0; k < one.size(); ++k) {
    const std::string what = "sample " + std::to_string(k);
    EXPECT_EQ(one[k].goal, three[k].goal) << what;
    EXPECT_EQ(one[k].counters.ik_solves, three[k].counters.ik_solves) << what;
    EXPECT_EQ(one[k].counters.fc_tests, three[k].counters.fc_tests) << what;
    EXPECT_EQ(one[k].counters.collision_checks, three[k].counters.collision_checks) << what;
    ASSERT_EQ(one[k].configuration.has_value(), three[k].configuration.has_value()) << what;
    goals += one[k].goal ? 1 : 0;
    if (!one[k].configuration) continue;
    ++valid;
    ExpectSameConfiguration(*one[k].configuration, *three[k].configuration, what);
  }
  EXPECT_GT(valid, 5);
  EXPECT_GT(goals, 3);
  EXPECT_EQ(one_counters.ik_solves, three_counters.ik_solves);
  EXPECT_EQ(one_counters.collision_checks, three_counters.collision_checks);
}

// A query's plan and work counts are the same with 1, 2 and 3 threads (DmpPlannerOptions::
// threads), for the dmp planner with and without anytime restarts and for the classic one;
// every plan passes the validator.
TEST(SamplePoolTest, ThreadsGiveTheSamePlan) {
  struct Case {
    const char* problem;
    const char* planner;
    std::uint64_t seed;
    int optimise_rounds;
  };
  for (const Case& c : {Case{"box_reorientation", "dmp", 1, 0},
                        Case{"sphere_reorientation", "dmp", 2, 0},
                        Case{"box_reorientation", "dmp", 3, 2},
                        Case{"box_reorientation", "classic", 4, 0}}) {
    const Problem problem = SeedProblem(c.problem);
    std::vector<std::string> plans;
    std::vector<PlanStatistics> stats;
    for (int threads : {1, 2, 3}) {
      DmpPlannerOptions options;
      options.threads = threads;
      Termination termination = ScaledLimit(60.0);
      if (c.optimise_rounds > 0) {
        termination.optimise_time = termination.time_limit;
        termination.max_optimise_rounds = c.optimise_rounds;
      }
      const PlanResult result =
          MakePlanner(c.planner, problem, options, c.seed)->Solve(termination);
      ASSERT_EQ(result.status, PlannerStatus::kSolved) << c.problem << " " << result.message;
      EXPECT_TRUE(ValidatePlan(problem, *result.plan).passed) << c.problem;
      PlanJsonOptions json;
      json.timings = false;
      plans.push_back(PlanToJson(*result.plan, problem.hand, json));
      stats.push_back(result.stats);
    }
    for (std::size_t i = 1; i < plans.size(); ++i) {
      const std::string what = std::string(c.problem) + " " + c.planner + " seed " +
                               std::to_string(c.seed) + ", threads " + std::to_string(i + 1);
      EXPECT_EQ(plans[0], plans[i]) << what;
      EXPECT_EQ(stats[0].samples, stats[i].samples) << what;
      EXPECT_EQ(stats[0].nodes, stats[i].nodes) << what;
      EXPECT_EQ(stats[0].counters.ik_solves, stats[i].counters.ik_solves) << what;
      EXPECT_EQ(stats[0].counters.fc_tests, stats[i].counters.fc_tests) << what;
      EXPECT_EQ(stats[0].counters.collision_checks, stats[i].counters.collision_checks) << what;
    }
  }
}

TEST(SamplePoolTest, ThreadsOutOfRangeAreRejected) {
  DmpPlannerOptions options;
  options.threads = 0;
  EXPECT_THROW(options.Validate(), InputError);
  options.threads = 65;
  EXPECT_THROW(options.Validate(), InputError);
  options.threads = 64;
  EXPECT_NO_THROW(options.Validate());
}

}  // namespace
}  // namespace dexplan
