// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "core/problem.h"
#include "planning/local_paths.h"
#include "planning/manipulation_graph.h"
#include "planning/plan.h"
#include "planning/planner_status.h"
#include "planning/planner_options.h"

namespace dexplan {

/// A snapshot of a running query, for progress displays.
struct PlannerProgress {
  double elapsed = 0.0;  ///< s
  int nodes = 0;
  int edges = 0;
  int components = 0;
};

/// When a planning query stops (whichever comes first), and how it reports progress.
struct Termination {
  double time_limit = 60.0;                ///< s of wall-clock time, > 0
  const std::atomic<bool>* stop = nullptr;  ///< set to true to stop from another thread
  /// Called from the planning thread about every `progress_interval` seconds while the
  /// graph is built (optional).
  std::function<void(const PlannerProgress&)> progress;
  double progress_interval = 1.0;
};

/// Outcome of a planning query.
struct PlanResult {
  PlannerStatus status = PlannerStatus::kFailure;
  std::string message;  ///< why, when not solved (e.g. the start's failing check)
  Plan plan;            ///< the plan when solved; its statistics in any case
};

/// The dexterous manipulation planner of Saut, Sahbani, El-Khoury and Perdereau (IROS 2007):
/// a PRM-style graph over GS_n explored with linear paths inside GS_n (explore()), whose
/// components are joined by transfer + regrasp sequences (connect_components()), built by
/// Algorithm 1 until start and goal share a component; then A* on the graph and the
/// dichotomic decomposition of every GS_n edge into transfers and regrasps.
class DmpPlanner {
 public:
  /// Throws InputError if the options are invalid. `problem` must outlive the planner.
  DmpPlanner(const Problem& problem, const DmpPlannerOptions& options, std::uint64_t seed);
  ~DmpPlanner();

  /// Plans from the problem's start to its goal.
  PlanResult Solve(const Termination& termination);

 private:
  friend class ClassicPlanner;
  // The classic PRM of the seed paper's comparison (ClassicPlanner) shares everything but
  // the local planner.
  DmpPlanner(const Problem& problem, const DmpPlannerOptions& options, std::uint64_t seed,
             bool classic);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dexplan
