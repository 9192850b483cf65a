// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include "bench/bench_config.h"
#include "bench/run_list.h"
#include "bench/run_record.h"
#include "core/problem.h"

namespace dexplan {

/// One run to execute: which run of which experiment, on which loaded problem.
struct BenchTask {
  RunSpec spec;
  const BenchExperiment* experiment = nullptr;  ///< must outlive the batch
  const Problem* problem = nullptr;             ///< must outlive the batch
};

/// How a batch runs.
struct BatchOptions {
  int jobs = 1;  ///< runs at once (processes), >= 1
  /// When set to true (e.g. by SIGINT/SIGTERM): launch no more runs, kill the running ones
  /// (they are not recorded, so --resume repeats them) and return.
  const std::atomic<bool>* stop = nullptr;
  /// Called after each finished run, in the batch process, in completion order.
  std::function<void(const RunRecord&)> on_record;
  /// Called about every `tick` seconds and after every finished run.
  std::function<void(int running)> on_tick;
  double tick = 0.5;  ///< s
};

/// What a batch did.
struct BatchOutcome {
  int finished = 0;          ///< runs recorded
  int interrupted = 0;       ///< runs killed because of the stop flag (not recorded)
  bool stopped = false;      ///< the stop flag ended the batch
};

/// False in an AddressSanitizer build: its shadow memory cannot live under RLIMIT_AS, so
/// RunBatch() sets no memory limit there (docs/bench-format.md, `memory_limit`).
bool MemoryLimitsEnforced();

/// Runs one task in this process, as a run's process does: the planner the experiment
/// names with its options, the run's seed and the experiment's time limit. Exceptions other
/// than std::bad_alloc propagate. Does not set limits or fork.
RunRecord ExecuteRun(const BenchTask& task);

/// Runs every task, each in its own forked process (Ipopt 3.11 with MUMPS is not
/// thread-safe, and a crash must not end the batch), at most `jobs` at once, in order.
/// A run's process sets RLIMIT_AS to the memory limit, plans, writes its record as one JSON
/// line to a pipe and exits. The batch process kills a run still going at time limit +
/// kill grace (status `timeout`); a process that dies by a signal, exits with an error, or
/// sends no record is a `crash`. Every record goes to on_record as soon as the run ends.
/// Precondition: the calling process has no other threads that hold locks (fork()).
BatchOutcome RunBatch(const std::vector<BenchTask>& tasks, const BatchOptions& options);

}  // namespace dexplan
