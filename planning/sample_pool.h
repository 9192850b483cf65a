// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/problem.h"
#include "planning/configuration.h"
#include "planning/local_paths.h"
#include "planning/node_sampler.h"
#include "planning/planner_options.h"
#include "planning/validity.h"

namespace dexplan {

/// One sample of Algorithm 1's explore(): a valid GS_n configuration or nullopt, whether it
/// was drawn as a goal configuration, and the validity checks it took.
struct SampleDraw {
  std::optional<ManipulationConfiguration> configuration;
  bool goal = false;
  PlanningCounters counters;
};

/// The samples of one query, in order: sample k is drawn from its own random stream,
/// RandomGenerator(DeriveSeed(stream_seed, k)), by a GsNodeSampler (a goal configuration
/// with probability `goal_fraction`, GsNodeSampler::SampleGoal; otherwise
/// GsNodeSampler::Sample). Its outcome depends on k and the seed alone, never on which thread
/// drew it or what that thread drew before (the samplers keep no state between samples), so
/// the sequence Next() returns, and every plan built from it, is the same for any number of
/// threads.
///
/// With `threads` = 1, Next() draws sample k when it is asked for, in the caller's thread,
/// with the caller's sampler. With more, `threads` − 1 workers, each with its own checker,
/// projector and sampler (Ipopt serialises on internal::IpoptMutex()), draw samples ahead of
/// the caller, at most `lookahead` beyond the next one to return; while the next one is still
/// being drawn, the caller draws another of the window itself. The samples drawn ahead and
/// never returned are the price (they are not counted in consumed_counters()). The workers
/// also check local paths for the caller (CheckLinearPaths()), before they draw samples.
///
/// Not thread-safe itself: one caller thread.
class SamplePool {
 public:
  /// `problem`, `options` and the caller's `sampler` (built on `checker`) must outlive the
  /// pool. `threads` >= 1; `lookahead` >= 1 (used when threads > 1).
  SamplePool(const Problem& problem, const DmpPlannerOptions& options, std::uint64_t stream_seed,
             GsNodeSampler* sampler, ValidityChecker* checker, int threads, int lookahead);
  /// Stops the workers (a sample in progress is given up) and joins them.
  ~SamplePool();
  SamplePool(const SamplePool&) = delete;
  SamplePool& operator=(const SamplePool&) = delete;

  /// The probability that a sample is a goal configuration (0 by default). Set it before
  /// the first Next().
  void set_goal_fraction(double fraction);

  /// The next sample. `stop` (the query's clock) is polled while the caller waits for a
  /// worker; when it returns true, Next() returns an empty draw and the sample is not
  /// consumed. Rethrows an exception a worker threw.
  SampleDraw Next(const std::function<bool()>& stop);

  /// The linear paths LocalPlanner::CheckLinearPath(*a, *b) of `pairs`, in order, checked at
  /// once: by the caller with `local` (which must be built on the caller's checker) and by
  /// the workers with their own local planners, before they draw more samples. A path's
  /// outcome does not depend on who checks it. Each result's `spent` is its work; count what
  /// the query uses with Consume(). With one thread the caller checks them one by one.
  /// `stop` as for Next(): when it returns true, the checks in progress are given up.
  std::vector<LocalPathResult> CheckLinearPaths(
      LocalPlanner* local,
      const std::vector<std::pair<const ManipulationConfiguration*,
                                  const ManipulationConfiguration*>>& pairs,
      const std::function<bool()>& stop);

  /// Counts work done through the pool (a CheckLinearPaths() result's `spent`) as used by
  /// the query.
  void Consume(const PlanningCounters& counters) { consumed_ += counters; }

  /// The checks of the samples Next() returned and of what Consume() was given.
  const PlanningCounters& consumed_counters() const { return consumed_; }
  /// The checks done through the pool with the caller's checker (used or not): the part of
  /// that checker's counters that the pool added.
  const PlanningCounters& caller_counters() const { return caller_; }

 private:
  // A worker's own solvers.
  struct Context;
  enum class SlotState { kFree, kDrawing, kDone };
  struct Slot {
    SlotState state = SlotState::kFree;
    SampleDraw draw;
  };

  SampleDraw Draw(GsNodeSampler* sampler, ValidityChecker* checker, std::uint64_t k) const;
  // Index in slots_ of the first free slot, or -1. Under mutex_.
  int FirstFree() const;
  // Claims slot i, draws it with the caller's sampler and stores it. Called with `lock` held;
  // releases it while drawing.
  void DrawInCaller(int i, std::unique_lock<std::mutex>* lock);
  void Work();
  void StartWorkers();

  const Problem& problem_;
  const DmpPlannerOptions& options_;
  const std::uint64_t stream_seed_;
  GsNodeSampler* sampler_;
  ValidityChecker* checker_;
  const int threads_;
  const int lookahead_;
  double goal_fraction_ = 0.0;
  // The next sample Next() returns.
  std::uint64_t next_ = 0;
  PlanningCounters consumed_;
  PlanningCounters caller_;

  // Shared with the workers, under mutex_. slots_[i] is sample next_ + i.
  std::mutex mutex_;
  std::condition_variable work_;  // a slot became free, or stopping_
  std::condition_variable done_;  // a slot became kDone, or a worker failed
  std::deque<Slot> slots_;
  // The paths of the CheckLinearPaths() call in progress: tasks_[i] is checked once
  // next_task_ > i and done once task_results_[i] is set (tasks_done_ of them).
  std::vector<std::pair<const ManipulationConfiguration*, const ManipulationConfiguration*>>
      tasks_;
  std::vector<LocalPathResult> task_results_;
  std::size_t next_task_ = 0;
  std::size_t tasks_done_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
  // Set by the destructor, polled by the workers' draws (GsNodeSampler::SetStop).
  std::atomic<bool> abort_{false};
  std::vector<std::thread> workers_;
};

}  // namespace dexplan
