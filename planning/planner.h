// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/problem.h"
#include "planning/plan.h"
#include "planning/planner_options.h"
#include "planning/planner_status.h"

namespace dexplan {

/// A snapshot of a running query, for progress displays.
struct PlannerProgress {
  double elapsed = 0.0;  ///< s since the query started
  int nodes = 0;
  int edges = 0;
  int components = 0;
};

/// When a planning query stops (whichever comes first), and how it reports progress, in the
/// manner of OMPL's PlannerTerminationCondition.
struct Termination {
  /// Seconds of the query's clock, > 0, counted from the start of Solve() (its set-up
  /// included) to its return (the final check included). Sample projections, motion checks
  /// and the final check poll the limit; the query stops min(50 ms, limit / 4) early, room
  /// for the step in progress when it is polled, so that Solve() returns within the limit
  /// plus 5 % plus 50 ms. What no poll can cut short is the set-up (on fine meshes, the
  /// geodesic solver's factorisation) and the start and goal checks. A plan whose final
  /// check the limit cut short is not returned (kTimeout).
  double time_limit = 60.0;
  /// Anytime improvement: seconds, >= 0, that the query goes on after its first plan to
  /// find a cheaper one (PlanCost, DmpPlannerOptions::regrasp_weight); 0 returns the first
  /// plan. Each round grows the graph, then searches, decomposes, post-processes and checks
  /// again; the cheapest plan is returned. The time limit still bounds the whole query, and
  /// a plan found before it ran out is returned when it does (kSolved).
  double optimise_time = 0.0;
  /// At most this many rounds of improvement, >= 0 (with a long optimise_time, a count
  /// that does not depend on the clock, so the result is reproducible).
  int max_optimise_rounds = std::numeric_limits<int>::max();
  /// If not null, set to true (from any thread) to stop the query: status kInterrupted.
  const std::atomic<bool>* stop = nullptr;
  /// If set, polled with `stop`: returning true stops the query (status kInterrupted).
  std::function<bool()> stop_when;
  /// The query's clock: seconds, non-decreasing. Empty: std::chrono::steady_clock. Every
  /// time limit and reported time of the query reads it, so a test can inject a clock that
  /// advances per call and force a timeout at a deterministic point.
  std::function<double()> clock;
  /// Called from the planning thread about every `progress_interval` seconds while the
  /// graph is built (optional).
  std::function<void(const PlannerProgress&)> progress;
  double progress_interval = 1.0;  ///< s
};

/// The outcome of a planning query, in the manner of Ceres's Solver::Summary.
struct PlanResult {
  PlannerStatus status = PlannerStatus::kFailure;
  std::string message;  ///< why, when not solved (e.g. the start's failing check)
  /// What the query cost, whatever its outcome. When solved, `plan->stats` holds the same.
  PlanStatistics stats;
  /// The plan; present exactly when status is kSolved.
  std::optional<Plan> plan;

  bool solved() const { return status == PlannerStatus::kSolved; }

  /// One paragraph for people: the status (with the message), the times by phase, the
  /// graph, the work counters and, when solved, the plan's steps, regrasps and object path
  /// length. Lines end with '\n'.
  std::string BriefReport() const;
};

/// A planner for one problem, in the manner of OMPL's ompl::base::Planner.
///
/// Solve() may be called more than once; each call is a fresh query from the problem's
/// start to its goal with the same seed (the same result, timings aside). Queries must not
/// run in two threads at once, not even with a planner per thread: Ipopt 3.11 with the
/// sequential MUMPS keeps solver state in process-wide Fortran module variables (two
/// concurrent projections crash in MUMPS). Run queries in parallel in processes (`dexplan
/// bench --jobs`) or one at a time (the Python module holds a lock). One query may use
/// threads itself (DmpPlannerOptions::threads): its samplers call Ipopt under one mutex. Building a DMP or classic
/// planner with DmpPlannerOptions::tune_allocator (the default) changes process-wide glibc
/// malloc settings (TuneAllocatorForSolvers).
class Planner {
 public:
  virtual ~Planner() = default;

  /// The planner's name as `--planner` and benchmark files spell it (`dmp`, `classic`).
  virtual std::string_view name() const = 0;

  /// Plans from the problem's start to its goal until it is solved or `termination` ends
  /// the query.
  virtual PlanResult Solve(const Termination& termination) = 0;
};

/// The names MakePlanner() accepts: `dmp` (the seed paper's method) and `classic` (its PRM
/// baseline).
std::vector<std::string> PlannerNames();

/// The planner called `name` for `problem` (which must outlive it).
/// @throws InputError if `name` is not one of PlannerNames() or the options are invalid.
std::unique_ptr<Planner> MakePlanner(std::string_view name, const Problem& problem,
                                     const DmpPlannerOptions& options, std::uint64_t seed);

}  // namespace dexplan
