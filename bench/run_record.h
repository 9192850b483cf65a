// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "planning/plan.h"

namespace dexplan {

/// The result of one benchmark run: one row of runs.csv (docs/bench-format.md, "runs.csv").
struct RunRecord {
  std::string experiment;
  std::string problem;
  std::string planner;
  int run = 0;
  std::uint64_t seed = 0;
  /// A PlannerStatus name (`solved`, `timeout`, `graph_limit`, ...), or `crash` for a run
  /// whose process died, was killed by a signal other than the time-limit kill, or exited
  /// with an error. A run killed at its time limit + grace is a `timeout`.
  std::string status;
  /// The plan of a solved run re-checked by ValidatePlan() (docs/plan-format.md,
  /// "Validation"): `true` (passed), `false` (failed; `message` names the first failure), or
  /// empty (not solved, the experiment has `validate: false`, or a runs.csv written before
  /// this column existed).
  std::string valid;
  double time_s = 0.0;  ///< wall-clock planning time (the killed process's lifetime if killed)
  /// What planning cost, as the planner reported it; absent when the run's process reported
  /// nothing (crash, killed), and the statistics columns of runs.csv are then empty. Read
  /// from runs.csv, only the fields of its columns are set (nodes, edges, components,
  /// regrasps, regrasps_before_minimisation, the counters, path_length, samples, time_graph,
  /// time_search, the plan's shape and margins, and the anytime improvement's costs, times,
  /// rounds and cost history); the others are 0.
  std::optional<PlanStatistics> stats;
  /// False for a run read from a runs.csv older than the plan-shape columns (rotation_rad,
  /// start_goal_angle_rad, short_transfers, regrasps_lower_bound): those statistics are 0
  /// then, ToCsvRow() leaves their columns empty, and the report leaves them out.
  bool shape_recorded = true;
  std::string params;           ///< parameter set
  double time_limit_s = 0.0;
  /// The experiment's anytime improvement time (s, Termination::optimise_time; 0: off).
  double optimise_time_s = 0.0;
  double memory_limit_mb = 0.0;  ///< MiB, 0: none
  double max_rss_mb = 0.0;       ///< peak resident memory of the run's process (MiB)
  std::string host;
  std::string start_time;        ///< UTC, ISO 8601
  std::string message;           ///< why it failed, when it failed

  bool solved() const { return status == "solved"; }
  /// Solved, and its plan failed validation.
  bool invalid() const { return valid == "false"; }
};

/// The runs.csv header line's columns, in order.
const std::vector<std::string>& RunCsvColumns();
/// The header line (with newline).
std::string RunCsvHeader();
/// One CSV line (RFC 4180 quoting where needed, with newline). Numbers in the shortest
/// form that reads back exactly.
std::string ToCsvRow(const RunRecord& record);
/// Reads a runs.csv file. Its header must be RunCsvHeader()'s, or that of an older dexplan
/// (the same columns in the same order without some of those added later: `valid`, the
/// plan-shape and margin columns, the anytime improvement's columns; those read as empty or
/// 0). Throws InputError naming the file and line for a malformed row.
std::vector<RunRecord> ReadRunsCsv(const std::filesystem::path& file);
/// Writes a complete runs.csv (header + rows) atomically: to a temporary file, fsync, rename.
void WriteRunsCsv(const std::filesystem::path& file, const std::vector<RunRecord>& records);

/// Appends rows to an existing runs.csv, each one written and fsync'ed before Append()
/// returns, so a batch that is killed loses no finished run.
class RunsCsvAppender {
 public:
  /// Throws InputError if the file cannot be opened for appending.
  explicit RunsCsvAppender(const std::filesystem::path& file);
  ~RunsCsvAppender();
  RunsCsvAppender(const RunsCsvAppender&) = delete;
  RunsCsvAppender& operator=(const RunsCsvAppender&) = delete;

  /// Throws InputError if the row cannot be written.
  void Append(const RunRecord& record);

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

/// One JSON line (the record a run's process sends to the batch process): the record's
/// fields, with `stats` as PlanStatisticsToJson() writes it with timings (null if absent).
/// Reads back exactly.
std::string ToJsonLine(const RunRecord& record);
/// Reads ToJsonLine()'s output. Throws InputError if it is not such a record.
RunRecord FromJsonLine(const std::string& line);

/// Sorts by experiment name, then run.
void SortRecords(std::vector<RunRecord>* records);

}  // namespace dexplan
