// SPDX-License-Identifier: BSD-3-Clause
#include "bench/run_record.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bench/bench_report.h"
#include "core/errors.h"

namespace dexplan {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Statistics with every field set to a distinct value; the times are not exactly
// representable in short decimal.
PlanStatistics SampleStatistics() {
  PlanStatistics s;
  s.time_total = 0.1 + 0.2;
  s.time_graph = 1.1 * 1.1;
  s.time_sampling = 1.0 / 7.0;
  s.time_search = 0.0625 / 3.0;
  s.time_decompose = 2.0 / 9.0;
  s.time_minimise = 1.0 / 11.0;
  s.time_smooth = 1.0 / 13.0;
  s.time_validate = 1.0 / 17.0;
  s.nodes = 41;
  s.edges = 60;
  s.components = 2;
  s.samples = 80;
  s.counters.ik_solves = 123456789012;
  s.counters.fc_tests = 55;
  s.counters.collision_checks = 66;
  s.regrasps = 9;
  s.regrasps_before_minimisation = 17;
  s.path_length = 1.0 / 3.0;
  s.path_length_before_smoothing = 2.0 / 3.0;
  s.rotation_travelled = 3.5;
  s.start_goal_angle = M_PI;
  s.short_transfers = 2;
  s.regrasps_lower_bound = 4;
  s.min_eps_l1 = 0.00025;
  s.min_friction = 0.5;
  s.max_approach_angle = 1.25;
  s.first_cost = 9.0 + 1.0 / 3.0;
  s.first_cost_time = 0.1 + 0.05;
  s.final_cost = 7.25;
  s.final_cost_time = 0.2 + 0.1;
  s.optimise_rounds = 6;
  s.cost_history = {{0.1 + 0.05, 9.0 + 1.0 / 3.0}, {0.25, 8.5}, {0.2 + 0.1, 7.25}};
  return s;
}

RunRecord Sample() {
  RunRecord r;
  r.experiment = "sphere.dmp";
  r.problem = "sphere";
  r.planner = "dmp";
  r.run = 3;
  r.seed = 18446744073709551557ull;  // needs all 64 bits
  r.status = "solved";
  r.time_s = 0.1 + 0.2;  // not exactly representable in short decimal
  r.stats = SampleStatistics();
  r.valid = "true";
  r.params = "default";
  r.time_limit_s = 60;
  r.optimise_time_s = 2.5;
  r.memory_limit_mb = 4096;
  r.max_rss_mb = 123.5;
  r.host = "node-1";
  r.start_time = "2026-12-13T21:00:00Z";
  r.message = "a, \"quoted\"\nmessage";
  return r;
}

// The record's own fields (not `message`, which the CSV writes on one line, nor `stats`).
void ExpectSameFields(const RunRecord& a, const RunRecord& b) {
  EXPECT_EQ(a.experiment, b.experiment);
  EXPECT_EQ(a.problem, b.problem);
  EXPECT_EQ(a.planner, b.planner);
  EXPECT_EQ(a.run, b.run);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.params, b.params);
  EXPECT_EQ(a.time_limit_s, b.time_limit_s);
  EXPECT_EQ(a.optimise_time_s, b.optimise_time_s);
  EXPECT_EQ(a.memory_limit_mb, b.memory_limit_mb);
  EXPECT_EQ(a.max_rss_mb, b.max_rss_mb);
  EXPECT_EQ(a.host, b.host);
  EXPECT_EQ(a.start_time, b.start_time);
}

