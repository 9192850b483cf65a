// SPDX-License-Identifier: BSD-3-Clause
#include "bench/bench_report.h"
#include "bench/run_record.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace dexplan {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

RunRecord Run(const std::string& planner, int run, const std::string& status, double time,
              int nodes, int regrasps) {
  RunRecord r;
  r.experiment = "sphere." + planner;
  r.problem = "sphere";
  r.planner = planner;
  r.params = "default";
  r.run = run;
  r.seed = 100 + run;
  r.status = status;
  r.time_s = time;
  if (status != "crash") {
    r.stats.emplace();
    r.stats->nodes = nodes;
    r.stats->regrasps = regrasps;
    // The shape: 90 degrees plus 10 per regrasp turned, for a 90 degree goal; a lower bound
    // of 4; a short transfer every 4 regrasps.
    r.stats->rotation_travelled = (90.0 + 10.0 * regrasps) * M_PI / 180.0;
    r.stats->start_goal_angle = M_PI / 2.0;
    r.stats->short_transfers = regrasps / 4;
    r.stats->regrasps_lower_bound = 4;
  }
  r.time_limit_s = 60;
  r.memory_limit_mb = 4096;
  r.host = "h";
  r.start_time = "2026-12-13T21:00:0" + std::to_string(run) + "Z";
  return r;
}

std::vector<RunRecord> Records() {
  return {Run("classic", 0, "solved", 20, 300, 5), Run("classic", 1, "timeout", 60, 900, 0),
          Run("dmp", 0, "solved", 1, 10, 8),       Run("dmp", 1, "solved", 3, 30, 12),
          Run("dmp", 2, "crash", 0.5, 0, 0),       Run("dmp", 3, "graph_limit", 9, 5000, 0)};
}

// A run whose planner improved its plan: `history` the (time, cost) of each cheaper plan.
RunRecord Improved(const std::string& planner, int run, double time,
                   const std::vector<CostPoint>& history, double optimise_time) {
  RunRecord r = Run(planner, run, "solved", time, 10, 4);
  r.optimise_time_s = optimise_time;
  r.stats->cost_history = history;
  r.stats->first_cost = history.front().cost;
  r.stats->first_cost_time = history.front().time;
  r.stats->final_cost = history.back().cost;
  r.stats->final_cost_time = history.back().time;
  r.stats->optimise_rounds = static_cast<int>(history.size());
  return r;
}

