// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bench/run_record.h"

namespace dexplan {

/// Statistics of one experiment's runs (the cells of summary.md's tables).
struct ExperimentSummary {
  std::string experiment;
  std::string problem;
  std::string planner;
  std::string params;
  int runs = 0;
  int solved = 0;
  int timeouts = 0;
  int crashes = 0;
  int other_failures = 0;  ///< graph_limit, invalid_start, ... (not timeout, not crash)
  int validated = 0;       ///< solved runs whose plan was re-checked (`valid` not empty)
  int invalid = 0;         ///< of those, the plans that failed the re-check
  /// Resolution time (s) over the solved runs; NaN when none solved.
  double time_min = 0.0, time_mean = 0.0, time_median = 0.0, time_max = 0.0;
  /// Mean time over every run, each failed run counted with the time it ran (about its
  /// limit): a lower bound of the mean time to solve.
  double time_mean_all = 0.0;
  /// Generated nodes and regrasps over the solved runs; NaN when none solved.
  double nodes_min = 0.0, nodes_mean = 0.0, nodes_max = 0.0;
  double regrasps_min = 0.0, regrasps_mean = 0.0, regrasps_max = 0.0;
  /// Over the solved runs (NaN when none solved): the object's rotation over the plan and
  /// the start-goal angle (degrees), the transfers under 1 mm and 1 degree, and the lower
  /// bound of the regrasps (PlanStatistics).
  double rotation_min = 0.0, rotation_mean = 0.0, rotation_max = 0.0;
  double start_goal_angle_mean = 0.0;
  double short_transfers_mean = 0.0;
  double regrasps_lower_bound_mean = 0.0;
  /// Over the solved runs with a cost history (NaN when none has one, e.g. rows of an older
  /// dexplan): the cost (PlanCost) of the first plan found and of the plan returned, and the
  /// query's clock when the first was found (s).
  double first_cost_min = 0.0, first_cost_mean = 0.0, first_cost_max = 0.0;
  double final_cost_min = 0.0, final_cost_mean = 0.0, final_cost_max = 0.0;
  double first_time_min = 0.0, first_time_mean = 0.0, first_time_max = 0.0;
  double time_limit = 0.0;     ///< the largest time limit among the runs (s)
  double optimise_time = 0.0;  ///< the largest optimise_time among the runs (s)
};

/// One summary per experiment, in experiment-name order.
std::vector<ExperimentSummary> Summarise(const std::vector<RunRecord>& records);

/// The text of summary.md (docs/bench-format.md): per problem, a table laid out like the
/// seed paper's Tables I-III (min / mean / max resolution time and generated nodes per
/// planner) plus success rates, regrasps, the time of the first plan and the first and final
/// plan costs, a detail table, and the classic / dmp ratio of mean times where both ran on a
/// problem with the same parameters. Depends only on the records, so a merged batch gives
/// the same text as a single one.
std::string SummaryMarkdown(const std::vector<RunRecord>& records);

/// The OMPL benchmark log (the format of ompl::tools::Benchmark::saveResultsToStream, read by
/// ompl_benchmark_statistics) of one experiment's records, one planner.
std::string OmplBenchmarkLog(const std::vector<RunRecord>& experiment_records);

/// Writes the report files of a batch into `dir`: summary.md, ompl/EXPERIMENT.log and
/// plots/ (PROBLEM_times.dat, .gp, .svg: cumulative distribution of the resolution time per
/// planner; PROBLEM_regrasps: the regrasps of every solved run; PROBLEM_cost, for a problem
/// where a run improved on its first plan or had an optimise_time: the median and quartiles
/// over each experiment's solved runs of the cost of the best plan found by a time, on a grid
/// of 100 times; the SVGs through gnuplot). `records` must be sorted (SortRecords). Returns
/// warnings (e.g. gnuplot missing: the SVGs are skipped, the data and scripts kept).
/// Throws InputError if a file cannot be written.
std::vector<std::string> WriteReports(const std::filesystem::path& dir,
                                      const std::vector<RunRecord>& records);

}  // namespace dexplan
