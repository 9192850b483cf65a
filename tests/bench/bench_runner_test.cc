// SPDX-License-Identifier: BSD-3-Clause
#include "bench/bench_runner.h"

#include <atomic>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/random.h"
#include "tests/test_utils.h"

namespace dexplan {
namespace {

class BenchRunnerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    problem_ = new Problem(test::SeedProblem("sphere_reorientation"));
  }
  static void TearDownTestSuite() { delete problem_; }

  static BenchExperiment Experiment() {
    BenchExperiment e;
    e.name = "sphere.dmp";
    e.problem = "sphere";
    e.planner = "dmp";
    e.params = "default";
    e.time_limit = test::Scaled(20.0);
    e.kill_grace = 5.0;
    return e;
  }

  static std::vector<BenchTask> Tasks(const BenchExperiment& e, int n) {
    std::vector<BenchTask> tasks;
    for (const RunSpec& spec : MakeRuns(e.name, n, 11)) tasks.push_back({spec, &e, problem_});
    return tasks;
  }

  static Problem* problem_;
};

Problem* BenchRunnerTest::problem_ = nullptr;

TEST_F(BenchRunnerTest, RunsEachTaskInItsOwnProcessAndRecordsIt) {
  BenchExperiment e = Experiment();
  e.optimise_time = 0.125;  // passed to the planner, and recorded in every run's row
  const auto tasks = Tasks(e, 3);
  std::vector<RunRecord> records;
  BatchOptions options;
  options.jobs = 2;
  options.on_record = [&](const RunRecord& r) { records.push_back(r); };
  const BatchOutcome outcome = RunBatch(tasks, options);
  EXPECT_EQ(outcome.finished, 3);
  EXPECT_FALSE(outcome.stopped);
  ASSERT_EQ(records.size(), 3u);
  std::set<int> runs;
  for (const RunRecord& r : records) {
    runs.insert(r.run);
    EXPECT_EQ(r.seed, DeriveSeed(11, r.run));
    EXPECT_EQ(r.experiment, "sphere.dmp");
    EXPECT_EQ(r.planner, "dmp");
    // The sphere solves far within its limit; a solved run is what makes the check of
    // `valid` below a check.
    EXPECT_EQ(r.status, "solved") << r.message;
    ASSERT_TRUE(r.stats.has_value());
    EXPECT_GE(r.stats->nodes, 2);
    EXPECT_EQ(r.time_s, r.stats->time_total);
    EXPECT_GT(r.stats->time_graph, 0.0);  // the timings reach the batch process
    EXPECT_GT(r.max_rss_mb, 0.0);
    EXPECT_EQ(r.time_limit_s, e.time_limit);
    EXPECT_EQ(r.optimise_time_s, e.optimise_time);
    // Every solved plan is re-checked by ValidatePlan in the run's process.
    EXPECT_EQ(r.valid, r.solved() ? "true" : "") << r.message;
  }
  EXPECT_EQ(runs, (std::set<int>{0, 1, 2}));
}

TEST_F(BenchRunnerTest, SameSeedGivesTheSameRunInAnotherProcess) {
  const BenchExperiment e = Experiment();
  const auto tasks = Tasks(e, 1);
  std::vector<RunRecord> records;
  BatchOptions options;
  options.on_record = [&](const RunRecord& r) { records.push_back(r); };
  RunBatch(tasks, options);
  RunBatch(tasks, options);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].status, "solved") << records[0].message;
  EXPECT_EQ(records[0].status, records[1].status);
  ASSERT_TRUE(records[0].stats.has_value());
  ASSERT_TRUE(records[1].stats.has_value());
  const PlanStatistics& a = *records[0].stats;
  const PlanStatistics& b = *records[1].stats;
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.regrasps, b.regrasps);
  EXPECT_EQ(a.counters.ik_solves, b.counters.ik_solves);
  EXPECT_EQ(a.path_length, b.path_length);
}

TEST_F(BenchRunnerTest, ARunOverItsMemoryLimitIsACrashAndTheBatchGoesOn) {
  if (!MemoryLimitsEnforced()) GTEST_SKIP() << "no RLIMIT_AS under AddressSanitizer";
  BenchExperiment starved = Experiment();
  starved.memory_limit = 1.0;  // MiB of address space: nothing fits
  const BenchExperiment fine = Experiment();
  std::vector<BenchTask> tasks = Tasks(starved, 1);
  const auto more = Tasks(fine, 1);
  tasks.insert(tasks.end(), more.begin(), more.end());
  std::vector<RunRecord> records;
  BatchOptions options;
  options.on_record = [&](const RunRecord& r) { records.push_back(r); };
  RunBatch(tasks, options);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].status, "crash");
  EXPECT_FALSE(records[0].message.empty());
  EXPECT_FALSE(records[0].stats.has_value());  // the process died before reporting any
  EXPECT_NE(records[1].status, "crash") << records[1].message;
  EXPECT_TRUE(records[1].stats.has_value());
}

// Whether the planner stops itself at its limit or the batch kills it at limit + grace (here
// both 1 ms, so either may come first), the run is a timeout, not a crash.
TEST_F(BenchRunnerTest, ARunOverItsTimeLimitIsATimeout) {
  BenchExperiment e = Experiment();
  e.time_limit = 1e-3;
  e.kill_grace = 0.0;
  e.options.max_nodes = 1000000;
  std::vector<RunRecord> records;
  BatchOptions options;
  options.on_record = [&](const RunRecord& r) { records.push_back(r); };
  RunBatch(Tasks(e, 1), options);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].status, "timeout") << records[0].message;
}

TEST_F(BenchRunnerTest, AStopRequestLaunchesNothingMore) {
  const BenchExperiment e = Experiment();
  std::atomic<bool> stop{true};
  int recorded = 0;
  BatchOptions options;
  options.stop = &stop;
  options.on_record = [&](const RunRecord&) { ++recorded; };
  const BatchOutcome outcome = RunBatch(Tasks(e, 3), options);
  EXPECT_TRUE(outcome.stopped);
  EXPECT_EQ(outcome.finished, 0);
  EXPECT_EQ(recorded, 0);
}

TEST_F(BenchRunnerTest, ValidateFalseLeavesTheValidColumnEmpty) {
  BenchExperiment e = Experiment();
  e.validate = false;
  const RunRecord unchecked = ExecuteRun(Tasks(e, 1).front());
  ASSERT_TRUE(unchecked.solved()) << unchecked.message;
  EXPECT_EQ(unchecked.valid, "");
  e.validate = true;
  const RunRecord checked = ExecuteRun(Tasks(e, 1).front());
  ASSERT_TRUE(checked.solved()) << checked.message;
  EXPECT_EQ(checked.valid, "true") << checked.message;
  // Validation does not touch the run.
  ASSERT_TRUE(checked.stats && unchecked.stats);
  EXPECT_EQ(checked.stats->nodes, unchecked.stats->nodes);
  EXPECT_EQ(unchecked.stats->time_validate, 0.0);
}

TEST_F(BenchRunnerTest, ZeroJobsIsAnInputError) {
  BatchOptions options;
  options.jobs = 0;
  EXPECT_THROW(RunBatch({}, options), InputError);
}

}  // namespace
}  // namespace dexplan