// dmp improves for 2 s after its first plan; classic returns its first. The problems' runs
// end by 4 s, so the cost plot's grid is 0.04, 0.08, ..., 4 s.
std::vector<RunRecord> ImprovedRecords() {
  RunRecord timeout = Run("dmp", 2, "timeout", 4, 900, 0);  // statistics, no plan: no history
  timeout.optimise_time_s = 2;
  return {Improved("classic", 0, 2, {{2, 20}}, 0),
          Improved("dmp", 0, 3.5, {{1, 10}, {2, 8}, {3, 6}}, 2),
          Improved("dmp", 1, 4, {{2, 12}, {4, 9}}, 2), timeout};
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(BenchReportTest, StatisticsAreOverSolvedRunsAndFailuresAreCounted) {
  const auto summaries = Summarise(Records());
  ASSERT_EQ(summaries.size(), 2u);
  const ExperimentSummary& classic = summaries[0];
  EXPECT_EQ(classic.experiment, "sphere.classic");
  EXPECT_EQ(classic.runs, 2);
  EXPECT_EQ(classic.solved, 1);
  EXPECT_EQ(classic.timeouts, 1);
  EXPECT_DOUBLE_EQ(classic.time_mean, 20.0);
  EXPECT_DOUBLE_EQ(classic.time_mean_all, 40.0);
  const ExperimentSummary& dmp = summaries[1];
  EXPECT_EQ(dmp.runs, 4);
  EXPECT_EQ(dmp.solved, 2);
  EXPECT_EQ(dmp.crashes, 1);
  EXPECT_EQ(dmp.other_failures, 1);
  EXPECT_DOUBLE_EQ(dmp.time_min, 1.0);
  EXPECT_DOUBLE_EQ(dmp.time_mean, 2.0);
  EXPECT_DOUBLE_EQ(dmp.time_median, 2.0);
  EXPECT_DOUBLE_EQ(dmp.time_max, 3.0);
  EXPECT_DOUBLE_EQ(dmp.time_mean_all, (1.0 + 3.0 + 0.5 + 9.0) / 4.0);
  EXPECT_DOUBLE_EQ(dmp.nodes_mean, 20.0);
  EXPECT_DOUBLE_EQ(dmp.nodes_max, 30.0);
  EXPECT_DOUBLE_EQ(dmp.regrasps_mean, 10.0);
  EXPECT_DOUBLE_EQ(dmp.rotation_min, 170.0);
  EXPECT_DOUBLE_EQ(dmp.rotation_mean, 190.0);
  EXPECT_DOUBLE_EQ(dmp.rotation_max, 210.0);
  EXPECT_DOUBLE_EQ(dmp.start_goal_angle_mean, 90.0);
  EXPECT_DOUBLE_EQ(dmp.short_transfers_mean, 2.5);
  EXPECT_DOUBLE_EQ(dmp.regrasps_lower_bound_mean, 4.0);
  EXPECT_DOUBLE_EQ(dmp.time_limit, 60.0);
}

TEST(BenchReportTest, SummaryHasTheSeedTableRowsAndTheRatio) {
  const std::string md = SummaryMarkdown(Records());
  EXPECT_THAT(md, HasSubstr("## Problem: sphere"));
  EXPECT_THAT(md, HasSubstr("| method | classic | | | dmp | | |"));
  EXPECT_THAT(md, HasSubstr("| resolution time (s) | 20.0 | 20.0 | 20.0 | 1.00 | 2.00 | 3.00 |"));
  EXPECT_THAT(md, HasSubstr("| generated nodes | 300 | 300 | 300 | 10 | 20 | 30 |"));
  EXPECT_THAT(md, HasSubstr("| solved | 1/2 | 50 % | | 2/4 | 50 % | |"));
  EXPECT_THAT(md, HasSubstr("| regrasps | 5 | 5.0 | 5 | 8 | 10.0 | 12 |"));
  EXPECT_THAT(md, HasSubstr("| regrasps, lower bound | | 4.0 | | | 4.0 | |"));
  EXPECT_THAT(md, HasSubstr("| object rotation (deg) | 140 | 140 | 140 | 170 | 190 | 210 |"));
  EXPECT_THAT(md, HasSubstr("| start-goal angle (deg) | | 90 | | | 90 | |"));
  EXPECT_THAT(md, HasSubstr("| transfers under 1 mm and 1 deg | | 1.0 | | | 2.5 | |"));
  EXPECT_THAT(md, HasSubstr("plots/sphere_regrasps.svg"));
  EXPECT_THAT(md, HasSubstr("classic / dmp mean time (default): 10.0x over solved runs"));
  EXPECT_THAT(md, HasSubstr("| sphere.dmp | 4 | 2 | – | 0 | 1 | 1 |"));
}

TEST(BenchReportTest, SummaryHasTheCostsAndTheTimeOfTheFirstPlan) {
  const auto summaries = Summarise(ImprovedRecords());
  ASSERT_EQ(summaries.size(), 2u);
  const ExperimentSummary& dmp = summaries[1];
  EXPECT_DOUBLE_EQ(dmp.first_cost_mean, 11.0);
  EXPECT_DOUBLE_EQ(dmp.final_cost_min, 6.0);
  EXPECT_DOUBLE_EQ(dmp.final_cost_max, 9.0);
  EXPECT_DOUBLE_EQ(dmp.first_time_max, 2.0);
  EXPECT_DOUBLE_EQ(dmp.optimise_time, 2.0);
  const std::string md = SummaryMarkdown(ImprovedRecords());
  EXPECT_THAT(md, HasSubstr("| first plan cost | 20.00 | 20.00 | 20.00 | 10.00 | 11.00 | "
                            "12.00 |"));
  EXPECT_THAT(md, HasSubstr("| final plan cost | 20.00 | 20.00 | 20.00 | 6.00 | 7.50 | 9.00 |"));
  EXPECT_THAT(md, HasSubstr("| time of the first plan (s) | 2.00 | 2.00 | 2.00 | 1.00 | 1.50 | "
                            "2.00 |"));
  EXPECT_THAT(md, HasSubstr("| sphere.dmp | 3 | 2 | – | 1 | 0 | 0 | 3.75 | 3.83 | 60.0 | "
                            "2.00 |"));
  EXPECT_THAT(md, HasSubstr("plots/sphere_cost.svg"));
  // Without cost histories (rows of an older dexplan) the rows are empty and there is no plot.
  const std::string old = SummaryMarkdown(Records());
  EXPECT_THAT(old, HasSubstr("| first plan cost | – | – | – | – | – | – |"));
  EXPECT_THAT(old, HasSubstr("| sphere.classic | 2 | 1 | – | 1 | 0 | 0 | 20.0 | 40.0 | 60.0 | "
                             "0.00 |"));
  EXPECT_THAT(old, ::testing::Not(HasSubstr("_cost.svg")));
}

TEST(BenchReportTest, WritesTheCostPlotOnlyWhereRunsWereImproved) {
  const fs::path dir = fs::temp_directory_path() / "dexplan_bench_report_cost_test";
  fs::remove_all(dir);
  const auto warnings = WriteReports(dir, ImprovedRecords());
  ASSERT_TRUE(fs::exists(dir / "plots" / "sphere_cost.gp"));
  const std::string data = ReadText(dir / "plots" / "sphere_cost.dat");
  std::istringstream in(data);
  std::vector<std::vector<std::string>> blocks(1);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) {
      if (!blocks.back().empty()) blocks.emplace_back();
    } else {
      blocks.back().push_back(line);
    }
  }
  if (blocks.back().empty()) blocks.pop_back();
  ASSERT_EQ(blocks.size(), 2u) << data;
  // classic: from its plan at 2 s on, one run at cost 20. A header line, then t = 2 ... 4 s.
  const std::vector<std::string>& classic = blocks[0];
  EXPECT_THAT(classic[0], HasSubstr("# sphere.classic: time (s)"));
  ASSERT_EQ(classic.size(), 1u + 51u);
  EXPECT_EQ(classic[1], "2 20 20 20 1");
  EXPECT_EQ(classic.back(), "4 20 20 20 1");
  // dmp: the runs' first plans at 1 s and 2 s; the timeout is left out. Quartiles interpolate
  // between the two runs' costs.
  const std::vector<std::string>& dmp = blocks[1];
  EXPECT_THAT(dmp[0], HasSubstr("# sphere.dmp: time (s)"));
  EXPECT_THAT(dmp[0], HasSubstr("(of 2 solved)"));
  ASSERT_EQ(dmp.size(), 1u + 76u);
  EXPECT_EQ(dmp[1], "1 10 10 10 1");     // run 0 alone
  EXPECT_EQ(dmp[2], "1.04 10 10 10 1");
  EXPECT_EQ(dmp[26], "2 10 9 11 2");     // run 0 at 8, run 1 found its first at 12
  EXPECT_EQ(dmp[51], "3 9 7.5 10.5 2");  // run 0 at 6
  EXPECT_EQ(dmp[50], "2.96 10 9 11 2");
  EXPECT_EQ(dmp.back(), "4 7.5 6.75 8.25 2");  // run 1 at 9
  const std::string script = ReadText(dir / "plots" / "sphere_cost.gp");
  EXPECT_THAT(script, HasSubstr("set output 'sphere_cost.svg'"));
  EXPECT_THAT(script, HasSubstr("'sphere_cost.dat' index 1 using 1:2 with lines lw 2 lc 2 "
                                "title 'dmp (2 solved)'"));
  if (warnings.empty()) {
    EXPECT_TRUE(fs::exists(dir / "plots" / "sphere_cost.svg"));
  } else {
    EXPECT_THAT(warnings.front(), HasSubstr("gnuplot"));
  }
  // No run with a cost history improved or had time to: no cost plot.
  std::vector<RunRecord> first_only = ImprovedRecords();
  first_only.erase(first_only.begin() + 1, first_only.end());
  fs::remove_all(dir);
  WriteReports(dir, first_only);
  EXPECT_TRUE(fs::exists(dir / "plots" / "sphere_times.dat"));
  EXPECT_FALSE(fs::exists(dir / "plots" / "sphere_cost.dat"));
  fs::remove_all(dir);
}

