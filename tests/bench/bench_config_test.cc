// SPDX-License-Identifier: BSD-3-Clause
#include "bench/bench_config.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"
#include "core/random.h"

namespace dexplan {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class BenchConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dexplan_bench_config_" + std::to_string(::testing::UnitTest::GetInstance()
                                                          ->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path file = dir_ / name;
    std::ofstream(file) << text;
    return file;
  }

  std::string ErrorOf(const std::string& text) {
    try {
      LoadBenchConfig(Write("bench.yaml", text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }

  static std::string Problems() {
    return std::string("problems:\n  sphere: ") + DEXPLAN_SOURCE_DIR +
           "/configs/problems/sphere_reorientation.yaml\n  box: box.yaml\n";
  }

  fs::path dir_;
};

TEST_F(BenchConfigTest, ExpandsProblemsTimesPlannersTimesParameterSets) {
  Write("fast.yaml", "neighbors: 4\n");
  const BenchConfig config = LoadBenchConfig(Write("bench.yaml", Problems() + R"(
runs: 7
base_seed: 3
time_limit: 12
parameter_sets:
  few: {max_nodes: 100}
  fast: fast.yaml
experiments:
  - problems: [sphere, box]
    planners: [dmp, classic]
  - problems: sphere
    planners: dmp
    parameters: [few, fast]
    runs: 2
    memory_limit: 0
    validate: false
)"));
  EXPECT_EQ(config.name, "bench");
  ASSERT_EQ(config.experiments.size(), 6u);
  const std::vector<std::string> names = {"sphere.dmp",     "sphere.classic",
                                          "box.dmp",        "box.classic",
                                          "sphere.dmp.few", "sphere.dmp.fast"};
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(config.experiments[i].name, names[i]);
  const BenchExperiment& box = config.experiments[2];
  EXPECT_EQ(box.problem, "box");
  EXPECT_EQ(box.problem_file, dir_ / "box.yaml");  // relative to the benchmark file
  EXPECT_EQ(box.planner, "dmp");
  EXPECT_EQ(box.params, "default");
  EXPECT_EQ(box.runs, 7);
  EXPECT_EQ(box.base_seed, 3u);
  EXPECT_EQ(box.time_limit, 12.0);
  EXPECT_EQ(box.memory_limit, 4096.0);
  EXPECT_EQ(box.options.max_nodes, DmpPlannerOptions{}.max_nodes);
  const BenchExperiment& few = config.experiments[4];
  EXPECT_EQ(few.options.max_nodes, 100);
  EXPECT_EQ(few.runs, 2);
  EXPECT_EQ(few.memory_limit, 0.0);
  EXPECT_FALSE(few.validate);
  EXPECT_TRUE(box.validate);  // the default
  EXPECT_EQ(few.time_limit, 12.0);
  EXPECT_EQ(config.experiments[5].options.neighbors, 4);
}

TEST_F(BenchConfigTest, ErrorsNameFileLineAndKey) {
  const std::string unknown = ErrorOf(Problems() + "experiments:\n  - problems: sphere\n"
                                                   "    planners: dmp\n    run: 3\n");
  EXPECT_THAT(unknown, HasSubstr("bench.yaml:7"));
  EXPECT_THAT(unknown, HasSubstr("'run'"));
  EXPECT_THAT(ErrorOf(Problems() + "experiments:\n  - problems: cube\n    planners: dmp\n"),
              HasSubstr("a name from 'problems'"));
  EXPECT_THAT(ErrorOf(Problems() + "experiments:\n  - problems: sphere\n    planners: rrt\n"),
              HasSubstr("dmp or classic"));
  EXPECT_THAT(ErrorOf(Problems() + "experiments:\n  - problems: sphere\n    planners: dmp\n"
                                   "    parameters: fancy\n"),
              HasSubstr("parameter_sets"));
  EXPECT_THAT(ErrorOf(Problems() + "experiments:\n  - {problems: sphere, planners: dmp}\n"
                                   "  - {problems: sphere, planners: dmp}\n"),
              HasSubstr("'sphere.dmp' is listed twice"));
  EXPECT_THAT(ErrorOf(Problems() + "time_limit: 0\nexperiments:\n  - {problems: sphere, "
                                   "planners: dmp}\n"),
              HasSubstr("time_limit"));
  EXPECT_THAT(ErrorOf(Problems() + "parameter_sets:\n  bad: {alpha_strat: 0.5}\n"
                                   "experiments:\n  - {problems: sphere, planners: dmp}\n"),
              HasSubstr("'alpha_strat'"));
  EXPECT_THAT(ErrorOf(Problems()), HasSubstr("experiments"));
  EXPECT_THAT(ErrorOf(Problems() + "validate: sometimes\nexperiments:\n  - {problems: sphere, "
                                   "planners: dmp}\n"),
              HasSubstr("validate"));
}

TEST_F(BenchConfigTest, OptimiseTimeHasATopLevelDefaultAndPerEntryOverrides) {
  const BenchConfig config = LoadBenchConfig(Write("bench.yaml", Problems() + R"(
optimise_time: 2.5
experiments:
  - {problems: sphere, planners: dmp}
  - {problems: box, planners: dmp, optimise_time: 0}
  - {problems: box, planners: classic, optimise_time: 0.125}
)"));
  ASSERT_EQ(config.experiments.size(), 3u);
  EXPECT_EQ(config.experiments[0].optimise_time, 2.5);
  EXPECT_EQ(config.experiments[1].optimise_time, 0.0);
  EXPECT_EQ(config.experiments[2].optimise_time, 0.125);
  EXPECT_EQ(config.experiments[2].time_limit, 60.0);  // the other settings unchanged
  const BenchConfig plain = LoadBenchConfig(
      Write("plain.yaml", Problems() + "experiments:\n  - {problems: sphere, planners: dmp}\n"));
  EXPECT_EQ(plain.experiments[0].optimise_time, 0.0);  // the default: off
  // Negative, not a number, infinite, text: an error naming the file, line and key.
  for (const std::string bad : {"-1", ".nan", ".inf", "soon"}) {
    const std::string top =
        ErrorOf(Problems() + "optimise_time: " + bad +
                "\nexperiments:\n  - {problems: sphere, planners: dmp}\n");
    EXPECT_THAT(top, HasSubstr("bench.yaml:4: optimise_time: expected")) << bad;
    EXPECT_THAT(top, HasSubstr("'" + bad + "'")) << top;
    const std::string entry =
        ErrorOf(Problems() + "experiments:\n  - problems: sphere\n    planners: dmp\n"
                             "    optimise_time: " + bad + "\n");
    EXPECT_THAT(entry, HasSubstr("bench.yaml:7: ")) << entry;
    EXPECT_THAT(entry, HasSubstr("optimise_time: expected")) << entry;
  }
  EXPECT_THAT(ErrorOf(Problems() + "optimise_time: -1\nexperiments:\n  - {problems: sphere, "
                                   "planners: dmp}\n"),
              HasSubstr("expected an optimisation time >= 0 (s; 0: off), got '-1'"));
}

TEST_F(BenchConfigTest, SelectsByGlobAndRejectsPatternsThatMatchNothing) {
  const BenchConfig config = LoadBenchConfig(Write("bench.yaml", Problems() + R"(
experiments:
  - problems: [sphere, box]
    planners: [dmp, classic]
)"));
  const auto spheres = SelectExperiments(config.experiments, {"sphere.*"});
  ASSERT_EQ(spheres.size(), 2u);
  EXPECT_EQ(spheres[0].name, "sphere.dmp");
  EXPECT_EQ(spheres[1].name, "sphere.classic");
  EXPECT_EQ(SelectExperiments(config.experiments, {"box.dmp", "sphere.classic"}).size(), 2u);
  EXPECT_EQ(SelectExperiments(config.experiments, {}).size(), 4u);
  try {
    SelectExperiments(config.experiments, {"pencil.*"});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("pencil.*"));
    EXPECT_THAT(e.what(), HasSubstr("box.classic"));
  }
}

TEST_F(BenchConfigTest, RunListUsesEachExperimentsRunsOrTheOverride) {
  const BenchConfig config = LoadBenchConfig(Write("bench.yaml", Problems() + R"(
base_seed: 5
experiments:
  - {problems: sphere, planners: dmp, runs: 3}
  - {problems: box, planners: dmp, runs: 2}
)"));
  const auto runs = MakeBenchRuns(config.experiments);
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_EQ(runs[2].experiment, "sphere.dmp");
  EXPECT_EQ(runs[2].run, 2);
  EXPECT_EQ(runs[2].seed, DeriveSeed(5, 2));
  EXPECT_EQ(runs[3].experiment, "box.dmp");
  EXPECT_EQ(runs[3].seed, DeriveSeed(5, 0));
  EXPECT_EQ(MakeBenchRuns(config.experiments, 10).size(), 20u);
}

TEST_F(BenchConfigTest, ShippedBenchmarksLoad) {
  const BenchConfig seed =
      LoadBenchConfig(fs::path(DEXPLAN_SOURCE_DIR) / "configs/benchmarks/seed_tables.yaml");
  ASSERT_EQ(seed.experiments.size(), 5u);
  for (const BenchExperiment& e : seed.experiments) {
    EXPECT_EQ(e.runs, 200) << e.name;
    EXPECT_EQ(e.time_limit, 60.0) << e.name;
    EXPECT_TRUE(fs::exists(e.problem_file)) << e.problem_file;
  }
  EXPECT_EQ(seed.experiments[4].name, "pencil.dmp");
  EXPECT_EQ(LoadBenchConfig(fs::path(DEXPLAN_SOURCE_DIR) / "configs/benchmarks/smoke.yaml")
                .experiments.size(),
            5u);
}

}  // namespace
}  // namespace dexplan
