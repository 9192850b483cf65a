// SPDX-License-Identifier: BSD-3-Clause
#include "bench/run_record.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/errors.h"

namespace dexplan {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

RunRecord Sample() {
  RunRecord r;
  r.experiment = "sphere.dmp";
  r.problem = "sphere";
  r.planner = "dmp";
  r.run = 3;
  r.seed = 18446744073709551557ull;  // needs all 64 bits
  r.status = "solved";
  r.time_s = 0.1 + 0.2;  // not exactly representable in short decimal
  r.has_stats = true;
  r.nodes = 41;
  r.edges = 60;
  r.components = 1;
  r.regrasps = 9;
  r.regrasps_before_min = 17;
  r.ik_solves = 123456789012;
  r.fc_tests = 55;
  r.collision_checks = 66;
  r.path_length = 1.0 / 3.0;
  r.valid = "true";
  r.params = "default";
  r.samples = 80;
  r.time_graph_s = 0.125;
  r.time_search_s = 0.0625;
  r.time_limit_s = 60;
  r.memory_limit_mb = 4096;
  r.max_rss_mb = 123.5;
  r.host = "node-1";
  r.start_time = "2026-12-13T21:00:00Z";
  r.message = "a, \"quoted\"\nmessage";
  return r;
}

void ExpectSame(const RunRecord& a, const RunRecord& b) {
  EXPECT_EQ(a.experiment, b.experiment);
  EXPECT_EQ(a.problem, b.problem);
  EXPECT_EQ(a.planner, b.planner);
  EXPECT_EQ(a.run, b.run);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.has_stats, b.has_stats);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.regrasps_before_min, b.regrasps_before_min);
  EXPECT_EQ(a.ik_solves, b.ik_solves);
  EXPECT_EQ(a.path_length, b.path_length);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.time_graph_s, b.time_graph_s);
  EXPECT_EQ(a.max_rss_mb, b.max_rss_mb);
  EXPECT_EQ(a.host, b.host);
  EXPECT_EQ(a.start_time, b.start_time);
}

class RunRecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dexplan_run_record_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RunRecordTest, HeaderStartsWithTheIssuesColumnsInOrder) {
  EXPECT_EQ(RunCsvHeader().rfind("experiment,problem,planner,run,seed,status,time_s,nodes,"
                                 "edges,components,regrasps,regrasps_before_min,ik_solves,"
                                 "fc_tests,collision_checks,path_length,",
                                 0),
            0u);
}

TEST_F(RunRecordTest, CsvRoundTripIsExactAndMessagesStayOnOneLine) {
  RunRecord crashed = Sample();
  crashed.run = 4;
  crashed.status = "crash";
  crashed.has_stats = false;
  crashed.nodes = crashed.edges = crashed.components = crashed.regrasps = 0;
  crashed.regrasps_before_min = crashed.samples = 0;
  crashed.ik_solves = crashed.fc_tests = crashed.collision_checks = 0;
  crashed.path_length = crashed.time_graph_s = crashed.time_search_s = 0.0;
  crashed.valid = "";
  crashed.message = "killed by signal 11";
  WriteRunsCsv(dir_ / "runs.csv", {Sample(), crashed});
  const auto back = ReadRunsCsv(dir_ / "runs.csv");
  ASSERT_EQ(back.size(), 2u);
  ExpectSame(back[0], Sample());
  EXPECT_EQ(back[0].message, "a, \"quoted\" message");
  ExpectSame(back[1], crashed);
  EXPECT_FALSE(back[1].has_stats);
  // The statistics columns of a run without statistics are empty.
  const std::string row = ToCsvRow(crashed);
  EXPECT_NE(row.find(",crash,0.30000000000000004,,,,,,,,,,"), std::string::npos) << row;
}