// The statistics that runs.csv has columns for.
void ExpectSameCsvStatistics(const PlanStatistics& a, const PlanStatistics& b) {
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.components, b.components);
  EXPECT_EQ(a.regrasps, b.regrasps);
  EXPECT_EQ(a.regrasps_before_minimisation, b.regrasps_before_minimisation);
  EXPECT_EQ(a.counters.ik_solves, b.counters.ik_solves);
  EXPECT_EQ(a.counters.fc_tests, b.counters.fc_tests);
  EXPECT_EQ(a.counters.collision_checks, b.counters.collision_checks);
  EXPECT_EQ(a.path_length, b.path_length);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.time_graph, b.time_graph);
  EXPECT_EQ(a.time_search, b.time_search);
  EXPECT_EQ(a.rotation_travelled, b.rotation_travelled);
  EXPECT_EQ(a.start_goal_angle, b.start_goal_angle);
  EXPECT_EQ(a.short_transfers, b.short_transfers);
  EXPECT_EQ(a.regrasps_lower_bound, b.regrasps_lower_bound);
  EXPECT_EQ(a.min_eps_l1, b.min_eps_l1);
  EXPECT_EQ(a.min_friction, b.min_friction);
  EXPECT_EQ(a.max_approach_angle, b.max_approach_angle);
  EXPECT_EQ(a.first_cost, b.first_cost);
  EXPECT_EQ(a.first_cost_time, b.first_cost_time);
  EXPECT_EQ(a.final_cost, b.final_cost);
  EXPECT_EQ(a.final_cost_time, b.final_cost_time);
  EXPECT_EQ(a.optimise_rounds, b.optimise_rounds);
  ASSERT_EQ(a.cost_history.size(), b.cost_history.size());
  for (std::size_t i = 0; i < a.cost_history.size(); ++i) {
    EXPECT_EQ(a.cost_history[i].time, b.cost_history[i].time) << i;
    EXPECT_EQ(a.cost_history[i].cost, b.cost_history[i].cost) << i;
  }
}

// Every field of the statistics.
void ExpectSameStatistics(const PlanStatistics& a, const PlanStatistics& b) {
  ExpectSameCsvStatistics(a, b);
  EXPECT_EQ(a.time_total, b.time_total);
  EXPECT_EQ(a.time_sampling, b.time_sampling);
  EXPECT_EQ(a.time_decompose, b.time_decompose);
  EXPECT_EQ(a.time_minimise, b.time_minimise);
  EXPECT_EQ(a.time_smooth, b.time_smooth);
  EXPECT_EQ(a.time_validate, b.time_validate);
  EXPECT_EQ(a.path_length_before_smoothing, b.path_length_before_smoothing);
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
  crashed.stats.reset();
  crashed.valid = "";
  crashed.message = "killed by signal 11";
  WriteRunsCsv(dir_ / "runs.csv", {Sample(), crashed});
  const auto back = ReadRunsCsv(dir_ / "runs.csv");
  ASSERT_EQ(back.size(), 2u);
  ExpectSameFields(back[0], Sample());
  EXPECT_EQ(back[0].message, "a, \"quoted\" message");
  ASSERT_TRUE(back[0].stats.has_value());
  ExpectSameCsvStatistics(*back[0].stats, SampleStatistics());
  // The statistics without a column read as 0.
  EXPECT_EQ(back[0].stats->time_total, 0.0);
  EXPECT_EQ(back[0].stats->time_sampling, 0.0);
  EXPECT_EQ(back[0].stats->time_validate, 0.0);
  EXPECT_EQ(back[0].stats->path_length_before_smoothing, 0.0);
  ExpectSameFields(back[1], crashed);
  EXPECT_EQ(back[1].message, crashed.message);
  EXPECT_FALSE(back[1].stats.has_value());
  // The statistics columns of a run without statistics are empty.
  const std::string row = ToCsvRow(crashed);
  EXPECT_NE(row.find(",crash,0.30000000000000004,,,,,,,,,,"), std::string::npos) << row;
  EXPECT_NE(row.find(",default,,,,,,,,,,,,,,,,,60,2.5,4096,"), std::string::npos) << row;
}