TEST(BenchReportTest, ValidPlansCountTheSolvedRunsWhosePlanPassedTheReCheck) {
  std::vector<RunRecord> records = Records();
  records[2].valid = "true";   // dmp run 0
  records[3].valid = "false";  // dmp run 1
  records[0].valid = "true";   // classic run 0
  const auto summaries = Summarise(records);
  EXPECT_EQ(summaries[0].validated, 1);
  EXPECT_EQ(summaries[0].invalid, 0);
  EXPECT_EQ(summaries[1].validated, 2);
  EXPECT_EQ(summaries[1].invalid, 1);
  const std::string md = SummaryMarkdown(records);
  EXPECT_THAT(md, HasSubstr("| sphere.classic | 2 | 1 | 1/1 | 1 | 0 | 0 |"));
  EXPECT_THAT(md, HasSubstr("| sphere.dmp | 4 | 2 | 1/2 | 0 | 1 | 1 |"));
  records[3].valid = "";  // not re-checked (validate: false)
  EXPECT_THAT(SummaryMarkdown(records), HasSubstr("| sphere.dmp | 4 | 2 | 1/1 (1 not checked) |"));
}

TEST(BenchReportTest, ProblemsAreInTheOrderTheirFirstRunStartedNotAlphabetical) {
  std::vector<RunRecord> records = Records();  // sphere, started 21:00:00-21:00:03
  RunRecord box = dexplan::Run("dmp", 0, "solved", 2, 20, 4);
  box.experiment = "box.dmp";
  box.problem = "box";
  box.start_time = "2026-12-13T21:05:00Z";
  records.push_back(box);
  SortRecords(&records);  // as dexplan bench and bench merge do: box.dmp first
  ASSERT_EQ(records.front().problem, "box");
  const std::string md = SummaryMarkdown(records);
  const std::size_t sphere = md.find("## Problem: sphere");
  const std::size_t box_at = md.find("## Problem: box");
  ASSERT_NE(sphere, std::string::npos);
  ASSERT_NE(box_at, std::string::npos);
  EXPECT_LT(sphere, box_at);
  records.front().start_time = "2026-12-13T20:59:00Z";  // now the box ran first
  const std::string md_box_first = SummaryMarkdown(records);
  EXPECT_LT(md_box_first.find("## Problem: box"), md_box_first.find("## Problem: sphere"));
}