TEST_F(RunRecordTest, MalformedFilesNameTheLine) {
  std::ofstream(dir_ / "bad_header.csv") << "a,b\n";
  EXPECT_THROW(ReadRunsCsv(dir_ / "bad_header.csv"), InputError);
  std::ofstream(dir_ / "bad_row.csv") << RunCsvHeader() << ToCsvRow(Sample()) << "x,y\n";
  try {
    ReadRunsCsv(dir_ / "bad_row.csv");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad_row.csv:3"));
  }
  std::string row = ToCsvRow(Sample());
  row.replace(row.find(",41,"), 4, ",4x,");
  std::ofstream(dir_ / "bad_number.csv") << RunCsvHeader() << row;
  try {
    ReadRunsCsv(dir_ / "bad_number.csv");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad_number.csv:2: column nodes"));
  }
  EXPECT_THROW(ReadRunsCsv(dir_ / "missing.csv"), InputError);
}

TEST_F(RunRecordTest, ReadsARunsCsvFromBeforeTheValidColumn) {
  // The header and a row as dexplan wrote them before `valid` existed (the seed tables of
  // docs/results/seed-tables/runs.csv are such a file).
  std::ofstream(dir_ / "old.csv")
      << "experiment,problem,planner,run,seed,status,time_s,nodes,edges,components,regrasps,"
         "regrasps_before_min,ik_solves,fc_tests,collision_checks,path_length,params,samples,"
         "time_graph_s,time_search_s,time_limit_s,memory_limit_mb,max_rss_mb,host,start_time,"
         "message\n"
         "box.dmp,box,dmp,7,42,solved,0.5,46,80,1,12,20,1000,200,3000,0.75,default,90,0.25,"
         "0.125,60,4096,30.5,h,2026-12-13T21:00:00Z,\n";
  const auto back = ReadRunsCsv(dir_ / "old.csv");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].experiment, "box.dmp");
  EXPECT_EQ(back[0].seed, 42u);
  EXPECT_EQ(back[0].nodes, 46);
  EXPECT_EQ(back[0].path_length, 0.75);
  EXPECT_EQ(back[0].params, "default");
  EXPECT_EQ(back[0].samples, 90);
  EXPECT_EQ(back[0].max_rss_mb, 30.5);
  EXPECT_EQ(back[0].valid, "");
  EXPECT_FALSE(back[0].invalid());
}

TEST_F(RunRecordTest, AValidFieldOtherThanTrueFalseOrEmptyIsAnError) {
  RunRecord r = Sample();
  r.valid = "maybe";
  std::ofstream(dir_ / "bad_valid.csv") << RunCsvHeader() << ToCsvRow(r);
  try {
    ReadRunsCsv(dir_ / "bad_valid.csv");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad_valid.csv:2: column valid"));
  }
  r.valid = "false";
  std::ofstream(dir_ / "invalid.csv") << RunCsvHeader() << ToCsvRow(r);
  const auto back = ReadRunsCsv(dir_ / "invalid.csv");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(back[0].invalid());
}

TEST_F(RunRecordTest, JsonLineRoundTrip) {
  const std::string line = ToJsonLine(Sample());
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1);
  const RunRecord back = FromJsonLine(line);
  ExpectSame(back, Sample());
  EXPECT_EQ(back.message, Sample().message);
  EXPECT_THROW(FromJsonLine("{\"experiment\": 1}"), InputError);
  EXPECT_THROW(FromJsonLine("not json"), InputError);
}

TEST_F(RunRecordTest, SortsByExperimentThenRun) {
  std::vector<RunRecord> records(3, Sample());
  records[0].experiment = "sphere.dmp";
  records[0].run = 2;
  records[1].experiment = "box.dmp";
  records[1].run = 5;
  records[2].experiment = "sphere.dmp";
  records[2].run = 1;
  SortRecords(&records);
  EXPECT_EQ(records[0].experiment, "box.dmp");
  EXPECT_EQ(records[1].run, 1);
  EXPECT_EQ(records[2].run, 2);
}

}  // namespace
}  // namespace dexplan