TEST_F(RunRecordTest, CsvRowHasTheStatisticsInTheirColumns) {
  EXPECT_EQ(ToCsvRow(Sample()),
            "sphere.dmp,sphere,dmp,3,18446744073709551557,solved,0.30000000000000004,41,60,2,"
            "9,17,123456789012,55,66,0.3333333333333333,true,default,80,1.2100000000000002,"
            "0.020833333333333332,3.5,3.141592653589793,2,4,0.00025,0.5,1.25,"
            "9.333333333333334,0.15000000000000002,7.25,0.30000000000000004,6,"
            "0.15000000000000002:9.333333333333334;0.25:8.5;0.30000000000000004:7.25,"
            "60,2.5,4096,123.5,node-1,"
            "2026-12-13T21:00:00Z,"
            "\"a, \"\"quoted\"\" message\"\n");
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
  ASSERT_TRUE(back[0].stats.has_value());
  EXPECT_EQ(back[0].stats->nodes, 46);
  EXPECT_EQ(back[0].stats->regrasps_before_minimisation, 20);
  EXPECT_EQ(back[0].stats->counters.collision_checks, 3000);
  EXPECT_EQ(back[0].stats->path_length, 0.75);
  EXPECT_EQ(back[0].params, "default");
  EXPECT_EQ(back[0].stats->samples, 90);
  EXPECT_EQ(back[0].stats->time_search, 0.125);
  EXPECT_EQ(back[0].max_rss_mb, 30.5);
  EXPECT_EQ(back[0].valid, "");
  EXPECT_FALSE(back[0].invalid());
  EXPECT_EQ(back[0].stats->rotation_travelled, 0.0);
}

TEST_F(RunRecordTest, ReadsARunsCsvFromBeforeThePlanShapeColumns) {
  // The header and a row as dexplan wrote them from `valid` up to the plan-shape columns.
  std::ofstream(dir_ / "old.csv")
      << "experiment,problem,planner,run,seed,status,time_s,nodes,edges,components,regrasps,"
         "regrasps_before_min,ik_solves,fc_tests,collision_checks,path_length,valid,params,"
         "samples,time_graph_s,time_search_s,time_limit_s,memory_limit_mb,max_rss_mb,host,"
         "start_time,message\n"
         "box.dmp,box,dmp,7,42,solved,0.5,46,80,1,12,20,1000,200,3000,0.75,true,default,90,"
         "0.25,0.125,60,4096,30.5,h,2026-12-13T21:00:00Z,\n";
  const auto back = ReadRunsCsv(dir_ / "old.csv");
  ASSERT_EQ(back.size(), 1u);
  ASSERT_TRUE(back[0].stats.has_value());
  EXPECT_EQ(back[0].stats->regrasps, 12);
  EXPECT_EQ(back[0].valid, "true");
  EXPECT_EQ(back[0].max_rss_mb, 30.5);
  EXPECT_EQ(back[0].stats->rotation_travelled, 0.0);
  // The shape was not recorded: written back, its columns stay empty (not 0), and the
  // report leaves the run out of the shape rows ("–").
  EXPECT_FALSE(back[0].shape_recorded);
  // The row has no quoted fields: its fields are what lies between the commas.
  std::vector<std::string> fields(1);
  for (char c : ToCsvRow(back[0])) {
    if (c == ',') {
      fields.emplace_back();
    } else if (c != '\n') {
      fields.back() += c;
    }
  }
  const std::vector<std::string>& columns = RunCsvColumns();
  for (const char* column : {"rotation_rad", "start_goal_angle_rad", "short_transfers",
                             "regrasps_lower_bound"}) {
    const auto at = std::find(columns.begin(), columns.end(), column) - columns.begin();
    EXPECT_EQ(fields.at(static_cast<std::size_t>(at)), "") << column;
  }
  EXPECT_THAT(SummaryMarkdown(back), HasSubstr("| object rotation (deg) | – | – | – |"));
  EXPECT_EQ(back[0].stats->regrasps_lower_bound, 0);
  // Columns in another order are not an older header.
  std::ofstream(dir_ / "swapped.csv")
      << "problem,experiment,planner,run,seed,status,time_s,nodes,edges,components,regrasps,"
         "regrasps_before_min,ik_solves,fc_tests,collision_checks,path_length,valid,params,"
         "samples,time_graph_s,time_search_s,time_limit_s,memory_limit_mb,max_rss_mb,host,"
         "start_time,message\n";
  EXPECT_THROW(ReadRunsCsv(dir_ / "swapped.csv"), InputError);
}