TEST(BenchReportTest, OmplLogHasOneValueLinePerRunWithEveryProperty) {
  std::vector<RunRecord> dmp;
  for (const RunRecord& r : Records()) {
    if (r.planner == "dmp") dmp.push_back(r);
  }
  const std::string log = OmplBenchmarkLog(dmp);
  std::istringstream in(log);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  EXPECT_EQ(lines[1], "Experiment sphere.dmp");
  EXPECT_EQ(lines[2], "Running on h");
  EXPECT_EQ(lines[3], "Starting at 2026-12-13T21:00:00Z");
  int properties = -1;
  std::size_t runs_line = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find(" properties for each run") != std::string::npos) {
      properties = std::stoi(lines[i]);
    }
    if (lines[i] == "4 runs") runs_line = i;
  }
  ASSERT_GT(properties, 0);
  ASSERT_GT(runs_line, 0u);
  for (std::size_t i = runs_line + 1; i <= runs_line + 4; ++i) {
    int separators = 0;
    for (std::size_t p = lines[i].find("; "); p != std::string::npos;
         p = lines[i].find("; ", p + 1)) {
      ++separators;
    }
    EXPECT_EQ(separators, properties) << lines[i];
  }
  EXPECT_EQ(lines[runs_line + 5], ".");
  EXPECT_THAT(log, HasSubstr("status|solved|timeout|"));
  EXPECT_THAT(log, HasSubstr("60 seconds per run\n4096 MB per run\n4 runs per planner\n"));
}

TEST(BenchReportTest, WritesTheReportFiles) {
  const fs::path dir = fs::temp_directory_path() / "dexplan_bench_report_test";
  fs::remove_all(dir);
  const auto warnings = WriteReports(dir, Records());
  EXPECT_TRUE(fs::exists(dir / "summary.md"));
  EXPECT_TRUE(fs::exists(dir / "ompl" / "sphere.dmp.log"));
  EXPECT_TRUE(fs::exists(dir / "ompl" / "sphere.classic.log"));
  EXPECT_TRUE(fs::exists(dir / "plots" / "sphere_times.dat"));
  EXPECT_TRUE(fs::exists(dir / "plots" / "sphere_times.gp"));
  EXPECT_TRUE(fs::exists(dir / "plots" / "sphere_regrasps.gp"));
  // Regrasps per run: one block per planner, a line per solved run.
  std::ifstream in(dir / "plots" / "sphere_regrasps.dat");
  std::stringstream data;
  data << in.rdbuf();
  EXPECT_EQ(data.str(),
            "# sphere.classic: run, regrasps of its plan (solved runs)\n0 5\n\n\n"
            "# sphere.dmp: run, regrasps of its plan (solved runs)\n0 8\n1 12\n\n\n");
  // The plot is drawn, or a warning says why not (gnuplot missing or failing).
  if (warnings.empty()) {
    EXPECT_TRUE(fs::exists(dir / "plots" / "sphere_times.svg"));
    EXPECT_TRUE(fs::exists(dir / "plots" / "sphere_regrasps.svg"));
  } else {
    EXPECT_THAT(warnings.front(), HasSubstr("gnuplot"));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dexplan
