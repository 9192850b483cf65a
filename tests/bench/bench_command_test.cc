// SPDX-License-Identifier: BSD-3-Clause
// `dexplan bench` and `dexplan plan --options` in-process: bad input exits 2 with a message
// that names the place; a small batch writes its files. (The end-to-end runs of the real
// executable are the CTests bench_smoke, bench_shard_merge and bench_interrupt_resume.)
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "apps/cli.h"
#include "bench/run_record.h"
#include "tests/apps/cli_test_utils.h"
#include "tests/test_utils.h"

namespace dexplan::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using test::CliResult;
using test::RunCli;

const std::string kTiny = DEXPLAN_SOURCE_DIR "/tests/bench/data/tiny_sphere.yaml";
const std::string kSphere = dexplan::test::SeedProblemFile("sphere_reorientation");

class BenchCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dexplan_bench_command_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(BenchCommandTest, RunsABatchAndWritesItsFiles) {
  const CliResult r =
      RunCli({"bench", kTiny, "--out", (dir_ / "out").string(), "--runs", "2", "--jobs", "2"});
  ASSERT_EQ(r.code, kExitSuccess) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("2 runs"));
  EXPECT_THAT(r.err, HasSubstr("[2/2] sphere.dmp run"));  // plain progress lines (no tty)
  const auto records = ReadRunsCsv(dir_ / "out" / "runs.csv");
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].run, 0);
  EXPECT_EQ(records[1].run, 1);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "summary.md"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "ompl" / "sphere.dmp.log"));
}

// A runs.csv from before the `valid` column: --resume keeps its rows (with `valid` empty) and
// the file ends with the current header. (That the header is rewritten before the first
// append, so a batch killed by SIGKILL leaves a consistent file, this does not see: the end
// of the batch rewrites the file anyway.)
TEST_F(BenchCommandTest, ResumeIntoARunsCsvWithoutTheValidColumnKeepsItsRows) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli({"bench", kTiny, "--out", out.string(), "--runs", "1"}).code, kExitSuccess);
  // Drop column 17 (`valid`; no earlier field holds a comma) of every line.
  std::ifstream in(out / "runs.csv");
  std::string legacy, line;
  while (std::getline(in, line)) {
    std::size_t start = 0;
    for (int i = 0; i < 16; ++i) start = line.find(',', start) + 1;
    legacy += line.erase(start, line.find(',', start) + 1 - start) + "\n";
  }
  in.close();
  ASSERT_EQ(legacy.find("valid"), std::string::npos);
  std::ofstream(out / "runs.csv") << legacy;
  ASSERT_EQ(ReadRunsCsv(out / "runs.csv").front().valid, "");

  const CliResult r = RunCli({"bench", kTiny, "--out", out.string(), "--runs", "2", "--resume"});
  ASSERT_EQ(r.code, kExitSuccess) << r.out << r.err;
  std::ifstream again(out / "runs.csv");
  std::getline(again, line);
  EXPECT_EQ(line + "\n", RunCsvHeader());
  const auto records = ReadRunsCsv(out / "runs.csv");
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].valid, "");  // the old row: never re-checked
  ASSERT_TRUE(records[1].solved()) << records[1].message;
  EXPECT_EQ(records[1].valid, "true") << records[1].message;
}

TEST_F(BenchCommandTest, BadArgumentsAndFilesExitTwo) {
  const std::string out = (dir_ / "out").string();
  EXPECT_EQ(RunCli({"bench", kTiny}).code, kExitBadInput);  // no --out
  EXPECT_EQ(RunCli({"bench", "--out", out}).code, kExitBadInput);  // no file
  const CliResult shard = RunCli({"bench", kTiny, "--out", out, "--shard", "3/2"});
  EXPECT_EQ(shard.code, kExitBadInput);
  EXPECT_THAT(shard.err, HasSubstr("--shard"));
  EXPECT_EQ(RunCli({"bench", kTiny, "--out", out, "--shard", "two"}).code, kExitBadInput);
  const CliResult only = RunCli({"bench", kTiny, "--out", out, "--only", "box.*"});
  EXPECT_EQ(only.code, kExitBadInput);
  EXPECT_THAT(only.err, HasSubstr("sphere.dmp"));  // lists the experiments there are
  EXPECT_EQ(RunCli({"bench", kTiny, "--out", out, "--jobs", "0"}).code, kExitBadInput);
  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "runs: 2\nproblems: {sphere: " << kSphere
                     << "}\nexperiments:\n  - {problems: sphere, planners: dmp, seeds: 3}\n";
  const CliResult key = RunCli({"bench", bad.string(), "--out", out});
  EXPECT_EQ(key.code, kExitBadInput);
  EXPECT_THAT(key.err, HasSubstr(bad.string() + ":4"));
  EXPECT_THAT(key.err, HasSubstr("'seeds'"));
  const CliResult merge = RunCli({"bench", "merge", (dir_ / "nothing").string(), "--out", out});
  EXPECT_EQ(merge.code, kExitBadInput);
  EXPECT_THAT(merge.err, HasSubstr("runs.csv"));
}

// --optimise-time replaces every experiment's optimise_time; runs.csv records it.
TEST_F(BenchCommandTest, OptimiseTimeOverridesTheFileAndIsChecked) {
  const std::string out = (dir_ / "out").string();
  const CliResult r =
      RunCli({"bench", kTiny, "--out", out, "--runs", "1", "--optimise-time", "0.25"});
  ASSERT_EQ(r.code, kExitSuccess) << r.out << r.err;
  const auto records = ReadRunsCsv(dir_ / "out" / "runs.csv");
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].optimise_time_s, 0.25);
  for (const char* bad : {"-1", "nan", "inf"}) {
    const CliResult e = RunCli({"bench", kTiny, "--out", out, "--optimise-time", bad});
    EXPECT_EQ(e.code, kExitBadInput) << bad;
    EXPECT_THAT(e.err, HasSubstr("--optimise-time: expected a finite number of seconds >= 0"))
        << e.err;
  }
  const CliResult text = RunCli({"bench", kTiny, "--out", out, "--optimise-time", "soon"});
  EXPECT_EQ(text.code, kExitBadInput);
  EXPECT_THAT(text.err, HasSubstr("--optimise-time")) << text.err;
}

TEST_F(BenchCommandTest, PlanTakesPlannerOptionsFromYaml) {
  const fs::path bad = dir_ / "bad_options.yaml";
  std::ofstream(bad) << "neighbors: 4\nlocal:\n  lift_hieght: 0.02\n";
  const CliResult r = RunCli({"plan", kSphere, "--options", bad.string(), "--quiet"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_THAT(r.err, HasSubstr(bad.string() + ":3"));
  EXPECT_THAT(r.err, HasSubstr("'lift_hieght'"));
  const fs::path range = dir_ / "range.yaml";
  std::ofstream(range) << "max_nodes: 1\n";
  EXPECT_EQ(RunCli({"plan", kSphere, "--options", range.string()}).code, kExitBadInput);
  // The options reach the planner: a node cap of 2 (start and goal) stops it at once unless
  // start and goal connect directly.
  const fs::path cap = dir_ / "cap.yaml";
  std::ofstream(cap) << "max_nodes: 2\n";
  const CliResult capped =
      RunCli({"plan", kSphere, "--options", cap.string(), "--quiet", "--seed", "3"});
  EXPECT_THAT(capped.out, HasSubstr("graph       2 nodes")) << capped.out << capped.err;
}

}  // namespace
}  // namespace dexplan::cli