TEST_F(RunRecordTest, ReadsARunsCsvFromBeforeTheCostColumns) {
  // The header and a row as dexplan wrote them before the anytime improvement's columns.
  std::ofstream(dir_ / "old.csv")
      << "experiment,problem,planner,run,seed,status,time_s,nodes,edges,components,regrasps,"
         "regrasps_before_min,ik_solves,fc_tests,collision_checks,path_length,valid,params,"
         "samples,time_graph_s,time_search_s,rotation_rad,start_goal_angle_rad,short_transfers,"
         "regrasps_lower_bound,min_eps_l1,min_friction,max_approach_angle_rad,time_limit_s,"
         "memory_limit_mb,max_rss_mb,host,start_time,message\n"
         "box.dmp,box,dmp,7,42,solved,0.5,46,80,1,12,20,1000,200,3000,0.75,true,default,90,"
         "0.25,0.125,3.5,1.5,1,4,0.001,0.4,1.2,60,4096,30.5,h,2026-12-13T21:00:00Z,\n";
  const auto back = ReadRunsCsv(dir_ / "old.csv");
  ASSERT_EQ(back.size(), 1u);
  ASSERT_TRUE(back[0].stats.has_value());
  EXPECT_EQ(back[0].stats->max_approach_angle, 1.2);
  EXPECT_EQ(back[0].time_limit_s, 60.0);
  EXPECT_EQ(back[0].memory_limit_mb, 4096.0);
  EXPECT_EQ(back[0].optimise_time_s, 0.0);
  EXPECT_EQ(back[0].stats->first_cost, 0.0);
  EXPECT_EQ(back[0].stats->optimise_rounds, 0);
  EXPECT_TRUE(back[0].stats->cost_history.empty());
}

TEST_F(RunRecordTest, CostHistoryFieldsAreCheckedAndMayBeEmpty) {
  RunRecord r = Sample();
  r.stats->cost_history.clear();  // no plan found: no point
  WriteRunsCsv(dir_ / "empty.csv", {r});
  const auto back = ReadRunsCsv(dir_ / "empty.csv");
  ASSERT_EQ(back.size(), 1u);
  ASSERT_TRUE(back[0].stats.has_value());
  EXPECT_TRUE(back[0].stats->cost_history.empty());
  EXPECT_EQ(back[0].stats->optimise_rounds, 6);
  for (const std::string bad : {"0.25:8.5;0.3", "0.25:8.5;", "0.25:x", "1;2"}) {
    std::string row = ToCsvRow(Sample());
    const std::string good =
        "0.15000000000000002:9.333333333333334;0.25:8.5;0.30000000000000004:7.25";
    row.replace(row.find(good), good.size(), bad);
    std::ofstream(dir_ / "bad_history.csv") << RunCsvHeader() << row;
    try {
      ReadRunsCsv(dir_ / "bad_history.csv");
      ADD_FAILURE() << "no error for " << bad;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("bad_history.csv:2: column cost_history")) << bad;
    }
  }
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

TEST_F(RunRecordTest, JsonLineRoundTripIsExactWithAndWithoutStatistics) {
  const std::string line = ToJsonLine(Sample());
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1);
  const RunRecord back = FromJsonLine(line);
  ExpectSameFields(back, Sample());
  EXPECT_EQ(back.message, Sample().message);
  ASSERT_TRUE(back.stats.has_value());
  ExpectSameStatistics(*back.stats, SampleStatistics());

  RunRecord crashed = Sample();
  crashed.status = "crash";
  crashed.stats.reset();
  const RunRecord crashed_back = FromJsonLine(ToJsonLine(crashed));
  ExpectSameFields(crashed_back, crashed);
  EXPECT_FALSE(crashed_back.stats.has_value());
}

TEST_F(RunRecordTest, MalformedJsonLinesAreInputErrors) {
  EXPECT_THROW(FromJsonLine("{\"experiment\": 1}"), InputError);
  EXPECT_THROW(FromJsonLine("not json"), InputError);
  // A record without its `stats` key, and one whose statistics break a check of a plan
  // file's `statistics`.
  const std::string line = ToJsonLine(Sample());
  ASSERT_NE(line.find("\"stats\":"), std::string::npos) << line;
  ASSERT_NE(line.find("\"nodes\":41,"), std::string::npos) << line;
  std::string no_stats = line;
  no_stats.replace(no_stats.find("\"stats\":"), 8, "\"other\":");
  EXPECT_THROW(FromJsonLine(no_stats), InputError);
  std::string negative = line;
  negative.replace(negative.find("\"nodes\":41,"), 11, "\"nodes\":-1,");
  try {
    FromJsonLine(negative);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("run record: stats: nodes: expected an integer in [0,"));
  }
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
