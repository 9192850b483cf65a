// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/run_list.h"
#include "planning/dmp_planner.h"

namespace dexplan {

/// One experiment of a benchmark: one problem, one planner, one parameter set, run `runs`
/// times with seeds DeriveSeed(base_seed, i) (docs/bench-format.md).
struct BenchExperiment {
  /// `PROBLEM.PLANNER` for the parameter set `default`, else `PROBLEM.PLANNER.PARAMS`.
  std::string name;
  std::string problem;                ///< the problem's key in the benchmark file
  std::filesystem::path problem_file;  ///< resolved relative to the benchmark file
  std::string planner;                ///< `dmp` or `classic`
  std::string params;                 ///< the parameter set's name
  DmpPlannerOptions options;          ///< the parameter set, validated
  int runs = 1;
  std::uint64_t base_seed = 1;
  double time_limit = 60.0;    ///< s per run (the planner's Termination::time_limit), > 0
  /// s, >= 0 and finite, that a run goes on improving its first plan (the planner's
  /// Termination::optimise_time, within time_limit); 0: off.
  double optimise_time = 0.0;
  double memory_limit = 4096;  ///< MiB of address space per run (RLIMIT_AS); 0: no limit
  /// s after time_limit before a run that has not returned is killed (status `timeout`).
  double kill_grace = 10.0;
  /// Re-check the plan of every solved run with ValidatePlan() in the run's process, after
  /// the planner returned (not part of `time_s`); the result is runs.csv's `valid` column.
  bool validate = true;
};

/// A benchmark file: experiments = problems × planners × parameter sets.
struct BenchConfig {
  std::string name;              ///< `name:` or the file's stem
  std::filesystem::path source;  ///< the YAML file
  std::vector<BenchExperiment> experiments;
};

/// Reads a benchmark YAML file (docs/bench-format.md). Paths are relative to the file.
/// Throws InputError naming file, line and key for unknown keys, wrong types, unknown
/// problem / planner / parameter-set names, duplicate experiment names and out-of-range
/// values; planner options are read by ReadDmpPlannerOptions().
BenchConfig LoadBenchConfig(const std::filesystem::path& file);

/// Keeps the experiments whose name matches one of `patterns` (shell globs, e.g.
/// `sphere.*`); every experiment when `patterns` is empty. Throws InputError naming a
/// pattern that matches nothing.
std::vector<BenchExperiment> SelectExperiments(const std::vector<BenchExperiment>& experiments,
                                               const std::vector<std::string>& patterns);

/// The run list of `experiments` in file order: each experiment's MakeRuns(), with
/// `runs_override` runs instead of its own when > 0.
std::vector<RunSpec> MakeBenchRuns(const std::vector<BenchExperiment>& experiments,
                                   int runs_override = 0);

}  // namespace dexplan
